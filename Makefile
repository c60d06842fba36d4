# Two commands on a fresh machine: `make run` (the main job) and `make test` (the tests).
# Both create .venv and install the pinned dependencies (requirements.txt) first.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.rmfc-installed
OUT    ?= bags/table
# a directory of <law>.yaml gains files; empty: each law's default on the AR.Drone,
# config/gains/<law>.yaml, one robust tuning protocol (docs/guide.md, "Tuning")
GAINS  ?=
# the parts of ROS 2 no registry ships (ros2cli, launch, tf2_msgs, ament lint), built into the venv
ROS2_TOOLS ?= ../shared/ros2-tools
# DDS stays on this machine unless the caller says otherwise.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: setup first ros2-tools run table-headless test test-fast contract lint params bench clean

setup: $(STAMP)

$(STAMP): requirements.txt requirements-dev.txt setup.py package.xml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check --upgrade pip
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt -r requirements-dev.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps -e .
	touch $(STAMP)

# a first result: one 40 s flight (R-MFC under eq. 38's gust) through the ROS 2 nodes, recorded,
# scored from its bag and plotted
FIRST ?= bags/first/$(shell date +%Y%m%d-%H%M%S)
first: setup
	$(VENV)/bin/rmfc run --scenario wind --controller rmfc --bag $(FIRST)
	$(VENV)/bin/rmfc score $(FIRST)
	$(VENV)/bin/rmfc plot $(FIRST) --out $(FIRST)-plots
	@echo "next: the same against backstepping (rmfc run --scenario wind --controller bs), the nodes in"
	@echo "      their own processes (--processes), the paper's Table 3 (make run), README.md for the rest"

# the full table through the ROS 2 nodes (lockstep, recorded), one bag per flight under $(OUT):
# 20 paired flights per cell, both profiles, the noise curve; statistics and plots from the bags
run: setup
	$(VENV)/bin/rmfc table $(if $(GAINS),--gains $(GAINS)) --out $(OUT)

table-headless: setup
	$(VENV)/bin/rmfc table --headless $(if $(GAINS),--gains $(GAINS)) --out $(OUT)-headless

ros2-tools: setup
	@if [ -x $(ROS2_TOOLS)/install.sh ]; then $(ROS2_TOOLS)/install.sh $(VENV); \
	else echo "make: no $(ROS2_TOOLS)/install.sh: the tests use the ROS 2 tools on PATH, or skip saying which is missing"; fi

# the suite as a ROS user runs it: colcon build, then colcon test, in a temporary workspace
# (plain pytest where no ROS 2 command line exists): TEST_JOBS tests at a time (each on its own
# DDS domains), then the wall-clock ones (realtime flights, exit-time bounds) alone.
# Two at a time on this 2-core machine: each test that starts nodes has its own DDS domain,
# and an attacker in test_faults waits until both sides of its publisher matched.
TEST_JOBS ?= 2
test: ros2-tools
	@set -e; \
	if [ -f $(VENV)/ros2-tools/setup.sh ]; then . $(VENV)/ros2-tools/setup.sh; fi; \
	if ! command -v ros2 >/dev/null; then \
	  $(PY) -m pytest -q -n $(TEST_JOBS) --dist loadgroup -m "not wallclock" test && $(PY) -m pytest -q -m wallclock test; exit; fi; \
	ws=$$(mktemp -d /tmp/rmfc_ros-colcon.XXXXXX); cd $$ws; \
	colcon build --base-paths $(CURDIR) --packages-select rmfc_ros >build.log 2>&1 || { tail -30 build.log; exit 1; }; \
	. install/setup.sh; rc=0; \
	colcon test --base-paths $(CURDIR) --packages-select rmfc_ros --return-code-on-test-failure \
	  --event-handlers console_direct+ --pytest-args -q --durations=25 -n $(TEST_JOBS) --dist loadgroup -m "not wallclock" || rc=1; \
	colcon test-result --all --verbose || rc=1; \
	colcon test --base-paths $(CURDIR) --packages-select rmfc_ros --return-code-on-test-failure \
	  --event-handlers console_direct+ --pytest-args -q --durations=6 -m wallclock || rc=1; \
	colcon test-result --all --verbose || rc=1; rm -rf $$ws; exit $$rc

# the inner loop: the tests that start no ROS node (marked core: the math, the batched core,
# statistics, layers, the bags' bookkeeping), plain pytest
test-fast: setup
	$(PY) -m pytest -q -p no:cacheprovider -n 2 -m core test

# what a new piece must pass: the contract tests (marked contract), only the cases that take
# one of PIECE's names (a law, vehicle, trajectory or disturbance key; several: PIECE="a b")
contract: setup
	@test -n "$(PIECE)" || { echo "make contract: say which piece, e.g. make contract PIECE=mylaw" >&2; exit 2; }
	$(PY) -m pytest -q -p no:cacheprovider -n 2 --dist loadgroup -m contract $(addprefix --piece=,$(PIECE)) test

# ruff (ruff.toml) and flake8 (what ament_flake8 checks) over the tree, and the generated
# parameter files current
lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/flake8 --max-line-length 120 --extend-ignore W503,W504,E203 rmfc_ros sim_node test bench launch docs setup.py
	$(PY) -m rmfc_ros.stack.paramdocs --check

# config/<node>.yaml and the README's parameter tables from each node's PARAMS, the Foxglove and RViz views
params: setup
	$(PY) -m rmfc_ros.stack.paramdocs

bench: setup
	$(PY) bench/headless.py
	$(PY) bench/stack.py
	$(PY) bench/window.py

clean:
	rm -rf build install log .pytest_cache

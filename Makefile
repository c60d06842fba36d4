# Two commands on a fresh machine: `make run` (the main job) and `make test` (the tests).
# Both create .venv and install the pinned dependencies (requirements.txt) first.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.rmfc-installed
OUT    ?= bags/table
# every law with the gains of one robust tuning protocol (README "Tuning")
GAINS  ?= config/gains/robust
# DDS stays on this machine unless the caller says otherwise.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: setup run table-headless test bench clean

setup: $(STAMP)

$(STAMP): requirements.txt setup.py package.xml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check --upgrade pip
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps -e .
	touch $(STAMP)

# the full table through the ROS 2 nodes (lockstep, recorded), one bag per flight under $(OUT):
# 20 paired flights per cell, both profiles, the noise curve; statistics and plots from the bags
run: setup
	rm -rf $(OUT)
	$(VENV)/bin/rmfc table --gains $(GAINS) --out $(OUT)

table-headless: setup
	$(VENV)/bin/rmfc table --headless --gains $(GAINS) --out $(OUT)-headless

test: setup
	$(PY) -m pytest -q test

bench: setup
	$(PY) bench/headless.py
	$(PY) bench/stack.py
	$(PY) bench/window.py

clean:
	rm -rf build install log .pytest_cache

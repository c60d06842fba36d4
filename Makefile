# Two commands on a fresh machine: `make run` (the main job) and `make test` (the tests).
# Both create .venv and install the pinned dependencies (requirements.txt) first.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.rmfc-installed
OUT    ?= bags/table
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

run: setup
	$(VENV)/bin/rmfc table --headless --out $(OUT)

table-headless: setup
	$(VENV)/bin/rmfc table --headless --out $(OUT)

test: setup
	$(PY) -m pytest -q test

bench: setup
	$(PY) bench/headless.py

clean:
	rm -rf build install log .pytest_cache

# Two entry points (see README): `make demo` and `make test`.  Each creates the virtual environment
# on first use from pyproject.toml, so they work on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= egl

.PHONY: demo test lint bench rl reference clean

$(BIN)/dataplan: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev]"
	# byte-compile as a wheel install would: an editable install leaves that to the first import, which
	# does not write it where PYTHONDONTWRITEBYTECODE is set (then every process compiles from source)
	$(BIN)/python -m compileall -q dataplan_env dataplan_agent
	touch $(BIN)/dataplan

demo: $(BIN)/dataplan
	$(BIN)/dataplan demo

# the suite runs one worker per core, at most 4 (each holds about 0.5 GB); a test module stays on one
# worker, so its module fixtures (a quick `bench all`, a trained policy) are built once
test: $(BIN)/dataplan
	$(BIN)/ruff check dataplan_env dataplan_agent benchmarks tests
	$(BIN)/mypy
	$(BIN)/python -m pytest -q -n auto --maxprocesses 4 --dist loadscope

# the [rl] extra (torch CPU build first, then sb3-contrib and SuperSuit); `make demo` never installs it
rl: $(VENV)/.rl-installed

$(VENV)/.rl-installed: $(BIN)/dataplan
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e ".[dev,rl]"
	touch $@

# the [reference] extra: Aries through unified-planning, H3's reference planner (benchmarks/h3_reference.py)
reference: $(VENV)/.reference-installed

$(VENV)/.reference-installed: $(BIN)/dataplan
	$(BIN)/pip install --quiet -e ".[dev,reference]"
	touch $@

bench: $(BIN)/dataplan
	$(BIN)/python benchmarks/planning_speed.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache

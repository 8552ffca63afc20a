# Two commands for users: `make demo` and `make test` (see README.md).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
OUT ?= out

.PHONY: demo test lint benchmark clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

demo: $(VENV)/.installed
	$(BIN)/incapability simulate lift --record $(OUT)/lift.html --log $(OUT)/lift.json
	@echo "Open $(OUT)/lift.html in a browser (works offline): the robot"
	@echo "grasps the cup, cannot lift it, and lifts its elbow three times."

# Two workers (pytest-xdist); tests of one xdist_group share a worker and
# its session fixtures (tests/conftest.py). PYTEST_FLAGS adds options
# (`make test PYTEST_FLAGS=--durations=20`).
PYTEST_FLAGS ?=
test: $(VENV)/.installed
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup $(PYTEST_FLAGS)

lint: $(VENV)/.installed
	$(BIN)/ruff check systems models diagrams tests benchmarks
	$(BIN)/ruff format --check systems models diagrams tests benchmarks

benchmark: $(VENV)/.installed
	$(BIN)/python benchmarks/plan_speed.py
	$(BIN)/python benchmarks/simulate_speed.py

clean:
	rm -rf $(VENV) $(OUT) build *.egg-info

# make demo: the paper scenario on JSBSim (runs/paper/) and the plant cross-check (runs/crosscheck/)
# make test: the test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test crosscheck bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/ptetc run scenarios/paper.yaml --plant jsbsim --out runs/paper
	$(BIN)/ptetc crosscheck scenarios/crosscheck.yaml --out runs/crosscheck

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

clean:
	rm -rf $(VENV) runs

# make demo:    the paper scenario on JSBSim (runs/paper/) and the plant cross-check (runs/crosscheck/)
# make test:    the test suite, on two workers (pytest-xdist; after make chromium)
# make chromium: Debian's chromium (apt-get, as root) when missing: the HTML reports' browser tests
# make results: every run the docs quote (runs/results/), then the generated regions of
#               README.md and docs/*.md rewritten from them and docs/figures copied
# make hardening: ~600 bad inputs and faults thrown at the ptetc command; docs/hardening.md
# make lock:    re-resolve the dependencies and rewrite constraints.txt (the pinned versions)
# Every install is pinned by constraints.txt (pip install -c).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
PIN := --constraint constraints.txt

.PHONY: demo test chromium results hardening bench lock clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet $(PIN) --upgrade pip
	$(BIN)/pip install --quiet $(PIN) -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/ptetc run scenarios/paper.yaml --plant jsbsim --out runs/paper --force
	$(BIN)/ptetc crosscheck scenarios/crosscheck.yaml --out runs/crosscheck

test: $(STAMP) chromium
	$(BIN)/python -m pytest -q -n 2

# without root or apt-get the browser tests skip, saying why
chromium:
	@command -v chromium >/dev/null || apt-get install -y chromium || \
	  echo "make chromium: chromium is missing and could not be installed (root on Debian needed)"

results: $(STAMP)
	nice $(BIN)/python -m ptetc_fdm.studies.results --out runs/results --figures docs/figures README.md docs/*.md

hardening: $(STAMP)
	$(BIN)/python scripts/hardening.py --out docs/hardening.md

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

# pip, then the project's dependencies as pip resolves them today, in a scratch venv;
# constraints.txt keeps its comment header
lock:
	rm -rf .venv-lock
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/pip install --quiet --upgrade pip
	.venv-lock/bin/pip install --quiet -e '.[test]'
	{ grep '^#' constraints.txt; .venv-lock/bin/pip freeze --all --exclude-editable \
	  | grep -v -e '^#' -e '^setuptools==' -e '^wheel=='; } > constraints.txt.new
	mv constraints.txt.new constraints.txt
	rm -rf .venv-lock

clean:
	rm -rf $(VENV) runs

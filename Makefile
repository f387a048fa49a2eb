# Entry points for a fresh machine with Python 3.11+ (and python3-venv, make, Pango and the DejaVu
# fonts; see README). Each installs what it needs into .venv, one line per step; pip's output goes
# to .venv/install.log.
#   make report      run the pipeline on raw_data/ -> reports/forkride-report.pdf (installs only what that needs)
#   make test        the whole test suite, one process per core (CORES), 13-16 minutes on 2 cores (the workflow end to end included)
#   make test-fast   the tests that do not run the workflow, about 3-4 minutes on 2 cores
PYTHON ?= python3
VENV ?= .venv
CORES ?= 2
BIN := $(VENV)/bin
LOG := $(VENV)/install.log
PIP := $(BIN)/python -m pip install --quiet --disable-pip-version-check

.PHONY: report test test-fast lint install clean

install: $(VENV)/.installed

# the whole development environment: tests, lint, the cluster executors
$(VENV)/.installed: requirements.txt requirements/runtime.txt requirements/workflow.txt requirements/test.txt requirements/cluster.txt pyproject.toml | $(VENV)/bin/python
	@echo "forkride: installing the development environment (requirements.txt, exact versions) into $(VENV)"
	@$(PIP) -r requirements.txt >>$(LOG) 2>&1 || { tail -n 20 $(LOG); echo "forkride: pip failed; full log in $(LOG)"; exit 1; }
	@echo "forkride: installing forkride itself (editable, from scripts/)"
	@$(PIP) --no-deps -e . >>$(LOG) 2>&1 || { tail -n 20 $(LOG); echo "forkride: pip failed; full log in $(LOG)"; exit 1; }
	@touch $@ $(VENV)/.installed-workflow

# what a report needs: the package's run-time dependencies and Snakemake
$(VENV)/.installed-workflow: requirements/runtime.txt requirements/workflow.txt pyproject.toml | $(VENV)/bin/python
	@echo "forkride: installing what the report needs (requirements/workflow.txt, exact versions) into $(VENV)"
	@$(PIP) -r requirements/workflow.txt >>$(LOG) 2>&1 || { tail -n 20 $(LOG); echo "forkride: pip failed; full log in $(LOG)"; exit 1; }
	@$(PIP) --no-deps -e . >>$(LOG) 2>&1 || { tail -n 20 $(LOG); echo "forkride: pip failed; full log in $(LOG)"; exit 1; }
	@touch $@

$(VENV)/bin/python:
	@$(PYTHON) -c 'import sys; sys.exit("forkride needs Python 3.11 or newer; this is " + sys.version.split()[0]) if sys.version_info < (3, 11) else None'
	@$(PYTHON) -c 'import ensurepip' 2>/dev/null || { echo "forkride: $(PYTHON) cannot create virtual environments; Debian/Ubuntu: sudo apt-get install python3-venv"; exit 1; }
	@echo "forkride: creating the virtual environment $(VENV)"
	@$(PYTHON) -m venv $(VENV)

report: $(VENV)/.installed-workflow
	@echo "forkride: running the workflow on raw_data/ with $(CORES) cores (the demo data: 6-10 minutes on 2 cores, the truck's calibration included)"
	@$(BIN)/snakemake --cores $(CORES)

test: install
	@echo "forkride: the whole test suite in $(CORES) processes: 13-16 minutes on 2 cores (make test-fast: about 3-4 minutes)"
	$(BIN)/python -m pytest -n $(CORES)

test-fast: install
	@echo "forkride: the tests that do not run the workflow (pytest -m 'not slow') in $(CORES) processes: about 3-4 minutes on 2 cores"
	$(BIN)/python -m pytest -n $(CORES) -m "not slow"

lint: install
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint
	$(BIN)/snakemake --dry-run --quiet

clean:
	rm -rf results logs reports/*.pdf .snakemake

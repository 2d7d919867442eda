# Set-up and common jobs. `make demo` and `make test` each create .venv (if missing) and install.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
PIP := $(BIN)/python -m pip

.PHONY: install demo test bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml constraints.txt
	$(PIP) install --quiet -c constraints.txt -e ".[test,minigrid,ray,tensorboard]"
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m hilp demo

# one pytest worker per core (pytest-xdist); `.venv/bin/python -m pytest` alone runs them in one process.
# loadgroup: tests marked with one xdist_group (the plug-in tests, which install a package) share a worker
test: $(STAMP)
	$(BIN)/python -m pytest -n auto --dist loadgroup

BENCH_STAMP := $(VENV)/.installed-bench

$(BENCH_STAMP): $(STAMP)
	$(PIP) install --quiet -c constraints.txt -e ".[test,minigrid,ray,tensorboard,bench]"
	touch $(BENCH_STAMP)

# the benchmark-only extra (Stable-Baselines3 for the flat PPO baseline) is installed here, not by make test
bench: $(BENCH_STAMP)
	for f in benchmarks/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) build dist *.egg-info

# Set-up and everyday commands; see README.md.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TSTAMP := $(VENV)/.installed-test

.PHONY: run test lint bench bench-batch bench-startup bench-scale install install-test mona clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install -q -e .
	touch $@

$(TSTAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install -q -e '.[test,lint,batch]'
	touch $@ $(STAMP)

install: $(STAMP)
install-test: $(TSTAMP)

# The main job on the default problem.
run: $(STAMP)
	$(BIN)/tlplan solve problems/supermarket.yaml

# MONA backs the translator cross-check tests; install it from Debian when apt is usable.
mona:
	@if command -v mona >/dev/null 2>&1; then :; \
	elif command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  (apt-get install -y -qq mona >/dev/null 2>&1 || (apt-get update -qq >/dev/null 2>&1 && apt-get install -y -qq mona >/dev/null 2>&1)) \
	  || echo "note: could not install mona; its cross-check tests will be skipped"; \
	else echo "note: apt not usable; mona cross-check tests will be skipped"; fi

# pytest's exit 5 (no tests collected) is turned into a failure, never a silent pass.
test: $(TSTAMP) mona
	@$(BIN)/python -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests" >&2; exit 1; fi; exit $$rc

# Style and static checks (configured in pyproject.toml).
lint: $(TSTAMP)
	$(BIN)/ruff check tlplan tests
	$(BIN)/ruff format --check tlplan tests
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/tlplan bench --output docs/benchmarks.md

# Campaigns: tlplan batch in one process, on 1 and 2 workers, against tlplan solve processes (about 8 minutes).
bench-batch: $(TSTAMP)
	$(BIN)/tlplan bench --batch --output docs/batch-benchmarks.md

# First runs, cold and warm JIT cache (a few minutes): its section of docs/benchmarks.md.
bench-startup: $(STAMP)
	$(BIN)/tlplan bench --startup --output docs/benchmarks.md

# phi1 on a USA-sized generated map (some 20 minutes, 1.4 GB + 2.3 GB of disk): docs/benchmarks-scale.md.
bench-scale: $(STAMP)
	$(BIN)/tlplan bench --scale --runs 2 --output docs/benchmarks-scale.md

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .mypy_cache

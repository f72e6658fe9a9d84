# Two commands for a fresh machine:
#   make run    set up .venv (when missing or stale) and run the Fig. 4 scenario end to end
#   make test   set up .venv (when missing or stale) and run the test suite
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
EXPERIMENT ?= experiments/fig4_creature.toml

.PHONY: run test lint bench clean-venv

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/swarm-mj run $(EXPERIMENT) --out runs/fig4_creature

test: $(STAMP)
	$(VENV)/bin/python -m pytest

lint: $(STAMP)
	$(VENV)/bin/ruff check swarm_mj tests

bench: $(STAMP)
	$(VENV)/bin/swarm-mj bench

clean-venv:
	rm -rf $(VENV)

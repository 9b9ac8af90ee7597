# Two commands: `make test` and `make demo`. Both build .venv idempotently from constraints.txt.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test demo lint bench clean

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --disable-pip-version-check -c constraints.txt -e '.[dev,ray,mcap,xosc,carla]'
	touch $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check src tests
	$(BIN)/ruff format --check src tests

test: $(STAMP) lint
	$(BIN)/pytest -n 2 --durations=15 tests

demo: $(STAMP)
	$(BIN)/asildrive rules check
	$(BIN)/asildrive decide --example red_light_heavy_rain
	$(BIN)/asildrive run --scenario random --seed 0 --episodes 5 --out runs/demo --report

bench: $(STAMP)
	$(BIN)/asildrive bench decision --states 10000
	$(BIN)/asildrive bench sim --ticks 2000

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache

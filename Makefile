# garmentfw: `make demo` and `make test` set everything up on a fresh machine, then run.
# Setup (.ci/setup) installs missing system packages, creates .venv from Python 3.12 and installs
# the core and every plugin editable; it reinstalls only when a pyproject changed.

VENV ?= .venv
BIN := $(VENV)/bin
PYTEST_ARGS ?=

.PHONY: setup demo test lint bench clean help

help:
	@echo "make demo   - set up if needed, then run the default recipe end to end"
	@echo "make test   - set up if needed, then run the whole test suite"
	@echo "make lint   - ruff, and mypy on garmentfw/ and the SAPIEN plugin"
	@echo "make bench  - every registered benchmark (installs the bench extra, Newton, if missing)"

setup:
	@VENV=$(VENV) .ci/setup

demo: setup
	$(BIN)/garmentfw run

test: setup
	$(BIN)/ruff check garmentfw plugins tests hydra_plugins docs/examples
	$(BIN)/mypy garmentfw plugins/sapien_cloth/garmentfw_sapien_cloth plugins/apsnet/garmentfw_apsnet plugins/flingbot/garmentfw_flingbot plugins/cloth_funnels/garmentfw_cloth_funnels plugins/deeplab_keypoints/garmentfw_deeplab_keypoints plugins/repro/garmentfw_repro
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

lint: setup
	$(BIN)/ruff check garmentfw plugins tests
	$(BIN)/mypy garmentfw plugins/sapien_cloth/garmentfw_sapien_cloth plugins/apsnet/garmentfw_apsnet plugins/flingbot/garmentfw_flingbot plugins/cloth_funnels/garmentfw_cloth_funnels plugins/deeplab_keypoints/garmentfw_deeplab_keypoints plugins/repro/garmentfw_repro

# Benchmarks report ratios against a peer measured in the same run: `bench cloth` needs Newton,
# the SAPIEN plugin's `bench` extra, which setup leaves out (large, for benchmarks only).
bench: setup
	@$(BIN)/python -c "import newton, warp" 2>/dev/null || { \
		echo "garmentfw: installing the bench extra (Newton, the peer cloth solver)..." >&2; \
		$(BIN)/python -m pip --disable-pip-version-check -q install -e "plugins/sapien_cloth[bench]"; }
	@for name in $$($(BIN)/garmentfw bench --list | awk '{print $$1}'); do \
		echo "== $$name"; $(BIN)/garmentfw bench $$name || exit 1; done

clean:
	rm -rf runs multirun outputs .pytest_cache .mypy_cache .ruff_cache

# Two entry points (README): `make demo` runs the main job, `make test` runs the tests.
# Both run scripts/setup.sh first: Vulkan software renderer if no GPU, .venv, torch, package.
VENV ?= .venv
BIN := $(VENV)/bin
DEMO_OUT ?= runs/demo

.PHONY: setup demo test test-slow clean-venv

setup:
	@bash scripts/setup.sh

demo: setup
	$(BIN)/a3d-bench assets build
	$(BIN)/a3d-bench assets verify
	$(BIN)/a3d-bench doctor
	$(BIN)/a3d-bench assets render --out $(DEMO_OUT)/catalog-contact-sheet.png

test: setup
	$(BIN)/python -m pytest

test-slow: setup
	$(BIN)/python -m pytest -m slow

clean-venv:
	rm -rf $(VENV)

# Two entry points (README): `make demo` runs the main job, `make test` runs the tests.
# `make speed` times the code (benchmarks/); the results table is `a3d-bench benchmark`, not a make target.
# Both run scripts/setup.sh first: Vulkan software renderer if no GPU, .venv, torch, package.
VENV ?= .venv
BIN := $(VENV)/bin
DEMO_OUT ?= runs/demo
# pytest-xdist processes for `make test` (TEST_WORKERS=0 runs in one process). Whole files go to a
# worker (--dist loadfile) so a module's fixtures (a Ray head, a small dataset) are built once.
TEST_WORKERS ?= 2

.PHONY: setup demo test test-unit test-slow speed mutation clean-venv

setup:
	@bash scripts/setup.sh

demo: setup
	$(BIN)/a3d-bench assets build
	$(BIN)/a3d-bench assets verify
	$(BIN)/a3d-bench doctor
	$(BIN)/a3d-bench assets render --out $(DEMO_OUT)/catalog-contact-sheet.png
	$(BIN)/a3d-bench evaluate --method random --task screw --split train --episodes 5 --rounds 1 --overwrite \
		--out $(DEMO_OUT)/eval/screw-train-random --rerun $(DEMO_OUT)/screw-random.rrd
	$(BIN)/a3d-bench evaluate --method heuristic --task screw --split train --episodes 5 --rounds 1 --overwrite \
		--out $(DEMO_OUT)/eval/screw-train-heuristic --rerun $(DEMO_OUT)/screw-heuristic.rrd
	$(BIN)/a3d-bench evaluate --method heuristic-adaptive --task screw --split train --episodes 5 --rounds 1 --overwrite \
		--out $(DEMO_OUT)/eval/screw-train-heuristic-adaptive --rerun $(DEMO_OUT)/screw-heuristic-adaptive.rrd
	$(BIN)/a3d-bench report --runs $(DEMO_OUT)/eval
	@echo "Rerun recordings: $(DEMO_OUT)/screw-random.rrd $(DEMO_OUT)/screw-heuristic.rrd $(DEMO_OUT)/screw-heuristic-adaptive.rrd (open with: $(BIN)/rerun FILE)"

# speed figures (docs/results.md); AGAINST=REV also measures git revision REV side by side
speed: setup
	$(BIN)/python benchmarks/trials.py $(if $(AGAINST),--against $(AGAINST))
	$(BIN)/python benchmarks/render.py
	$(BIN)/python benchmarks/generate.py $(if $(AGAINST),--against $(AGAINST))
	$(BIN)/python benchmarks/a3d.py
	$(BIN)/python benchmarks/dp3.py

test: setup
	$(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadfile

# the fast tier alone (pure rules, no simulator, no training: under a minute); tests/README.md
test-unit: setup
	$(BIN)/python -m pytest tests/unit -p no:xdist

test-slow: setup
	$(BIN)/python -m pytest -m slow

# mutation testing of the pure rule modules (pyproject.toml [tool.mutmut]; docs/extending.md); not in `make test`
mutation: setup
	$(BIN)/python -m pip install -q "mutmut==3.10.0"
	rm -rf mutants
	$(BIN)/mutmut run
	$(BIN)/mutmut results

clean-venv:
	rm -rf $(VENV)

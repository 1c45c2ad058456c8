# sake_sim: `make sim` sets up and launches the simulator, `make test` sets up and runs every test.
SHELL := /bin/bash
ENV := source scripts/env.sh &&
ARGS ?=

.PHONY: setup sim test test-fast test-unit bench fidelity urdf learn
setup:
	bash scripts/setup.sh

sim: setup
	$(ENV) roslaunch sake_sim sim.launch $(ARGS)

test: setup
	$(ENV) python -m pytest test $(ARGS)

test-unit: setup
	$(ENV) python -m pytest test/unit $(ARGS)

test-fast: setup
	$(ENV) python -m pytest test -m "not slow" $(ARGS)

bench: setup
	$(ENV) python bench/bench_engines.py

fidelity: setup
	$(ENV) python bench/fidelity.py

# the learning evaluation of the README (docs/learning): CMA-ES per reward and engine
learn: setup
	$(ENV) python -m sake_sim.learn.evaluate --budget 24 --train-seeds 2 --test-seeds 10 --jobs 2 --out docs/learning $(ARGS)

urdf: setup
	$(ENV) python -m sake_sim.model.build_urdf

# The project's entry points. `make demo` and `make test` do all set-up themselves.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE ?= cmake
VENV_PYTHON := .venv/bin/python

.PHONY: setup configure build test test-cpp test-python bench demo lint format clean

setup:
	./scripts/setup.sh

configure:
	$(CMAKE) -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: setup configure
	$(CMAKE) --build $(BUILD_DIR) -j $(JOBS)

test: build
	$(MAKE) --no-print-directory test-cpp test-python

test-cpp:
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

test-python:
	BARN_BUILD_DIR=$(abspath $(BUILD_DIR)) $(VENV_PYTHON) -m pytest -q tests/python

bench: build
	./scripts/bench.sh $(BUILD_DIR)

demo: build
	./scripts/demo.sh $(BUILD_DIR)

lint:
	./scripts/lint.sh

format:
	./scripts/lint.sh --fix

clean:
	rm -rf $(BUILD_DIR)

# metaacl: the two commands a newcomer needs are `make run` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build test run bench clean

all: build

deps:
	scripts/install-deps

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The quickstart: one 200,000-episode ALP-GMM run on the toy environment (about a second).
run: build
	$(BUILD)/metaacl train --env toy --teacher alp-gmm --seed 1 --out results/quickstart --overwrite
	@echo "--- results/quickstart/summary.json"
	@cat results/quickstart/summary.json

# Speed and memory, side by side with the Python references (installs python3-sklearn).
bench: build
	scripts/install-deps --bench
	$(BUILD)/bench/gmm_select
	$(BUILD)/bench/toy_run --seeds 5 --threads 2

clean:
	rm -rf $(BUILD)

# metaacl: the two commands a newcomer needs are `make run` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build test check test-sanitize run bench clean

all: build

deps:
	scripts/install-deps
	scripts/python-env

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Formatting and size of the C++ files of src/, apps/, python/src/ (a few seconds): clang-format
# clean, no line over 100 columns, no function over 80 lines, no file over 400 (scripts/check).
check:
	scripts/install-deps
	scripts/check

# Every test under AddressSanitizer and UndefinedBehaviorSanitizer, in its own build folder
# (a first build takes about 15 minutes on 2 cores). Any report fails the test that made it.
SANITIZE_BUILD ?= build-sanitize
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMETAACL_SANITIZE=ON \
	  -DMETAACL_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_stack_use_after_return=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  METAACL_TEST_SLOWDOWN=6 ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS)

# The quickstart: the whole Meta-ACL pipeline on the toy environment (about 40 s on 2 cores):
# a classroom builds the history H, then AGAIN-R, IN-R, ALP-GMM and Random train new students.
# Prints the results table; plots go to results/quickstart/plots. Rerunning resumes (nothing to do).
run: build
	$(BUILD)/metaacl run configs/quickstart.yaml --out results/quickstart

# Speed and memory, side by side with the Python references (installs python3-sklearn).
bench: build
	scripts/install-deps --bench
	$(BUILD)/bench/gmm_select
	$(BUILD)/bench/toy_run --seeds 5 --threads 2
	$(BUILD)/bench/box2d_step

clean:
	rm -rf $(BUILD)

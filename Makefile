# The two commands of the README. Each installs what is missing, configures
# once, builds incrementally and then runs.
#   make run   - a simulated team on this host (release build)
#   make test  - the whole test suite through ctest (dev build: ASan + UBSan)
#   make experiments - the thesis's experiments, docs/results.md (release build)
JOBS ?= $(shell nproc)
RUN_PRESET ?= release
TEST_PRESET ?= dev

.PHONY: run test deps bench experiments clean
# Configured build trees stay (make would delete them as intermediate files).
.PRECIOUS: build/%/build.ninja

deps:
	@scripts/install-deps

build/%/build.ninja: | deps
	cmake --preset $*

build-%: deps build/%/build.ninja
	cmake --build --preset $* -j $(JOBS)

run: build-$(RUN_PRESET)
	scripts/run-default

test: build-$(TEST_PRESET)
	ctest --preset $(TEST_PRESET)

bench: build-release
	bench/run-all

experiments: build-release
	scripts/experiments

clean:
	rm -rf build

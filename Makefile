# fxsmc entry points: make deps | build | test | reproduce
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT ?= results/paper

FUZZ_SECONDS ?= 60

.PHONY: deps build test reproduce lint asan fuzz clean

deps:
	./scripts/deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

test: build
	ctest --preset release -j $(JOBS)

reproduce: build
	./build/bin/fxsmc reproduce --out $(OUT)

lint: build
	./scripts/lint.sh

asan: deps
	cmake --preset asan-ubsan
	cmake --build --preset asan-ubsan -j $(JOBS)
	ctest --preset asan-ubsan -j $(JOBS)

# libFuzzer over the configuration parser for FUZZ_SECONDS (clang; crashes land in build-fuzz/crashes).
fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS)
	./scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf build build-dev build-asan build-fuzz

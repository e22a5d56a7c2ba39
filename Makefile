# fxsmc entry points: make deps | build | test | reproduce
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT ?= results/paper

.PHONY: deps build test reproduce lint asan clean

deps:
	./scripts/deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

test: build
	ctest --preset release -j $(JOBS)

reproduce: build
	./build/bin/fxsmc reproduce --out $(OUT)

lint:
	./scripts/lint.sh

asan: deps
	cmake --preset asan-ubsan
	cmake --build --preset asan-ubsan -j $(JOBS)
	ctest --preset asan-ubsan -j $(JOBS)

clean:
	rm -rf build build-dev build-asan

# fxsmc entry points: make deps | build | test | reproduce | docs
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT ?= results/paper

.PHONY: deps build test reproduce docs lint asan clean

deps:
	./scripts/deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

test: build
	ctest --preset release -j $(JOBS)

reproduce: build
	./build/bin/fxsmc reproduce --out $(OUT)

# Regenerates the marked blocks of docs/reproduction.md (and docs/figures/*.png) from a fresh run;
# the hand-written text around the blocks is left alone.
docs: reproduce
	./build/bin/fxsmc report $(OUT) --update docs/reproduction.md

lint:
	./scripts/lint.sh

asan: deps
	cmake --preset asan-ubsan
	cmake --build --preset asan-ubsan -j $(JOBS)
	ctest --preset asan-ubsan -j $(JOBS)

clean:
	rm -rf build build-dev build-asan

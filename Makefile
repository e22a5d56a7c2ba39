# fxsmc entry points: make deps | build | test | reproduce (and docs | bench | lint | asan | web)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT ?= results/paper

BENCH_OUT ?= results/bench
BENCH_ARGS ?=
FUZZ_SECONDS ?= 60

.PHONY: deps build test reproduce docs bench bench-deps lint asan fuzz clean web web-deps web-serve web-test

deps:
	./scripts/deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

test: build
	ctest --preset release -j $(JOBS)

reproduce: build
	./build/bin/fxsmc reproduce --out $(OUT) --force

# Peers (Octave, Python), agreement check, interleaved timings, Google Benchmark, scaling:
# writes $(BENCH_OUT)/results.json. E.g. make bench BENCH_ARGS="--reps 5 --octave-t-final 2"
bench-deps:
	./scripts/deps.sh --bench

bench: build bench-deps
	/usr/bin/python3 bench/compare.py --out $(BENCH_OUT) $(BENCH_ARGS)

# Regenerates the marked blocks of docs/reproduction.md (and docs/figures/*.png) from a fresh run;
# the hand-written text around the blocks is left alone.
docs: reproduce
	./build/bin/fxsmc report $(OUT) --update docs/reproduction.md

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

# The browser explorer (docs/web.md): the library compiled to WebAssembly by Debian's emscripten,
# the page bundled by esbuild into web/dist/ (static files, no CDN). NODE_PATH: Debian's
# emscripten finds its acorn (node-acorn) there.
WEB_OUT ?= results/web
web-deps:
	./scripts/deps.sh --web

web: web-deps
	cd web && NODE_PATH=/usr/share/nodejs cmake --preset wasm && NODE_PATH=/usr/share/nodejs cmake --build --preset wasm -j $(JOBS)
	node web/build.mjs

web-serve: web
	node web/serve.mjs --dir web/dist --port 8000

# Headless Chromium (puppeteer-core) against the native CLI: writes $(WEB_OUT)/web-test.json and a
# screenshot.
web-test: web build
	node web/tests/browser.test.mjs --dist web/dist --cli build/bin/fxsmc --out $(WEB_OUT)

clean:
	rm -rf build build-dev build-asan build-fuzz web/build web/dist

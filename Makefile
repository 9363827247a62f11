# contact-ekf: `make run` builds and serves the app, `make test` runs every
# test. Both install what is missing first (scripts/setup.sh).

PORT ?= 8080
CARGO_TEST = cargo test --release --features cli

.PHONY: run test lint test-native test-wasm test-node test-browser test-fuzz test-types test-package fuzz bench setup pkg pkg-node package dist clean

run: pkg
	node scripts/serve.mjs $(PORT)

setup:
	scripts/setup.sh all

# wasm-pack's own wasm-opt is off (Cargo.toml); binaryen's from npm runs here,
# for size (-Oz --gufa --converge: 22 KB less than -O3 and the filter as fast).
WASM_OPT = node_modules/.bin/wasm-opt -Oz --gufa --converge --enable-bulk-memory --enable-nontrapping-float-to-int \
	--enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue

pkg:
	scripts/setup.sh build
	wasm-pack build --release --target web --out-dir pkg --no-pack
	$(WASM_OPT) pkg/contact_ekf_bg.wasm -o pkg/contact_ekf_bg.wasm

pkg-node:
	scripts/setup.sh build
	wasm-pack build --release --target nodejs --out-dir pkg-node --no-pack
	$(WASM_OPT) pkg-node/contact_ekf_bg.wasm -o pkg-node/contact_ekf_bg.wasm

test: setup
	$(MAKE) lint test-native test-wasm test-node test-browser test-fuzz test-types test-package

# rustfmt, clippy natively and for the browser, and the API docs, warnings as
# errors; the estimation core without plotters (no default features) builds
# and passes its unit tests.
lint:
	cargo fmt --check
	cargo clippy --release --all-targets --features cli -- -D warnings
	cargo clippy --release --lib --no-default-features -- -D warnings
	cargo test --release --lib --no-default-features --quiet
	cargo clippy --release --all-targets --target wasm32-unknown-unknown -- -D warnings
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps

test-native:
	$(CARGO_TEST)

# The integration tests of tests/*.rs under Node too (each `#[test]` is a
# wasm-bindgen test there). Release: the debug build takes minutes to run the
# Monte Carlo and property tests, the release one seconds.
test-wasm:
	wasm-pack test --node --release

# The npm package (dist/contact-ekf-<version>.tgz): the web target for the
# browser and bundlers, the nodejs one for Node (require and import), with the
# package's own package.json written by scripts/package.mjs.
package: pkg pkg-node
	node scripts/package.mjs

# The tarball installed offline into an empty project and used from Node
# (ESM and CommonJS) and in Chromium (the web files and an esbuild bundle)
# under a strict Content-Security-Policy.
test-package: package
	scripts/setup.sh browser
	node --test --test-concurrency=1 tests/package/

test-node: pkg-node
	node --test tests/node/

test-browser: pkg dist
	node --test --test-concurrency=1 tests/browser/

# The package's .d.ts under tsc --strict: an example of the API compiles,
# and a config with mistyped keys does not, with errors that name them.
TSC = node_modules/.bin/tsc --strict --noEmit --target esnext --module esnext --moduleResolution bundler --lib esnext,dom
test-types: pkg
	$(TSC) tests/types/uses-the-api.ts
	@out=$$($(TSC) tests/types/mistyped-key.ts 2>&1); status=$$?; echo "$$out"; \
	if [ $$status -eq 0 ]; then echo "test-types: tests/types/mistyped-key.ts compiled, and must not"; exit 1; fi; \
	for key in sedd alhpa_deg; do \
	  echo "$$out" | grep -q "'$$key' does not exist" || { echo "test-types: no error names '$$key'"; exit 1; }; \
	done; \
	echo "test-types: the example compiles; the mistyped keys are refused by name"

# A seeded share of the fuzzer, light cases only: a few minutes.
test-fuzz: pkg-node
	node tests/fuzz/fuzz.mjs --cases 3000 --seed 1 --light

# The whole fuzzer: 100,000 cases (SEED=n for another seed).
SEED ?= 1
fuzz: pkg-node
	node tests/fuzz/fuzz.mjs --cases 100000 --seed $(SEED)

# The worker of the single-file page is a classic script: the same compiled
# .wasm, bound by wasm-bindgen for its no-modules target.
dist: pkg
	wasm-bindgen --target no-modules --no-typescript --out-dir pkg-worker target/wasm32-unknown-unknown/release/contact_ekf.wasm
	node scripts/dist.mjs

bench: setup pkg pkg-node
	cargo bench --bench contact
	node bench/wasm.cjs
	node bench/montecarlo.cjs
	python3 -c "import filterpy" 2>/dev/null || pip install --quiet filterpy
	python3 bench/filterpy_reference.py
	python3 bench/filterpy_ukf.py target/bench/ukf.json | head -n 2
	node bench/browser.mjs

clean:
	rm -rf target pkg pkg-node pkg-worker node_modules test-output dist

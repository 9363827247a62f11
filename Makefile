# contact-ekf: `make run` builds and serves the app, `make test` runs every
# test. Both install what is missing first (scripts/setup.sh).

PORT ?= 8080
CARGO_TEST = cargo test --release

.PHONY: run test test-native test-wasm test-node test-browser bench setup pkg pkg-node dist clean

run: pkg
	@echo "contact-ekf: serving http://127.0.0.1:$(PORT)/"
	python3 -m http.server $(PORT) --bind 127.0.0.1

setup:
	scripts/setup.sh all

# wasm-pack's own wasm-opt is off (Cargo.toml); binaryen's from npm runs here.
WASM_OPT = node_modules/.bin/wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int \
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
	$(MAKE) test-native test-wasm test-node test-browser

test-native:
	$(CARGO_TEST)

test-wasm:
	wasm-pack test --node

test-node: pkg-node
	node --test tests/node/

test-browser: pkg dist
	node --test --test-concurrency=1 tests/browser/

dist: pkg
	node scripts/dist.mjs

bench: setup pkg pkg-node
	cargo bench --bench contact
	node bench/wasm.cjs
	node bench/montecarlo.cjs
	python3 -c "import filterpy" 2>/dev/null || pip install --quiet filterpy
	python3 bench/filterpy_reference.py
	node bench/browser.mjs

clean:
	rm -rf target pkg pkg-node node_modules test-output dist

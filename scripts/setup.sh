#!/usr/bin/env bash
# Installs what building and testing contact-ekf needs, skipping what is present:
# clippy, the wasm32 target, wasm-pack, the wasm-bindgen CLI matching Cargo.lock, the
# npm packages of package-lock.json (binaryen's wasm-opt, esbuild, playwright-core,
# axe-core, typescript), and Debian's Chromium.
# Usage: scripts/setup.sh [build|browser|all]   (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}

say() { echo "setup: $*"; }

rust_tools() {
  for tool in clippy rustfmt; do
    if ! cargo "${tool/rustfmt/fmt}" --version >/dev/null 2>&1; then
      say "adding $tool (make lint)"
      rustup component add "$tool"
    fi
  done
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    say "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
  if ! command -v wasm-pack >/dev/null 2>&1; then
    say "installing wasm-pack (about 2 minutes)"
    cargo install wasm-pack
  fi
  local want
  want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
  if [ -z "$want" ]; then
    echo "setup: Cargo.lock names no wasm-bindgen version" >&2
    exit 1
  fi
  local have=""
  if command -v wasm-bindgen >/dev/null 2>&1; then
    have=$(wasm-bindgen --version | awk '{ print $2 }')
  fi
  if [ "$have" != "$want" ]; then
    say "installing wasm-bindgen-cli $want (have: ${have:-none}; about 3 minutes)"
    cargo install wasm-bindgen-cli --version "$want" --force
  fi
}

npm_packages() {
  if [ ! -x node_modules/.bin/wasm-opt ] || [ ! -x node_modules/.bin/esbuild ] || [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/axe-core ] || [ ! -x node_modules/.bin/tsc ]; then
    say "installing npm packages"
    npm ci --no-audit --no-fund
  fi
}

chromium_browser() {
  if [ ! -x /usr/bin/chromium ]; then
    say "installing Debian's chromium"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
  fi
}

case "$what" in
  build) rust_tools; npm_packages ;;
  browser) npm_packages; chromium_browser ;;
  all) rust_tools; npm_packages; chromium_browser ;;
  *) echo "usage: $0 [build|browser|all]" >&2; exit 2 ;;
esac

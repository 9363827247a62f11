#!/usr/bin/env bash
# Installs what building and testing contact-ekf needs, skipping what is present:
# the wasm32 target, wasm-pack, the wasm-bindgen CLI matching Cargo.lock,
# Debian's Chromium, and the npm packages of package-lock.json.
# Usage: scripts/setup.sh [rust|browser|all]   (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}

say() { echo "setup: $*"; }

rust_tools() {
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

browser_tools() {
  if [ ! -x /usr/bin/chromium ]; then
    say "installing Debian's chromium"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
  fi
  if [ ! -d node_modules/playwright-core ]; then
    say "installing npm packages"
    npm ci --no-audit --no-fund
  fi
}

case "$what" in
  rust) rust_tools ;;
  browser) browser_tools ;;
  all) rust_tools; browser_tools ;;
  *) echo "usage: $0 [rust|browser|all]" >&2; exit 2 ;;
esac

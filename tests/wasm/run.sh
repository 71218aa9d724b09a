#!/usr/bin/env bash
# Tests of the WebAssembly front-end (called by scripts/test.sh):
#  1. Node: the wasm build gives the native numbers (mass matrix, forward dynamics, Jacobians,
#     100-step simulations) to 1e-12 — against the native `cfsr eval` CLI and the native
#     facade simulator (example native_simulation) — and flies missions in every mode as
#     native `cfsr run` (tests/wasm/test_mission.mjs), the capture of a free target with its
#     pose equal to native `--series` (tests/wasm/test_capture.mjs); plus the error paths; the URDF mesh
#     triangles equal the native loader's (tests/wasm/test_mesh.mjs).
#  2. Browser: the page of web/ in Debian's headless chromium over the DevTools protocol.
# Needs node and chromium on PATH. CFSR_BIN: a native `cfsr` binary (built here if unset);
# PYTHON: an interpreter with pytest (default .venv/bin/python, else python3).
set -euo pipefail
cd "$(dirname "$0")/../.."
target_dir="${CARGO_TARGET_DIR:-target}"
python="${PYTHON:-$( [ -x .venv/bin/python ] && echo .venv/bin/python || echo python3 )}"

scripts/web.sh --build-only

pkg=$(mktemp -d)
trap 'rm -rf "$pkg"' EXIT
wasm-bindgen --target nodejs --out-dir "$pkg" "$target_dir/wasm32-unknown-unknown/release/cfsr_wasm.wasm"

cargo build --locked -p cfsr-wasm --example native_simulation --example native_mesh
cfsr_bin="${CFSR_BIN:-}"
if [ -z "$cfsr_bin" ]; then
  cargo build --release --locked --bin cfsr --no-default-features --features cli
  cfsr_bin="$target_dir/release/cfsr"
fi

echo "-- node $(node --version): wasm vs native"
CFSR_WASM_PKG="$pkg" CFSR_BIN="$cfsr_bin" CFSR_NATIVE_SIM="$target_dir/debug/examples/native_simulation" \
  node --test tests/wasm/test_node.mjs tests/wasm/test_mission.mjs tests/wasm/test_capture.mjs
# The Panda and UR5 meshes of example-robot-data (tests/requirements.txt) in the venv.
mesh_root="$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix/share/example-robot-data/robots"
CFSR_WASM_PKG="$pkg" CFSR_NATIVE_MESH="$target_dir/debug/examples/native_mesh" CFSR_MESH_ROOT="$mesh_root" \
  node --test tests/wasm/test_mesh.mjs

echo "-- $(chromium --version 2>/dev/null || echo chromium), headless, DevTools protocol: the page"
CFSR_NATIVE_MESH="$target_dir/debug/examples/native_mesh" "$python" -m pytest -q tests/wasm/test_browser.py

#!/usr/bin/env bash
# Forward dynamics (ABA) per call, WebAssembly in Node vs native, on the same machine in one
# run: the release wasm of crates/cfsr-wasm called from JavaScript (tests/wasm/bench_node.mjs:
# Robot.forward_dynamics with its argument and result copies, DynamicsWorkspace through its
# views, and forward_dynamics_batch) and the native example forward_dynamics_timing (plain
# `--release`, no target-cpu=native, like the wasm). Same 1000 states, median of 201 rounds;
# native and wasm alternate REPEAT times (default 3), each column keeps its lowest median.
# Prints the README's table.
set -euo pipefail
cd "$(dirname "$0")/../.."
target_dir="${CARGO_TARGET_DIR:-target}"

scripts/web.sh --build-only >/dev/null
pkg=$(mktemp -d)
trap 'rm -rf "$pkg"' EXIT
wasm-bindgen --target nodejs --out-dir "$pkg" "$target_dir/wasm32-unknown-unknown/release/cfsr_wasm.wasm"
cargo build --release --locked -p cfsr-wasm --example forward_dynamics_timing
native="$target_dir/release/examples/forward_dynamics_timing"

field() { sed -E "s/.*\"$1\": ?([0-9.]+).*/\1/"; }
repeat="${REPEAT:-3}"
echo "| robot | nv | native (ns) | wasm \`Robot.forward_dynamics\`, one call per state (ns) | ratio | wasm \`DynamicsWorkspace\`, one call per state (ns) | ratio | wasm \`forward_dynamics_batch\` (ns/state) | ratio | target |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for urdf in "" tests/fixtures/urdf/ur5_robot.urdf tests/fixtures/urdf/panda.urdf; do
  # Native and wasm alternate $repeat times; each column keeps its best (lowest) median, the
  # run least disturbed by the other jobs of a shared machine.
  rows=""
  for _ in $(seq "$repeat"); do
    n=$("$native" $urdf)
    w=$(node tests/wasm/bench_node.mjs "$pkg" $urdf)
    rows+="$(echo "$n" | field ns_per_call) $(echo "$w" | field ns_per_call) $(echo "$w" | field ns_per_call_workspace) $(echo "$w" | field ns_per_state_batch)"$'\n'
  done
  name=$(echo "$n" | sed -E 's/.*"robot": ?"([^"]+)".*/\1/')
  nv=$(echo "$n" | sed -E 's/.*"nv": ?([0-9]+).*/\1/')
  printf "%s" "$rows" | awk -v name="$name" -v nv="$nv" '
    { for (i = 1; i <= 4; i++) if (NR == 1 || $i < best[i]) best[i] = $i }
    function cell(t) { r = t / best[1]; return sprintf("%.0f | %.2f× (%s)", t, r, (r <= 2 ? "met" : "not met")) }
    END { printf "| %s | %d | %.0f | %s | %s | %s | ≤ 2× |\n", name, nv, best[1], cell(best[2]), cell(best[3]), cell(best[4]) }'
done
echo "(node $(node --version); native: cargo --release without target-cpu=native, as the wasm)"

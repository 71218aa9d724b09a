#!/usr/bin/env bash
# cfsr vs its references in one run, each reference harness right before its cfsr counterpart,
# then the comparison tables (Markdown) on stdout and in target/bench-table.md, and the page
# docs/benchmarks.md (the tables with the command, machine, rustc version and date). Suites:
#   dynamics    Pinocchio C++ harness, then `cargo bench --bench dynamics` (aba/crba/rnea, chain sweep)
#   simulation  MuJoCo mj_step RK4 harness, then `cargo bench --bench simulation` (rk4_step/ur5_env)
#   mission     `cargo bench --bench mission` (one mission step, the built-in run without and with its log)
#   python      tests/python/bench_forward_dynamics.py (Robot.forward_dynamics against pin.aba, per call
#               and batched) on the crates/cfsr-py wheel, built and installed into .venv first
#               (also for simulation, whose MuJoCo model export reads it)
#   wasm        tests/wasm/bench.sh (ABA in Node's WebAssembly against native)
#
# Environment: BENCH_SUITES   suites to run, space-separated (default "dynamics simulation mission
#                             python wasm");
#              BENCH_TARGET_DIR  cargo target dir of the native build (default target/native);
#              BENCH_CRITERION_ARGS  extra arguments of the criterion executables, e.g.
#                             "--warm-up-time 0.1 --measurement-time 0.2 --noplot" for a quick check
#                             (criterion's command line overrides the benches' own settings);
#              BENCH_PAGE     page to write (default docs/benchmarks.md).
set -euo pipefail
cd "$(dirname "$0")/.."
suites="${BENCH_SUITES:-dynamics simulation mission python wasm}"
# The load before the first suite, recorded on the page (benches/write_page.py).
export BENCH_LOAD_START="$(cut -d" " -f1-3 /proc/loadavg 2>/dev/null || true)"
target_dir="${BENCH_TARGET_DIR:-target/native}"
# Builds `cargo bench --bench $1` and prints the path of its executable. Same code-generation
# footing as the Pinocchio side (-march=native); a separate target dir keeps the portable build
# untouched.
build_cfsr_bench() {
  RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$target_dir" \
    cargo bench --bench "$1" --locked --no-run --message-format=json-render-diagnostics \
    | .venv/bin/python -c 'import json, sys
exes = [m["executable"] for m in map(json.loads, sys.stdin)
        if m.get("reason") == "compiler-artifact" and m.get("executable") and "bench" in m["target"]["kind"]]
print(exes[-1])'
}
# Reference harness of each criterion suite (`true`: none); python and wasm are scripts of their own.
declare -A reference=([dynamics]=benches/pinocchio/run.sh [simulation]=benches/mujoco/run.sh [mission]=true)
declare -A script=([python]=tests/python/bench_forward_dynamics.py [wasm]=tests/wasm/bench.sh)
rust_suites=""
for suite in $suites; do
  if [[ -n "${reference[$suite]:-}" ]]; then
    rust_suites="$rust_suites $suite"
  elif [[ -z "${script[$suite]:-}" ]]; then
    echo "run_all.sh: error: unknown suite '$suite' in BENCH_SUITES (dynamics, simulation, mission, python, wasm)" >&2
    exit 1
  fi
done
# The current sources as a release wheel in .venv (maturin, as tests/packaging/check_wheel.sh):
# the python suite times it, and the MuJoCo harness (simulation) exports its model and states
# through it, so it is installed before the first suite.
case " $suites " in
  *" python "* | *" simulation "*)
    wheels="$(mktemp -d)"
    (cd crates/cfsr-py && ../../.venv/bin/maturin build --release --locked --quiet --out "$wheels")
    .venv/bin/pip install --quiet --force-reinstall --no-deps "$wheels"/*.whl
    rm -rf "$wheels" ;;
esac
for suite in $rust_suites; do
  # Build first and then run that executable (what `cargo bench` does) so that the reference and
  # cfsr timings run back to back, with no rebuild in between. Criterion writes under
  # $CARGO_TARGET_DIR/criterion.
  exe="$(build_cfsr_bench "$suite")"
  "${reference[$suite]}"
  # shellcheck disable=SC2086  # BENCH_CRITERION_ARGS is a list of words
  CARGO_TARGET_DIR="$target_dir" "$exe" --bench ${BENCH_CRITERION_ARGS:-}
done
.venv/bin/python benches/compare.py --criterion "$target_dir/criterion" --suites "$rust_suites" > target/bench-table.md
for suite in $suites; do
  case "$suite" in
    python)
      { echo; echo "Python (\`Robot.forward_dynamics\` against \`pin.aba\`):"; echo
        .venv/bin/python tests/python/bench_forward_dynamics.py; } >> target/bench-table.md ;;
    wasm)
      { echo; echo "WebAssembly (Node) against native, ABA per call:"; echo; tests/wasm/bench.sh; } >> target/bench-table.md ;;
  esac
done
cat target/bench-table.md
command="benches/run_all.sh"; [[ -n "${BENCH_SUITES:-}" ]] && command="BENCH_SUITES=\"$suites\" $command"
.venv/bin/python benches/write_page.py target/bench-table.md "$command" --out "${BENCH_PAGE:-docs/benchmarks.md}"

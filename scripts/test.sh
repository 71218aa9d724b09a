#!/usr/bin/env bash
# The README's test command: sets up everything a fresh machine needs, then runs every test
# suite. Idempotent; safe to rerun.
set -euo pipefail
cd "$(dirname "$0")/.."
# `--quick`: the development tier (format, lint, the core's and the scenario, mission and capture
# tests, the docs check; a few minutes once built), on a machine the full command set up.
QUICK=0
case "${1:-}" in
    --quick) QUICK=1 ;;
    "") ;;
    *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac

# Every step's name and start time; at exit a table of their durations and the outcome.
STEP_NAMES=()
STEP_STARTS=()
step() {
    STEP_NAMES+=("$*")
    STEP_STARTS+=("$(date +%s)")
    printf '\n== %s  (%s)\n' "$*" "$(date -u +%H:%M:%S)"
}
timings() {
    local status=$? end n k
    end=$(date +%s)
    n=${#STEP_NAMES[@]}
    [ "$n" -gt 0 ] || return 0
    printf '\n| step | s |\n|---|---:|\n'
    for ((k = 0; k < n; k++)); do
        local next=$end
        if [ $((k + 1)) -lt "$n" ]; then next=${STEP_STARTS[$((k + 1))]}; fi
        local name=${STEP_NAMES[$k]%% (*}
        printf '| %s | %d |\n' "${name:0:72}" $((next - STEP_STARTS[k]))
    done
    printf '| total | %d |\n' $((end - STEP_STARTS[0]))
    if [ "$status" -ne 0 ]; then
        printf '\nfailed in step: %s\n' "${STEP_NAMES[$((n - 1))]}"
    fi
}
trap timings EXIT

if [ "$QUICK" = 1 ]; then
    [ -x .venv/bin/python ] || { echo "scripts/test.sh --quick needs the setup of a full run (.venv)" >&2; exit 2; }
    step "quick: module structure, format and lint"
    .venv/bin/python tests/repo/check_module_cycles.py
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets --locked -- -D warnings
    step "quick: cfsr-core tests, scenario validation, missions, capture"
    cargo test -p cfsr-core --locked
    cargo test --locked --test validation --test mission --test capture
    step "quick: docs links and anchors"
    .venv/bin/python tests/docs/check_docs.py
    printf '\nquick tier passed (the full command: scripts/test.sh)\n'
    exit 0
fi

step "toolchain: rustup components and targets"
rustup component add rustfmt clippy >/dev/null
rustup target add thumbv7em-none-eabihf >/dev/null

step "CPU graphics driver for the renderer: Mesa lavapipe (Vulkan) and the Vulkan loader"
if ! dpkg -s mesa-vulkan-drivers libvulkan1 >/dev/null 2>&1; then
    SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq mesa-vulkan-drivers libvulkan1 >/dev/null
fi

step "python venv (.venv) with the reference tools: pin (Pinocchio), example-robot-data, pytest"
if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r tests/requirements.txt
# Basilisk (the reaction wheels' reference) pins packages the tools above need newer.
if [ ! -x .venv-bsk/bin/python ]; then python3 -m venv .venv-bsk; fi
.venv-bsk/bin/python -m pip install --quiet -r tests/requirements-basilisk.txt

step "module structure: no module of any crate depends on itself through other modules"
.venv/bin/python tests/repo/check_module_cycles.py

step "format and lint"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings

step "Rust tests (core invariants, Appendix A, Pinocchio fixtures, URDF, no-allocation)"
cargo test --workspace --locked

step "embedded build: cfsr-core for thumbv7em-none-eabihf (no_std, no alloc)"
cargo build -p cfsr-core --no-default-features --target thumbv7em-none-eabihf --locked

step "onboard: cfsr-core firmware on QEMU mps2-an386 (Cortex-M4F) matches the host to 1e-12; panic paths, stack, memory, code size, instruction counts (docs/onboard.md)"
PYTHON=.venv/bin/python tests/onboard/run.sh

step "CLI: cfsr eval against live Pinocchio on robots and states not in the fixtures"
cargo build --release --locked --bin cfsr
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/fixtures/check_eval.py

step "renderer: cfsr render and cfsr figure4 write PNGs headless (lavapipe; pixels checked in tests/python/test_render.py)"
target/release/cfsr render --q "0 30 0 60 0 0 0" --deg -o target/render-check.png
target/release/cfsr figure4 -o target/figure4-check.png

step "outputs: cfsr run --plot/--series/--gif, compare-modes --json, progress lines, Collada meshes rendered (tests/outputs)"
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/outputs

step "missions: cfsr run (default controlled-floating capture) + MCAP read back with the Python mcap package; cfsr compare-modes"
target/release/cfsr run --quiet --mcap target/cfsr_run.mcap --summary target/cfsr_run_summary.json
CFSR_MCAP="$PWD/target/cfsr_run.mcap" CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/mission/check_mcap.py
target/release/cfsr compare-modes --plot target/compare_modes.svg
target/release/cfsr run --scenario capture-detumble --quiet --mcap target/capture_detumble.mcap
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/mission/check_capture_mcap.py
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/capture/check_loads_pinocchio.py   # arm loads of the capture against Pinocchio

step "CLI reliability: closed pipes and full disks, SIGINT/SIGTERM/SIGKILL during runs, output path rules, run limits, streaming eval (docs/reliability.md)"
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/cli

step "campaigns: the 1000-run example campaigns, prescribed and free-target capture (runs.parquet, summary.json, report.html), read back with pyarrow; SIGKILL then --resume, SIGINT, flat memory in runs (docs/campaigns.md)"
rm -rf target/campaign-example
target/release/cfsr campaign examples/campaigns/capture_dispersions.toml --out target/campaign-example --quiet
rm -rf target/campaign-free-example   # the free-target capture (grasp, rigidification, detumble): compared with Dask bit for bit in tests/campaign_py
target/release/cfsr campaign examples/campaigns/capture_free_dispersions.toml --out target/campaign-free-example --quiet
.venv/bin/python -c "import pyarrow.parquet as pq, json; assert pq.read_table('target/campaign-example/runs.parquet').column('run').to_pylist() == list(range(1000)); print(json.load(open('target/campaign-example/summary.json'))['success_rate_ci95'])"
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/campaign

step "Python package: one wheel (maturin, abi3) into .venv and a clean venv without Rust (import cfsr, cfsr script, python -m cfsr, SIGINT), mypy.stubtest; pytest against Pinocchio"
tests/packaging/check_wheel.sh
.venv/bin/python -m pytest -q -o faulthandler_timeout=300 tests/python   # a test stuck for 5 min prints every thread's stack

step "campaigns from Python: cfsr campaign, cfsr.campaign.run on threads and on a two-process Dask LocalCluster give the same rows; the 1000-run free-target capture campaign on Dask equals the CLI bit for bit; a SIGKILLed worker loses no run (docs/campaigns.md#python-and-dask)"
CFSR_BIN="$PWD/target/release/cfsr" CFSR_EXAMPLE_OUT="$PWD/target/campaign-example" CFSR_FREE_CAPTURE_OUT="$PWD/target/campaign-free-example" .venv/bin/python -m pytest -q tests/campaign_py

step "examples: Rust (release), Python scripts, every scenario file with cfsr run, the notebook executed headless"
CFSR_BIN="$PWD/target/release/cfsr" PYTHON=.venv/bin/python tests/examples/run_examples.sh

step "browser front-end: wasm32 build + wasm-bindgen (scripts/web.sh), Node (wasm = native to 1e-12), headless Chromium page"
if ! command -v chromium >/dev/null || ! command -v node >/dev/null; then
    SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium nodejs >/dev/null
fi
CFSR_BIN="$PWD/target/release/cfsr" PYTHON=.venv/bin/python tests/wasm/run.sh

step "fuzzing: cargo-fuzz targets urdf, scenario, eval, dynamics, 30 s each from the committed seed corpora (docs/fuzzing.md)"
rustup run nightly rustc --version >/dev/null 2>&1 || rustup toolchain install nightly --profile minimal
[ "$(cargo fuzz --version 2>/dev/null)" = "cargo-fuzz 0.13.1" ] || cargo install cargo-fuzz --version 0.13.1 --locked
fuzz/run.sh 30

step "packages: cargo publish --dry-run of cfsr-core, cfsr-viz and cfsr (packaged and built from the package contents); API docs without warnings"
# Verification unpacks each package into registry/src/-<hash>/ (cargo's local overlay) and
# treats the build of a registry version as final: remove earlier unpacks and build in a fresh
# target directory, so the current sources are the ones verified.
rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/cfsr-* target/publish-check
CARGO_TARGET_DIR=target/publish-check cargo publish --workspace --dry-run --allow-dirty --locked
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked

step "benchmarks compile (run them with: cargo bench --bench dynamics / --bench simulation / --bench mission)"
cargo bench --bench dynamics --bench simulation --bench mission --locked --no-run

step "docs: links and anchors in README and docs/ resolve, source citations of docs/ resolve, no compiled or oversized tracked files"
.venv/bin/python tests/docs/check_docs.py

printf '\nall test suites passed\n'

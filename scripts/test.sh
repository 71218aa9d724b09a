#!/usr/bin/env bash
# The README's test command: sets up everything a fresh machine needs, then runs every test
# suite. Idempotent; safe to rerun.
set -euo pipefail
cd "$(dirname "$0")/.."
step() { printf '\n== %s\n' "$*"; }

step "toolchain: rustup components and targets"
rustup component add rustfmt clippy >/dev/null
rustup target add thumbv7em-none-eabihf >/dev/null

step "python venv (.venv) with the reference tools: pin (Pinocchio), example-robot-data, pytest"
if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r tests/requirements.txt

step "format and lint"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings

step "Rust tests (core invariants, Appendix A, Pinocchio fixtures, URDF, no-allocation)"
cargo test --workspace --locked

step "embedded build: cfsr-core for thumbv7em-none-eabihf (no_std, no alloc)"
cargo build -p cfsr-core --no-default-features --target thumbv7em-none-eabihf --locked

step "CLI: cfsr eval against live Pinocchio on robots and states not in the fixtures"
cargo build --release --locked --bin cfsr
CFSR_BIN="$PWD/target/release/cfsr" .venv/bin/python -m pytest -q tests/fixtures/check_eval.py

step "Python package: pip install ./crates/cfsr-py (maturin, abi3 wheel), pytest against Pinocchio"
.venv/bin/python -m pip install --quiet --force-reinstall --no-deps ./crates/cfsr-py
.venv/bin/python -m pytest -q tests/python

step "benchmarks compile (run them with: cargo bench --bench dynamics / --bench simulation)"
cargo bench --bench dynamics --bench simulation --locked --no-run

printf '\nall test suites passed\n'

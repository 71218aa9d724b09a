#!/usr/bin/env bash
# cfsr vs Pinocchio C++ in one run: Pinocchio harness, `cargo bench --bench dynamics`, then the
# comparison table (Markdown) on stdout and in target/bench-table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
benches/pinocchio/run.sh
# Same code-generation footing as the Pinocchio side (-march=native); a separate target dir
# keeps the portable build untouched.
RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=target/native cargo bench --bench dynamics --locked
.venv/bin/python benches/compare.py --criterion target/native/criterion | tee target/bench-table.md

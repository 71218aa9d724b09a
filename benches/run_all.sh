#!/usr/bin/env bash
# cfsr vs Pinocchio C++ in one run: Pinocchio harness, `cargo bench --bench dynamics`, then the
# comparison table (Markdown) on stdout and in target/bench-table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
benches/pinocchio/run.sh
cargo bench --bench dynamics --locked
.venv/bin/python benches/compare.py | tee target/bench-table.md

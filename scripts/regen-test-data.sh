#!/usr/bin/env bash
# Regenerate the committed table exports used by tests and the firmware example.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --bin tablegen -- --out target/regen --check kkt --quiet
cp target/regen/table.rs tests/data/paper_table.rs
echo "updated tests/data/paper_table.rs"
cargo run --example firmware_vectors

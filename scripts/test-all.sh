#!/usr/bin/env bash
# Run every check of the project on a fresh machine (needs only rustup/cargo, Python 3, gcc).
# Installs what it needs itself. Used by CI (.ci/run) and by developers alike.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: thumbv7em-none-eabihf target, rustfmt, clippy"
rustup target add thumbv7em-none-eabihf
rustup component add rustfmt clippy

step "format"
cargo fmt --all -- --check

step "clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "tests"
cargo test --workspace --exclude lmc-py

step "lmc-core builds for Cortex-M4F without std or alloc"
cargo build -p lmc-core --target thumbv7em-none-eabihf --release

step "main job: tablegen on the paper motor with both cross-checks"
cargo run --release --quiet --bin tablegen -- --out target/ci-tablegen --check kkt --check scan --quiet

step "firmware example under QEMU (Cortex-M4F)"
./scripts/firmware.sh

step "Python package: pip install ./crates/lmc-py into a venv, then pytest"
python3 -m venv target/venv
target/venv/bin/python -m pip install --quiet --upgrade pip
target/venv/bin/python -m pip install --quiet "./crates/lmc-py[test]"
(cd target && venv/bin/python -m pytest -q ../crates/lmc-py/tests)

step "tablegen --report opened in headless Chromium (installs Debian's chromium itself)"
./scripts/report-check.sh target/venv/bin/python

step "all checks passed"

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

step "docs (rustdoc warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "tests"
cargo test --workspace --exclude lmc-py

step "lmc-core builds for Cortex-M4F without std or alloc"
cargo build -p lmc-core --target thumbv7em-none-eabihf --release

step "main job: tablegen on the paper motor with both cross-checks"
cargo run --release --quiet --bin tablegen -- --out target/ci-tablegen --check kkt --check scan --quiet

step "firmware example under QEMU (Cortex-M4F)"
./scripts/firmware.sh

step "C library: host tests (ASan, UBSan), vendor shims, C firmware under QEMU"
./scripts/c-library.sh

step "Python package: pip install ./crates/lmc-py into a venv, then pytest"
python3 -m venv target/venv
target/venv/bin/python -m pip install --quiet --upgrade pip
target/venv/bin/python -m pip install --quiet "./crates/lmc-py[test]"
# motulator (Python >= 3.12) for the SyR-e import cross-check, where a Python 3.12 is at hand.
py312=""
for cand in "$HOME"/.pyenv/versions/3.12*/bin/python3.12 /usr/bin/python3.12 "$(command -v python3.12 || true)"; do
    if [ -x "$cand" ] && "$cand" -c 'import sys; assert sys.version_info >= (3, 12)' 2>/dev/null; then
        py312="$cand"; break
    fi
done
if [ -n "$py312" ] && "$py312" -m venv target/venv312 && target/venv312/bin/python -m pip install --quiet motulator; then
    export LMC_MOTULATOR_PYTHON="$PWD/target/venv312/bin/python"
else
    echo "no Python 3.12 with motulator: the motulator cross-check is skipped"
fi
(cd target && venv/bin/python -m pytest -q ../crates/lmc-py/tests)

step "the native module's type stub (lmc/_lmc.pyi) against the module: mypy stubtest"
(cd target && venv/bin/python -m mypy.stubtest lmc._lmc)

step "tablegen --report opened in headless Chromium (installs Debian's chromium itself)"
./scripts/report-check.sh target/venv/bin/python

step "all checks passed"

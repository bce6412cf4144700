#!/usr/bin/env bash
# Real-time factor of the simulator: the FCEV on WLTC class 3b (1800 s) at 8 kHz current
# control, the lmc strategy, on the fuel-cell stack, logging at the default 50 Hz, for the paper's constant-parameter
# motor and for the PM270L8 flux map (flux-linkage plant). Prints the wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin lmc-sim
./target/release/lmc-sim drive-cycle --cycle wltc3b --strategy lmc --fuel-cell --out target/wltc3b.mcap
./target/release/lmc-sim drive-cycle --cycle wltc3b --strategy lmc --fuel-cell \
  --motor data/flux-maps/pm270l8/pm270l8.toml --out target/wltc3b-pm270l8.mcap

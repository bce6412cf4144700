#!/usr/bin/env bash
# The whole random motor family (crates/lmc-tablegen/src/family.rs) through tablegen's
# checks, the exact solver against brute force and the per-tick table:
#   scripts/family.sh [N_MOTORS]     (default 1000; about 4 minutes on two cores)
set -euo pipefail
cd "$(dirname "$0")/.."
FAMILY_MOTORS="${1:-1000}" cargo test --release -p lmc-tablegen --test family -- \
    --ignored --nocapture the_whole_family_passes_every_check

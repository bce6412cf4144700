#!/usr/bin/env bash
# Run every fuzz target for SECONDS (default 60) each with cargo-fuzz (nightly toolchain);
# installs cargo-fuzz if missing. Prints libFuzzer's final statistics per target.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs=${1:-60}
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz
for t in lookup flux_lookup table_image motor_toml exact_solver fluxmap_csv flux_image; do
  mkdir -p "corpus/$t"
  echo "== $t (${secs} s)"
  cargo +nightly fuzz run "$t" "corpus/$t" -- -max_total_time="$secs" -print_final_stats=1 2>&1 \
    | grep -E "stat::number_of_executed_units|stat::peak_rss_mb|Done [0-9]+ runs|SUMMARY|panicked|ERROR" || true
done

#!/usr/bin/env bash
# LMC (both objectives) against MTPA (same map, exact field weakening) on the four drive cycles for the PM270L8
# flux map and a strongly saturated synthetic machine (tablegen synth --strong), on the
# fuel-cell stack (--fuel-cell):
# DC-link energy, motor + inverter loss and the saving, as a Markdown table.
#   scripts/cycle-table.sh [--write]  (about 3 minutes on 2 cores; --write puts the table
#                                      into docs/results.md, section cycle-table)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--write" ]; then
  "$0" | tee /dev/stderr | python3 scripts/results_section.py cycle-table
  exit
fi
cargo build --release --quiet --bin lmc-sim --bin tablegen
work=target/cycle-table
mkdir -p "$work"
./target/release/tablegen synth --out "$work/strong" --strong > /dev/null
motors=("data/flux-maps/pm270l8/pm270l8.toml" "$work/strong/synthetic.toml")
echo "| motor | cycle | strategy | DC energy (Wh) | motor loss (Wh) | inverter loss (Wh) | motor + inverter (Wh) | not delivered (Wh) | wall (s) |"
echo "|---|---|---|---:|---:|---:|---:|---:|---:|"
for motor in "${motors[@]}"; do
  name=$(sed -n 's/^name = "\(.*\)"/\1/p' "$motor")
  for cycle in wltc3b udds hwfet us06; do
    out="$work/$name-$cycle.txt"
    ./target/release/lmc-sim drive-cycle --cycle "$cycle" --motor "$motor" --compare --no-exact --fuel-cell > "$out"
    # The per-strategy summaries: wall time, DC energy, motor loss, inverter loss, clipped.
    awk -v motor="$name" -v cycle="$cycle" '
      / \/ (lmc-drive|lmc-motor|mtpa):$/ { split($3, a, ":"); st = a[1] }
      /simulated/ { wall[st] = $5 }
      /^(lmc-drive|lmc-motor|mtpa) +[0-9]/ { dc[$1] = $2; loss[$1] = $3; inv[$1] = $4; clip[$1] = $6 }
      END {
        split("lmc-drive lmc-motor mtpa", order, " ")
        for (k = 1; k <= 3; k++) {
          s = order[k]
          printf "| %s | %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", motor, cycle, s, dc[s], loss[s], inv[s], loss[s] + inv[s], clip[s], wall[s]
        }
        printf "| %s | %s | **lmc-drive saving** | **%.2f %%** | %.2f %% | | **%.2f %%** | | |\n", motor, cycle,
          100 * (dc["mtpa"] - dc["lmc-drive"]) / dc["mtpa"], 100 * (loss["mtpa"] - loss["lmc-drive"]) / loss["mtpa"],
          100 * (loss["mtpa"] + inv["mtpa"] - loss["lmc-drive"] - inv["lmc-drive"]) / (loss["mtpa"] + inv["mtpa"])
      }' "$out"
  done
done

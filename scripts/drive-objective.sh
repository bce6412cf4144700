#!/usr/bin/env bash
# DC-link energy of lmc-drive (motor + inverter loss), lmc-motor (the motor's alone) and MTPA
# on the four drive cycles, at the fuel-cell stack and at a stiff link at each motor's vdc,
# for motors of both kinds with iron-heavy and copper-heavy losses (the 150 kW motor of the
# drive-objective issue included), each with its default inverter. A Markdown table.
#   scripts/drive-objective.sh [--write]   (about 10 minutes on 2 cores; --write puts the
#                                           table into docs/results.md, section drive-objective)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--write" ]; then
  "$0" | tee /dev/stderr | python3 scripts/results_section.py drive-objective
  exit
fi
cargo build --release --quiet --bin lmc-sim --bin tablegen
work=target/drive-objective
mkdir -p "$work"
./target/release/tablegen synth --out "$work/strong" --strong > /dev/null
base='ld = 0.18e-3
lq = 0.45e-3
psi_m = 0.06
poles = 8
i_max = 600.0
vdc = 400.0
rpm_max = 12000.0
gamma = 1.5'
printf 'name = "my150b"\n%s\nrs = 0.012\nc_fe = 3.0\nc_str = 1e-10\n' "$base" > "$work/my150b.toml"
printf 'name = "my150b-copper"\n%s\nrs = 0.03\nc_fe = 0.3\nc_str = 1e-10\n' "$base" > "$work/my150b-copper.toml"
motors=("$work/my150b.toml" "$work/my150b-copper.toml" motors/paper-fcev.toml motors/strong-iron.toml
        data/flux-maps/pm270l8/pm270l8.toml "$work/strong/synthetic.toml")
jobs=()
for motor in "${motors[@]}"; do
  vdc=$(sed -n 's/^vdc = \([0-9.]*\).*/\1/p' "$motor")
  for cycle in wltc3b udds hwfet us06; do
    jobs+=("$motor $cycle stack" "$motor $cycle $vdc")
  done
done
run() {
  set -- $1
  local name link out
  name=$(sed -n 's/^name = "\(.*\)"/\1/p' "$1")
  out="target/drive-objective/$name-$2-$3.txt"
  if [ "$3" = stack ]; then link=(--fuel-cell); else link=(--vdc "$3"); fi
  ./target/release/lmc-sim drive-cycle --cycle "$2" --motor "$1" --compare --no-exact "${link[@]}" > "$out"
  awk -v motor="$name" -v cycle="$2" -v link="$3" '
    /^DC link / { range = $3 }
    /^(lmc-drive|lmc-motor|mtpa) +[0-9]/ { dc[$1] = $2 }
    END {
      d = dc["lmc-drive"]; m = dc["lmc-motor"]; t = dc["mtpa"]
      l = (link == "stack") ? "fuel cell " range " V" : "stiff " link " V"
      printf "| %s | %s | %s | %.2f | %.2f | %.2f | %.3f %% | %.3f %% |\n", motor, cycle, l, d, m, t,
        100 * (m - d) / m, 100 * (t - d) / t
    }' "$out"
}
export -f run
echo "| motor | cycle | DC link | lmc-drive (Wh) | lmc-motor (Wh) | MTPA (Wh) | drive saves vs motor | drive saves vs MTPA |"
echo "|---|---|---|---:|---:|---:|---:|---:|"
printf '%s\n' "${jobs[@]}" | xargs -P 2 -I{} bash -c 'run "{}"' | sort

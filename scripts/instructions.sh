#!/usr/bin/env bash
# Instruction counts per call of the per-tick functions under callgrind (gungraun), and a
# summary per function: min / median / max over the fixed input set, and max/median.
# Installs valgrind (Debian) and the gungraun-runner matching the gungraun library.
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/lib-apt.sh
need_commands valgrind:valgrind
version=$(cargo metadata --format-version 1 --locked | python3 -c '
import json, sys
print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "gungraun"))')
if ! gungraun-runner --version 2>/dev/null | grep -q "$version"; then
  cargo install --locked --version "$version" gungraun-runner
fi
mkdir -p target
cargo bench --bench per_tick_instructions 2>&1 | tee target/instructions.txt
python3 - <<'PY'
import re, statistics
text = open("target/instructions.txt").read()
counts = {}
name = None
for line in text.splitlines():
    m = re.match(r"^\S*per_tick::(\w+) points_(\d+)", line.strip())
    if m:
        name = m.group(1)
        continue
    m = re.match(r"^\s*Instructions:\s*([\d,]+)", line)
    if m and name:
        counts.setdefault(name, []).append(int(m.group(1).replace(",", "")))
        name = None
print("\ninstructions per call over the input set (callgrind):")
print(f"{'function':<28} {'n':>3} {'min':>9} {'median':>9} {'max':>9} {'max/median':>10}")
for k, v in counts.items():
    med = statistics.median(v)
    print(f"{k:<28} {len(v):>3} {min(v):>9} {med:>9.0f} {max(v):>9} {max(v)/med:>10.2f}")
PY

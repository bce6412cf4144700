#!/usr/bin/env python3
"""The instruction guard: per-tick instructions per lookup under QEMU, per table and path,
against the counts committed in firmware/instruction-counts.toml.

    scripts/instruction_guard.py rust|c QEMU_OUTPUT.txt

Reads the firmware's lines `<table>: ... ` then `  <path>: N vectors, median M, max X`, prints
each path's median and maximum beside the committed ones and the max/median ratio, and exits 1
if a median or a maximum is more than `tolerance` above its committed count (a slower build
fails; a faster one passes and says so, so the file can be brought down to it), or if a path
has fewer vectors than `min_vectors`.
"""
import re
import sys
import tomllib
from pathlib import Path

COUNTS = Path(__file__).resolve().parent.parent / "firmware" / "instruction-counts.toml"
TABLE = re.compile(r"firmware: (.+?): \d+ vectors, \d+ mismatches")
PATH = re.compile(r"firmware:\s+(interior|voltage-limited|derated): (\d+) vectors, median (\d+), max (\d+)")


def measured(text: str) -> dict[str, dict[str, tuple[int, int, int]]]:
    """`{table: {path: (vectors, median, max)}}` from a firmware's QEMU output."""
    out: dict[str, dict[str, tuple[int, int, int]]] = {}
    table = None
    for line in text.splitlines():
        if m := TABLE.search(line):
            table = m.group(1)
            out[table] = {}
        elif (m := PATH.search(line)) and table is not None:
            out[table][m.group(1)] = (int(m.group(2)), int(m.group(3)), int(m.group(4)))
    return out


def main() -> int:
    which, output = sys.argv[1], sys.argv[2]
    spec = tomllib.loads(COUNTS.read_text())
    tolerance, min_vectors = spec["tolerance"], spec["min_vectors"]
    got = measured(Path(output).read_text())
    failed = False
    print(f"== instruction guard ({which}): measured against {COUNTS.name} (+{tolerance:.0%} allowed)")
    for table, paths in spec[which].items():
        for path, (median_c, max_c) in paths.items():
            if path not in got.get(table, {}):
                print(f"  {table} / {path}: not in the output")
                failed = True
                continue
            n, median, mx = got[table][path]
            bad = []
            if median > median_c * (1 + tolerance):
                bad.append("median")
            if mx > max_c * (1 + tolerance):
                bad.append("max")
            if n < min_vectors:
                bad.append(f"fewer than {min_vectors} vectors")
            failed |= bool(bad)
            verdict = "FAIL: " + ", ".join(bad) if bad else "ok"
            print(
                f"  {table:30} {path:16} {n:4} vectors  median {median:5} (committed {median_c:5})"
                f"  max {mx:5} (committed {max_c:5})  max/median {mx / max(median, 1):.2f}  {verdict}"
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

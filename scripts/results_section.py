#!/usr/bin/env python3
"""Replace the section NAME of docs/results.md (between `<!-- results:NAME -->` and
`<!-- /results:NAME -->`) with standard input, written whole or not at all.

    scripts/cycle-table.sh | python3 scripts/results_section.py cycle-table
"""
import os
import sys
import tempfile
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "results.md"


def replace(text: str, name: str, body: str) -> str:
    begin, end = f"<!-- results:{name} -->", f"<!-- /results:{name} -->"
    if begin not in text or end not in text:
        raise SystemExit(f"{DOC}: no section `{name}` ({begin} ... {end})")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body.strip()}\n{end}{tail}"


def write(name: str, body: str) -> None:
    """Replace section ``name`` with ``body``, whole or not at all (what the benchmark scripts'
    ``--write`` calls)."""
    new = replace(DOC.read_text(), name, body)
    fd, tmp = tempfile.mkstemp(dir=DOC.parent, prefix=".results.")
    with os.fdopen(fd, "w") as f:
        f.write(new)
    os.replace(tmp, DOC)
    print(f"updated {DOC} section {name}")


def main() -> None:
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    write(sys.argv[1], sys.stdin.read())


if __name__ == "__main__":
    main()

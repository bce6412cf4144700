#!/usr/bin/env python3
"""Rewrite firmware/instruction-counts.toml from the last QEMU outputs of
scripts/firmware.sh (target/qemu-firmware.txt) and scripts/c-library.sh
(target/c-library/qemu-c.txt): run both, then this, after a change that makes a path cheaper.
"""

from instruction_guard import COUNTS, measured

ROOT = COUNTS.parent.parent
OUTPUTS = {"rust": ROOT / "target/qemu-firmware.txt", "c": ROOT / "target/c-library/qemu-c.txt"}


def main() -> None:
    text = COUNTS.read_text()
    head = text[: text.index("[rust.")]
    body = []
    for which, path in OUTPUTS.items():
        for table, paths in measured(path.read_text()).items():
            body.append(f'[{which}."{table}"]')
            body += [f"{p} = [{median}, {mx}]" for p, (_, median, mx) in paths.items()]
            body.append("")
    COUNTS.write_text(head + "\n".join(body).rstrip() + "\n")
    print(f"rewrote {COUNTS}")


if __name__ == "__main__":
    main()

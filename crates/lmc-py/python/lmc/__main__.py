"""``python -m lmc COMMAND``: ``sweep`` (design sweeps, see :mod:`lmc.sweeps`); the paper's
figures are ``python -m lmc.figures``."""
import sys


def _main(argv: list) -> int:
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        print("\nusage: python -m lmc sweep DESIGN... [--cycles C,...] [--strategies S,...] [--vdc V,...] [--out DIR] [--scheduler ADDRESS]")
        return 0 if argv else 2
    if argv[0] == "sweep":
        from .sweeps import main

        return main(argv[1:])
    print(f"python -m lmc: unknown command {argv[0]!r} (known: sweep)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))

"""Write the paper's figures for the paper motor as PNG: ``python -m lmc.figures --out DIR``."""
from __future__ import annotations

import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import Motor  # noqa: E402
from . import plot  # noqa: E402


def _save(fig, path: str) -> None:
    # Whole or not at all: render to a temporary file in the same folder, then rename.
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".fig.", suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m lmc.figures", description=__doc__)
    ap.add_argument("--out", default="figures", help="output folder (created)")
    ap.add_argument("--strong-iron", action="store_true", help="use the strong-iron-loss motor (c_fe 1.5, gamma 1.6)")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    m = Motor.strong_iron() if args.strong_iron else Motor.paper()
    torques = [20, 60, 100, 140]
    figs = {}
    fig, axs = plt.subplots(2, 3, figsize=(15, 8.5))
    for k, s in enumerate([1000, 3000, 6000]):
        plot.f_zero_crossing(m, s, torques, ax=axs[0, k])
        plot.loss_along_torque_curves(m, s, torques, ax=axs[1, k])
    figs["fig1_quartic_and_loss.png"] = fig
    fig, axs = plt.subplots(1, 3, figsize=(16, 5))
    for k, s in enumerate([1000, 3000, 6000]):
        plot.current_plane(m, s, [20, 60, 100, 140, 180], ax=axs[k])
    figs["fig1_current_plane.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot.current_plane(m, 3000, [40, 80, 120], vdcs=[240, 210], ax=ax)
    figs["fig2_vdc_drop.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot.envelope_loci(m, ax=ax)
    figs["fig3_envelope_loci.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot.optimal_vs_torque(m, ax=ax)
    figs["fig8_optimal_vs_torque.png"] = fig
    fig, ax = plt.subplots(figsize=(7.5, 5))
    plot.efficiency_map(m, ax=ax)
    figs["fig12_efficiency_map.png"] = fig
    for name, f in figs.items():
        _save(f, os.path.join(args.out, name))
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

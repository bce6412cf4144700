"""Write every computed figure of the paper as PNG: ``python -m lmc.figures --out DIR``.

Figs. 1, 2, 3, 7, 8 and 12 come from the model, Figs. 9, 10 and 11 from ``lmc.simulate`` runs
(torque steps at 2000 and 6000 rpm, LMC against MTPA with exact field weakening; the
maximum-torque / maximum-power excursion). Where the paper prints a number and ours differs,
the figure's caption says by how much and why. Needs ``lmc[plot,sim]``.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from . import PARAMETERS, Motor, Table, read_mcap, simulate  # noqa: E402
from . import plot  # noqa: E402

#: The paper's printed numbers for its motor (Fig. 3 and Table 1).
PAPER_CORNER_RPM = 2400.0
PAPER_MTPV_RPM = 3600.0
PAPER_POWER_KW = 80.0


def _save(fig, path: str) -> None:
    # Whole or not at all: render to a temporary file in the same folder, then rename.
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".fig.", suffix=".png", dir=d)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; figures are ordinary files
    try:
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def _caption(fig, text: str) -> None:
    fig.tight_layout()
    text = text + " Objective: the motor's loss alone (the paper's)."
    fig.text(0.01, -0.01, text, ha="left", va="top", fontsize=8, wrap=True)


def _loss_j(log: dict) -> float:
    loss = log["/loss"]
    return float(np.trapezoid(loss["model_w"], loss["t_s"]) if hasattr(np, "trapezoid") else np.trapz(loss["model_w"], loss["t_s"]))


def region_speeds(m: Motor, n: int = 2000) -> tuple[float, float, float]:
    """(corner speed where the voltage limit starts to bind, speed where MTPV starts, largest
    power in kW) of the envelope at the motor's Vdc, on an ``n``-point speed scan."""
    speeds = np.linspace(0.0, m.rpm_max, n)
    corner = mtpv = float("nan")
    p_max = 0.0
    for s in speeds:
        _, _, t, region = m.max_torque_point(float(s))
        p_max = max(p_max, t * s * np.pi / 30 / 1e3)
        if region != "mtpa-circle" and np.isnan(corner):
            corner = float(s)
        if region == "mtpv" and np.isnan(mtpv):
            mtpv = float(s)
    return corner, mtpv, p_max


def _fig3_caption(m: Motor, is_paper: bool) -> str:
    corner, mtpv, p_max = region_speeds(m)
    text = f"This motor at {m.vdc:g} V: the voltage limit binds from {corner:.0f} rpm, MTPV from {mtpv:.0f} rpm; largest power {p_max:.1f} kW."
    if is_paper:
        text += (
            f" The paper's Fig. 3 says {PAPER_CORNER_RPM:.0f} and {PAPER_MTPV_RPM:.0f} rpm ({corner - PAPER_CORNER_RPM:+.0f} and {mtpv - PAPER_MTPV_RPM:+.0f} rpm here)"
            f" and Table 1 {PAPER_POWER_KW:.0f} kW ({p_max - PAPER_POWER_KW:+.1f} kW here): its numbers are for the measured motor;"
            " Table 1's constant Ld, Lq, psi_m with the voltage limit Vdc/sqrt(3) and no ohmic drop give these."
        )
    return text


def _simulate(m: Motor, scenario: str, strategy: str, folder: str, **kw) -> dict:
    print(f"lmc.figures: simulating {scenario} ({strategy}) ...", file=sys.stderr, flush=True)
    path = os.path.join(folder, f"{scenario}-{strategy}-{kw.get('speed_rpm', 0):g}.mcap")
    simulate(scenario, strategy=strategy, motor=m, out=path, log_every=4, **kw)
    return read_mcap(path)


def _plain_mtpa_feasible(m: Motor, speed_rpm: float, torque_nm: float) -> bool:
    id, iq = m.mtpa(torque_nm)
    w = m.omega(speed_rpm)
    return w * np.hypot(m.ld * id + m.psi_m, m.lq * iq) <= m.vdc / np.sqrt(3)


def model_figures(m: Motor, is_paper: bool) -> dict:
    """Figs. 1, 2, 3, 7, 8, 12 from the model."""
    torques = [20, 60, 100, 140]
    figs = {}
    fig, axs = plt.subplots(2, 3, figsize=(15, 8.5))
    for k, s in enumerate([1000, 3000, 6000]):
        plot.f_zero_crossing(m, s, torques, ax=axs[0, k])
        plot.loss_along_torque_curves(m, s, torques, ax=axs[1, k])
    fig.tight_layout()
    figs["fig1_quartic_and_loss.png"] = fig
    fig, axs = plt.subplots(1, 3, figsize=(16, 5))
    for k, s in enumerate([1000, 3000, 6000]):
        plot.current_plane(m, s, [20, 60, 100, 140, 180], ax=axs[k])
    fig.tight_layout()
    figs["fig1_current_plane.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    v_low = m.vdc * 210.0 / 240.0
    plot.current_plane(m, 3000, [40, 80, 120], vdcs=[m.vdc, v_low], ax=ax)
    fig.tight_layout()
    figs["fig2_vdc_drop.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot.envelope_loci(m, ax=ax)
    _caption(fig, _fig3_caption(m, is_paper))
    figs["fig3_envelope_loci.png"] = fig
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    plot.loss_vs_id(m, 3000, axs=axs)
    _caption(fig, "Model only: the paper's Fig. 7 sets measured losses beside the model; no measurements of its motor are available here.")
    figs["fig7_loss_vs_id.png"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 5))
    plot.optimal_vs_torque(m, ax=ax)
    fig.tight_layout()
    figs["fig8_optimal_vs_torque.png"] = fig
    fig, ax = plt.subplots(figsize=(7.5, 5))
    plot.efficiency_map(m, ax=ax)
    fig.tight_layout()
    figs["fig12_efficiency_map.png"] = fig
    if m.kind == "constant":
        figs["temperature_torque_error.png"] = temperature_figure(m)
    return figs


def temperature_figure(m: Motor):
    """Torque error against magnet temperature, a table set beside one table; a constant
    motor without a ψm coefficient gets NdFeB's −0.11 %/K for the figure."""
    if m.psi_m_temp_coeff == 0.0:
        params = {n: getattr(m, n) for n, *_ in PARAMETERS}
        m = Motor(**{**params, "psi_m_temp_coeff": -0.0011})
    temps = [-40.0, 20.0, 80.0, 150.0]
    s, one = Table.generate(m, magnet_temps_c=temps), Table.generate(m)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    plot.temperature_torque_error(m, s, one, [-40.0, -10.0, 20.0, 50.0, 80.0, 115.0, 150.0], n=150, ax=ax)
    fig.tight_layout()
    return fig


#: The controller's belief of the thermal network in the estimator figure: resistances ×1.3,
#: capacitances ×0.8 of the default network (one corner of a mismatch).
MISMATCHED_THERMAL = dict(c_winding_j_per_k=3200.0, c_magnet_j_per_k=4800.0, c_housing_j_per_k=16000.0, r_winding_housing_k_per_w=0.039, r_magnet_housing_k_per_w=0.156, r_housing_coolant_k_per_w=0.013)


def estimator_figure(m: Motor, folder: str):
    """The magnet temperature estimated without a sensor on a heated US06 (fused observer and
    thermal network, the controller's network 30 % off, a real inverter) against the plant's;
    a constant motor without a ψm coefficient gets NdFeB's −0.11 %/K."""
    if m.psi_m_temp_coeff == 0.0:
        params = {n: getattr(m, n) for n, *_ in PARAMETERS}
        m = Motor(**{**params, "psi_m_temp_coeff": -0.0011})
    path = os.path.join(folder, "estimator.mcap")
    print("simulating the estimator on us06", file=sys.stderr)
    simulate("drive-cycle", motor=m, cycle="us06", thermal=True, estimator="fused", controller_thermal=MISMATCHED_THERMAL,
             magnet_temps_c=[-40.0, 20.0, 80.0, 150.0, 220.0], out=path, log_every=160)
    fig, ax = plt.subplots(figsize=(8, 4.8))
    plot.temperature_estimate(read_mcap(path), ax=ax)
    fig.tight_layout()
    return fig


def simulated_figures(m: Motor, folder: str) -> dict:
    """Figs. 9, 10, 11 from lmc.simulate runs."""
    figs = {}
    for name, rpm in [("fig9_torque_steps_2000rpm.png", 2000.0), ("fig10_torque_steps_6000rpm.png", 6000.0)]:
        if rpm > m.rpm_max:
            rpm = 0.5 * m.rpm_max
        logs = {s: _simulate(m, "torque-steps", s, folder, speed_rpm=rpm) for s in ("lmc", "mtpa")}
        fig, axs = plt.subplots(2, 2, figsize=(12, 7))
        plot.torque_steps(logs, f"torque steps at {rpm:g} rpm", axs=axs)
        top = 0.75 * m.max_torque(rpm)
        plain = "is feasible" if _plain_mtpa_feasible(m, rpm, top) else "is not feasible (the paper's Fig. 10 point)"
        e_lmc, e_mtpa = _loss_j(logs["lmc"]), _loss_j(logs["mtpa"])
        _caption(
            fig,
            f"Steps to 25/50/75 % of the envelope ({top:.1f} N·m at the top). 'mtpa' is MTPA with exact field weakening; plain MTPA {plain} at the top step at {rpm:g} rpm."
            f" Motor loss over the run: LMC {e_lmc:.1f} J, MTPA {e_mtpa:.1f} J ({100 * (e_lmc - e_mtpa) / e_mtpa:+.2f} %).",
        )
        figs[name] = fig
    log = _simulate(m, "envelope", "lmc", folder)
    fig, axs = plt.subplots(1, 3, figsize=(16, 4.8))
    plot.excursion(log, m, axs=axs)
    _, _, p_max = region_speeds(m)
    _caption(fig, f"The request is above the envelope throughout, so the drive follows maximum torque, then maximum power ({p_max:.1f} kW at {m.vdc:g} V by the model), as the speed ramps to {m.rpm_max:g} rpm.")
    figs["fig11_max_torque_power_excursion.png"] = fig
    if m.kind == "constant":
        figs["magnet_temperature_estimate.png"] = estimator_figure(m, folder)
    return figs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m lmc.figures", description=__doc__)
    ap.add_argument("--out", default="figures", help="output folder (created)")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--strong-iron", action="store_true", help="use the strong-iron-loss motor (c_fe 1.5, gamma 1.6)")
    group.add_argument("--motor", metavar="FILE.toml", help="a motor TOML file (the tablegen format)")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    if args.motor:
        m = Motor.from_toml(args.motor)
    else:
        m = Motor.strong_iron() if args.strong_iron else Motor.paper()
    is_paper = not (args.motor or args.strong_iron)
    # The paper's figures minimize the motor's loss alone (its objective); lmc's default is
    # the drive's (motor + inverter), see `lmc-sim --compare`.
    m = m.with_objective("motor")
    figs = model_figures(m, is_paper)
    with tempfile.TemporaryDirectory() as logs:
        figs.update(simulated_figures(m, logs))
    for name, f in figs.items():
        _save(f, os.path.join(args.out, name))
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

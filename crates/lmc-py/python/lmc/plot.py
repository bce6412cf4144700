"""Plots of the paper's figures for any motor (matplotlib; ``pip install lmc[plot]``).

Every function draws on ``ax`` (a new figure's axes when omitted) and returns the axes.
Units: A, N·m, rpm, W, V.
"""
from __future__ import annotations

from typing import Iterable, Optional, Sequence

import numpy as np

from . import REGIONS, Motor
from ._extras import require


def _axes(ax):
    if ax is None:
        plt = require("matplotlib.pyplot", "lmc.plot")

        _, ax = plt.subplots(figsize=(6.4, 4.8))
    return ax


def _branch(motor: Motor, n: int = 800) -> np.ndarray:
    """d currents of the physical branch of the torque curves (A)."""
    dl = motor.lq - motor.ld
    hi = min(motor.i_max, 0.98 * motor.psi_m / dl) if dl > 0 else motor.i_max
    return np.linspace(-1.2 * motor.i_max, min(hi, 0.2 * motor.i_max), n)


def _iq_on_curve(motor: Motor, torque_nm: float, id: np.ndarray) -> np.ndarray:
    return torque_nm / (0.75 * motor.poles * (motor.psi_m + (motor.ld - motor.lq) * id))


def f_zero_crossing(motor: Motor, speed_rpm: float, torques_nm: Sequence[float], ax=None):
    """Fig. 1 (a–c): dP/did along constant-torque curves (the quartic f of eq. 17 divided by
    (3p/4)³u³, same zeros) against id, with the zero crossings (the interior optima)."""
    ax = _axes(ax)
    ids = np.linspace(-motor.i_max, 0.0, 600)
    for t in torques_nm:
        ax.plot(ids, motor.loss_slope(t, speed_rpm, ids), label=f"{t:g} N·m")
        op = motor.optimal_current(t, speed_rpm, 1e6)  # interior optimum: no voltage limit
        ax.plot([op.id_a], [0.0], "kx")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="id (A)", ylabel="dP/did along the torque curve (W/A)", title=f"zero crossing of f(id), {speed_rpm:g} rpm")
    ax.legend(fontsize=8)
    return ax


def loss_along_torque_curves(motor: Motor, speed_rpm: float, torques_nm: Sequence[float], ax=None):
    """Fig. 1 (d–f): total loss along constant-torque curves against id, minima marked."""
    ax = _axes(ax)
    ids = _branch(motor)
    ids = ids[ids <= 0]
    for t in torques_nm:
        iq = _iq_on_curve(motor, t, ids)
        ok = np.hypot(ids, iq) <= 1.5 * motor.i_max
        ax.plot(ids[ok], motor.losses(ids[ok], iq[ok], speed_rpm), label=f"{t:g} N·m")
        op = motor.optimal_current(t, speed_rpm, 1e6)
        ax.plot([op.id_a], [op.loss_w], "kx")
    ax.set(xlabel="id (A)", ylabel="loss (W)", title=f"loss along constant-torque curves, {speed_rpm:g} rpm")
    ax.legend(fontsize=8)
    return ax


def current_plane(motor: Motor, speed_rpm: float, torques_nm: Sequence[float], vdcs: Optional[Sequence[float]] = None, ax=None):
    """Fig. 1 (g–i) and Fig. 2: torque hyperbolas, the current circle, voltage ellipses for
    each Vdc, and the loss-minimizing point of each torque at each Vdc ('x' interior, 'o'
    on a limit)."""
    ax = _axes(ax)
    vdcs = list(vdcs) if vdcs is not None else [motor.vdc]
    th = np.linspace(0, np.pi, 300)
    ax.plot(motor.i_max * np.cos(th), motor.i_max * np.sin(th), "k", lw=1, label=f"|i| = {motor.i_max:g} A")
    w = motor.omega(speed_rpm)
    for vdc in vdcs:
        rho = vdc / np.sqrt(3) / w
        ax.plot((rho * np.cos(th) - motor.psi_m) / motor.ld, rho * np.sin(th) / motor.lq, "--", lw=1, label=f"voltage limit {vdc:g} V")
    ids = _branch(motor)
    for t in torques_nm:
        iq = _iq_on_curve(motor, t, ids)
        ok = (iq > 0) & (iq < 1.2 * motor.i_max)
        ax.plot(ids[ok], iq[ok], color="0.6", lw=0.8)
        for vdc in vdcs:
            if t <= motor.max_torque(speed_rpm, vdc):
                op = motor.optimal_current(t, speed_rpm, vdc)
                ax.plot([op.id_a], [op.iq_a], "kx" if op.region == "interior" else "ko", ms=5)
    ax.set(xlabel="id (A)", ylabel="iq (A)", xlim=(-1.1 * motor.i_max, 0.3 * motor.i_max), ylim=(0, 1.1 * motor.i_max), title=f"current plane, {speed_rpm:g} rpm")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    return ax


def envelope_loci(motor: Motor, speeds_rpm: Optional[Iterable[float]] = None, vdc: Optional[float] = None, ax=None):
    """Fig. 3: the maximum-torque / maximum-power points in the current plane as speed rises,
    coloured by region (MTPA on the circle, circle ∩ ellipse, MTPV)."""
    ax = _axes(ax)
    speeds = np.linspace(0, motor.rpm_max, 45) if speeds_rpm is None else np.asarray(list(speeds_rpm))
    colors = {"mtpa-circle": "C0", "circle-ellipse": "C1", "mtpv": "C2"}
    seen = set()
    for s in speeds:
        id, iq, t, region = motor.max_torque_point(float(s), vdc)
        ax.plot([id], [iq], "o", color=colors.get(region, "k"), ms=4, label=None if region in seen else region)
        seen.add(region)
    th = np.linspace(0, np.pi, 200)
    ax.plot(motor.i_max * np.cos(th), motor.i_max * np.sin(th), "k", lw=0.8)
    ax.set(xlabel="id (A)", ylabel="iq (A)", title="maximum torque / power loci")
    ax.set_aspect("equal")
    ax.legend(fontsize=8)
    return ax


def optimal_vs_torque(motor: Motor, speeds_rpm: Sequence[float] = (1000, 3000, 6000), vdc: Optional[float] = None, ax=None):
    """Fig. 8: loss-minimizing (id, iq) as the torque rises at fixed speeds, beside MTPA
    (which does not depend on speed)."""
    ax = _axes(ax)
    for s in speeds_rpm:
        tmax = motor.max_torque(s, vdc)
        t = np.linspace(0, tmax, 60)
        r = motor.optimal_currents(t, s, vdc)
        ax.plot(r.id_a, r.iq_a, "-", label=f"LMC {s:g} rpm")
    t = np.linspace(0, motor.max_torque(0.0, vdc), 60)
    mtpa = np.array([motor.mtpa(x) for x in t])
    ax.plot(mtpa[:, 0], mtpa[:, 1], "k--", label="MTPA")
    ax.set(xlabel="id (A)", ylabel="iq (A)", title="loss-minimizing currents vs torque")
    ax.legend(fontsize=8)
    return ax


_EFFICIENCY_OF = ("motor", "inverter", "drive")


def _efficiency(motor: Motor, T, S, vdc, temps: dict, objective: Optional[str], of: str):
    """Efficiency ``of`` ("motor", "inverter", "drive") at torques ``T`` and speeds ``S``
    (arrays of one shape, within the envelope) under loss-minimizing control."""
    r = motor.optimal_currents(T, S, vdc, **temps, objective=objective)
    p = T * S * np.pi / 30
    if of == "motor":
        return p / (p + r.loss_w)
    if of == "inverter":
        return (p + r.loss_w) / (p + r.loss_w + r.inverter_w)
    return p / (p + r.loss_w + r.inverter_w)


def efficiency_map_data(motor: Motor, vdc: Optional[float] = None, n_speed: int = 60, n_torque: int = 45, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None, objective: Optional[str] = None, of: str = "motor"):
    """The efficiency map's numbers on a rectangular grid: ``(speeds_rpm, torques_nm,
    efficiency, tmax_nm)`` — under loss-minimizing control of ``objective`` ("drive",
    "motor"; None: the motor's own), NaN beyond the envelope, at the magnet and winding
    temperatures (°C; None: the reference temperature). ``of``: "motor" P_shaft/(P_shaft +
    motor loss), "inverter" (P_shaft + motor loss)/(... + inverter loss), "drive"
    P_shaft/(P_shaft + both)."""
    if of not in _EFFICIENCY_OF:
        raise ValueError(f"`of` must be one of {_EFFICIENCY_OF} (got {of!r})")
    temps = dict(magnet_temp_c=magnet_temp_c, winding_temp_c=winding_temp_c)
    speeds = np.linspace(motor.rpm_max / n_speed, motor.rpm_max, n_speed)
    tpeak = motor.max_torque(0.0, vdc, **temps)
    torques = np.linspace(tpeak / n_torque, tpeak, n_torque)
    S, T = np.meshgrid(speeds, torques)
    tmax = motor.max_torques(speeds, vdc, **temps)
    inside = T <= tmax[None, :]
    eff = np.full(S.shape, np.nan)
    eff[inside] = _efficiency(motor, T[inside], S[inside], vdc, temps, objective, of)
    return speeds, torques, eff, tmax


#: Iso-efficiency lines (%) of the map, as catalogues draw them.
EFFICIENCY_LINES = (70, 80, 85, 88, 90, 92, 93, 94, 95, 96, 97, 98)


def efficiency_map(motor: Motor, vdc: Optional[float] = None, n_speed: int = 60, n_torque: int = 45, ax=None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None, objective: Optional[str] = None, of: str = "motor"):
    """Fig. 12 drawn as motor catalogues draw it: efficiency P_shaft/(P_shaft + loss) under
    loss-minimizing control, filled bands between labelled iso-efficiency lines
    (:data:`EFFICIENCY_LINES`, %), on a grid whose top row is the envelope itself (torque as
    a fraction of the envelope's at each speed, so the bands reach it without steps), the
    envelope drawn, the best point marked, and a title naming the motor, what is drawn, the
    objective, the DC link and the temperatures. ``objective`` and ``of`` (the motor's, the
    inverter's or the drive's efficiency) as in ``efficiency_map_data``; the temperatures
    (°C; None: the reference)."""
    if of not in _EFFICIENCY_OF:
        raise ValueError(f"`of` must be one of {_EFFICIENCY_OF} (got {of!r})")
    ax = _axes(ax)
    temps = dict(magnet_temp_c=magnet_temp_c, winding_temp_c=winding_temp_c)
    speeds = np.linspace(motor.rpm_max / n_speed, motor.rpm_max, n_speed)
    tmax = motor.max_torques(speeds, vdc, **temps)
    frac = np.linspace(1.0 / n_torque, 1.0, n_torque)
    S = np.broadcast_to(speeds, (n_torque, n_speed))
    T = frac[:, None] * tmax[None, :]
    eff = 100 * _efficiency(motor, T.ravel(), S.ravel(), vdc, temps, objective, of).reshape(T.shape)
    lo = max(50.0, float(np.floor(np.nanmin(eff) / 5) * 5))
    bands = [lo, *(v for v in EFFICIENCY_LINES if v > lo), 100.0]
    cs = ax.contourf(S, T, eff, levels=bands, cmap="viridis")
    lines = ax.contour(S, T, eff, levels=[v for v in EFFICIENCY_LINES if v > lo], colors="k", linewidths=0.6)
    ax.clabel(lines, fmt="%g %%", fontsize=7, inline=True)
    ax.plot(speeds, tmax, "k", lw=1.5, label="envelope")
    k = np.unravel_index(np.nanargmax(eff), eff.shape)
    ax.plot(S[k], T[k], "w*", ms=10, mec="k", label=f"best {eff[k]:.1f} % at {S[k]:.0f} rpm, {T[k]:.0f} N·m")
    ax.figure.colorbar(cs, ax=ax, label=f"{of} efficiency (%)")
    ax.legend(fontsize=7, loc="upper right")
    v = motor.vdc if vdc is None else vdc
    tm = motor.temp_ref_c if magnet_temp_c is None else magnet_temp_c
    tw = motor.temp_ref_c if winding_temp_c is None else winding_temp_c
    title = f"{motor.name}: {of} efficiency, {objective or motor.objective} objective\nVdc {v:g} V, magnet {tm:g} °C, winding {tw:g} °C"
    ax.set(xlabel="speed (rpm)", ylabel="torque (N·m)", title=title, xlim=(0, motor.rpm_max), ylim=(0, 1.05 * float(np.max(tmax))))
    return ax


def temperature_torque_error(motor: Motor, set_table, one_table, temps_c: Sequence[float], n: int = 300, seed: int = 0, ax=None):
    """Torque error against magnet temperature: random requests (60–100 % Vdc, torque within
    the envelope at that temperature) through a table set (``Table.generate(...,
    magnet_temps_c=)``) and through one table made at the reference temperature, each
    command's torque on the motor at that temperature. Returns the axes; the numbers are
    ``ax.lmc_errors`` = ``{"temps_c", "set", "one"}`` (largest relative error, %)."""
    ax = _axes(ax)
    rng = np.random.default_rng(seed)
    errs = {"temps_c": list(temps_c), "set": [], "one": []}
    for t in temps_c:
        speeds = rng.uniform(0.0, motor.rpm_max, n)
        vdcs = rng.uniform(0.6, 1.0, n) * motor.vdc
        tmax = motor.max_torques(speeds, vdcs, magnet_temp_c=t)
        torques = rng.uniform(0.05, 1.0, n) * tmax
        for name, table in [("set", set_table), ("one", one_table)]:
            temp = {} if table.magnet_temps_c is None else {"magnet_temp_c": t}  # one table has no axis
            c = table.lookup_many(torques, speeds, vdcs, **temp)
            made = np.array([motor.torque(float(a), float(b), magnet_temp_c=t) for a, b in zip(c.id_a, c.iq_a)])
            errs[name].append(100.0 * float(np.max(np.abs(made - torques) / torques)))
    ax.plot(errs["temps_c"], errs["one"], "o-", label="one table (reference temperature)")
    ax.plot(errs["temps_c"], errs["set"], "s-", label="table set over magnet temperature")
    ax.set(xlabel="magnet temperature (°C)", ylabel="largest torque error (%)", yscale="log", title="torque error against magnet temperature")
    ax.legend(fontsize=8)
    ax.lmc_errors = errs
    return ax


def temperature_estimate(log: dict, ax=None, judged_after_s: float = 60.0):
    """The magnet temperature of a simulated run (``lmc.read_mcap`` of an ``lmc.simulate(...,
    thermal=..., estimator=..., out=...)`` log): the plant's (``/temperature`` ``magnet_c``)
    against the controller's estimate (``magnet_estimate_c``), the winding beside them, and the
    estimate's error on a second axis. Returns the axes; ``ax.lmc_errors`` = ``{"worst_k",
    "rms_k"}`` of the magnet estimate after ``judged_after_s``."""
    ax = _axes(ax)
    t = log["/temperature"]
    ts, plant, est = t["t_s"], t["magnet_c"], t["magnet_estimate_c"]
    ax.plot(ts, plant, label="magnet, plant")
    ax.plot(ts, est, "--", label="magnet, estimate")
    ax.plot(ts, t["winding_c"], ":", label="winding, plant")
    err = est - plant
    ax2 = ax.twinx()
    ax2.plot(ts, err, color="0.5", lw=0.8, label="estimate − plant")
    ax2.set_ylabel("estimate − plant (K)")
    judged = err[ts >= judged_after_s]
    worst = float(np.max(np.abs(judged))) if judged.size else float("nan")
    rms = float(np.sqrt(np.mean(judged**2))) if judged.size else float("nan")
    ax.set(xlabel="time (s)", ylabel="temperature (°C)", title=f"magnet temperature: estimate worst {worst:.2f} K, RMS {rms:.2f} K after {judged_after_s:g} s")
    ax.legend(fontsize=8, loc="lower right")
    ax.lmc_errors = {"worst_k": worst, "rms_k": rms}
    return ax


def loss_vs_id(motor: Motor, speed_rpm: float, torques_nm: Sequence[float] = (50, 100, 150), iqs_a: Sequence[float] = (100, 200, 300), axs=None):
    """Fig. 7: the model's loss against id (a) along constant-torque curves and (b) at constant
    iq, at one speed — the paper's axes (id in A, loss in W). The paper sets measured points
    beside these; none are available here, so only the model is drawn."""
    if axs is None:
        import matplotlib.pyplot as plt

        _, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    ids = np.linspace(-motor.i_max, 0.0, 400)
    for t in torques_nm:
        iq = _iq_on_curve(motor, t, ids)
        ok = np.hypot(ids, iq) <= motor.i_max
        axs[0].plot(ids[ok], motor.losses(ids[ok], iq[ok], speed_rpm), label=f"T = {t:g} N·m")
    for iq0 in iqs_a:
        iq = np.full_like(ids, float(iq0))
        ok = np.hypot(ids, iq) <= motor.i_max
        axs[1].plot(ids[ok], motor.losses(ids[ok], iq[ok], speed_rpm), label=f"iq = {iq0:g} A")
    axs[0].set(xlabel="id (A)", ylabel="loss (W)", title=f"(a) loss at constant torque, {speed_rpm:g} rpm")
    axs[1].set(xlabel="id (A)", ylabel="loss (W)", title=f"(b) loss at constant iq, {speed_rpm:g} rpm")
    for ax in axs:
        ax.legend(fontsize=8)
    return axs


def torque_steps(logs: dict, title: str, axs=None):
    """Figs. 9 and 10: a torque-step run per strategy (``{name: read_mcap(...)}``): id, iq,
    shaft and DC power, and motor loss against time."""
    if axs is None:
        import matplotlib.pyplot as plt

        _, axs = plt.subplots(2, 2, figsize=(12, 7))
    for name, log in logs.items():
        cur, trq, dc, loss = log["/plant/current"], log["/torque"], log["/dc_link"], log["/loss"]
        w = log["/speed"]["rpm"] * np.pi / 30
        axs[0, 0].plot(cur["t_s"], cur["id_a"], label=f"id {name}")
        axs[0, 0].plot(cur["t_s"], cur["iq_a"], "--", label=f"iq {name}")
        axs[0, 1].plot(trq["t_s"], trq["shaft_nm"] * w / 1e3, label=f"shaft {name}")
        axs[0, 1].plot(dc["t_s"], dc["power_w"] / 1e3, "--", label=f"DC {name}")
        axs[1, 0].plot(loss["t_s"], loss["model_w"], label=f"motor loss {name}")
        axs[1, 1].plot(trq["t_s"], trq["electromagnetic_nm"], label=f"torque {name}")
    axs[0, 0].set(xlabel="time (s)", ylabel="current (A)", title=f"{title}: currents")
    axs[0, 1].set(xlabel="time (s)", ylabel="power (kW)", title="shaft and DC-link power")
    axs[1, 0].set(xlabel="time (s)", ylabel="loss (W)", title="motor loss (copper + iron + stray)")
    axs[1, 1].set(xlabel="time (s)", ylabel="torque (N·m)", title="electromagnetic torque")
    for ax in axs.flat:
        ax.legend(fontsize=7)
    return axs


def excursion(log: dict, motor: Motor, axs=None):
    """Fig. 11: maximum torque from standstill, then the power limit while the speed rises:
    speed, torque, shaft power and loss against time, and the current trajectory in the dq
    plane with the current circle."""
    if axs is None:
        import matplotlib.pyplot as plt

        _, axs = plt.subplots(1, 3, figsize=(16, 4.8))
    spd, trq, loss, cur = log["/speed"], log["/torque"], log["/loss"], log["/plant/current"]
    w = spd["rpm"] * np.pi / 30
    axs[0].plot(spd["t_s"], spd["rpm"] / 1e3, label="speed (krpm)")
    axs[0].plot(trq["t_s"], trq["shaft_nm"] / 10, label="shaft torque (10 N·m)")
    axs[0].plot(trq["t_s"], trq["shaft_nm"] * w / 1e4, label="shaft power (10 kW)")
    axs[0].plot(loss["t_s"], loss["model_w"] / 1e3, label="motor loss (kW)")
    axs[0].set(xlabel="time (s)", title="maximum torque, then maximum power")
    axs[0].legend(fontsize=7)
    axs[1].plot(spd["rpm"], trq["shaft_nm"])
    axs[1].set(xlabel="speed (rpm)", ylabel="shaft torque (N·m)", title="torque against speed")
    th = np.linspace(0, np.pi, 200)
    axs[2].plot(motor.i_max * np.cos(th), motor.i_max * np.sin(th), "k", lw=0.8, label=f"|i| = {motor.i_max:g} A")
    axs[2].plot(cur["id_a"], cur["iq_a"], lw=1, label="current trajectory")
    axs[2].set(xlabel="id (A)", ylabel="iq (A)", title="current trajectory in the dq plane")
    axs[2].set_aspect("equal")
    axs[2].legend(fontsize=7)
    return axs


def flux_map_surfaces(fm, axs=None):
    """A flux map (:class:`lmc.FluxMap`): ψd, ψq and the incremental inductances ∂ψd/∂id,
    ∂ψq/∂iq over the (id, iq) grid."""
    if axs is None:
        import matplotlib.pyplot as plt

        _, axs = plt.subplots(2, 2, figsize=(11, 8))
    ldd, lqq = fm.incremental_inductances()
    panels = [(fm.psi_d_wb, "psi_d (Wb)"), (fm.psi_q_wb, "psi_q (Wb)"), (1e3 * ldd, "dpsi_d/did (mH)"), (1e3 * lqq, "dpsi_q/diq (mH)")]
    for ax, (z, label) in zip(np.ravel(axs), panels):
        cs = ax.contourf(fm.id_a, fm.iq_a, z, levels=20, cmap="viridis")
        ax.figure.colorbar(cs, ax=ax, label=label)
        ax.set(xlabel="id (A)", ylabel="iq (A)", title=label)
    return axs


def loss_difference_map(motor: Motor, vdc: Optional[float] = None, n_speed: int = 40, n_torque: int = 30, ax=None):
    """LMC loss − MTPA-with-exact-field-weakening loss (W, ≤ 0) over the envelope, for either
    kind of motor."""
    ax = _axes(ax)
    speeds = np.linspace(motor.rpm_max / n_speed, motor.rpm_max, n_speed)
    tpeak = motor.max_torque(0.0, vdc)
    torques = np.linspace(tpeak / n_torque, tpeak, n_torque)
    diff = np.full((n_torque, n_speed), np.nan)
    tmax = motor.max_torques(speeds, vdc)
    for i, s in enumerate(speeds):
        for j, t in enumerate(torques):
            if t <= tmax[i]:
                lmc_loss = motor.optimal_current(t, s, vdc).loss_w
                try:
                    mtpa = motor.mtpa_field_weakening(t, s, vdc)
                except ValueError:
                    continue
                diff[j, i] = lmc_loss - mtpa.loss_w
    cs = ax.contourf(speeds, torques, diff, levels=20, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label="LMC − MTPA loss (W)")
    ax.plot(speeds, tmax, "k", lw=1)
    ax.set(xlabel="speed (rpm)", ylabel="torque (N·m)", title="loss saved by LMC against MTPA")
    return ax


__all__ = ["current_plane", "excursion", "sweep_ranking", "sweep_savings", "flux_map_surfaces", "loss_difference_map", "loss_vs_id", "torque_steps", "efficiency_map", "efficiency_map_data", "temperature_torque_error", "envelope_loci", "f_zero_crossing", "loss_along_torque_curves", "optimal_vs_torque", "REGIONS"]


def sweep_savings(frame, baseline: str = "mtpa", strategy: str = "lmc", ax=None):
    """DC-link energy saved by ``strategy`` against ``baseline`` (% of the baseline's) per
    design (x) and cycle (one bar each), from an `lmc.sweep` result (or its `lmc.savings`
    table). Several DC links or gear ratios give one bar group per combination."""
    from .sweeps import savings

    ax = _axes(ax)
    s = frame if "saving_pct" in frame.columns else savings(frame, baseline, strategy)
    if len(s) == 0:
        ax.set_title("no design with both strategies ok")
        return ax
    s = s.copy()
    vdc = s["vdc"].map(lambda v: "fuel cell" if v != v else f"{v:g} V")
    s["series"] = s["cycle"] + " (" + vdc + ")"
    designs = list(dict.fromkeys(s["design"]))
    series = list(dict.fromkeys(s["series"]))
    width = 0.8 / len(series)
    x = np.arange(len(designs))
    for k, name in enumerate(series):
        part = s[s["series"] == name].groupby("design")["saving_pct"].mean()
        ax.bar(x + (k - (len(series) - 1) / 2) * width, [part.get(d, np.nan) for d in designs], width, label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x)
    ax.set_xticklabels(designs, rotation=45 if len(designs) > 6 else 0, ha="right" if len(designs) > 6 else "center")
    ax.set_ylabel(f"DC energy saved by {strategy} vs {baseline} (%)")
    ax.set_title(f"DC-link energy saved by {strategy} against {baseline}, per design and cycle")
    ax.legend(fontsize="small")
    return ax


def sweep_ranking(frame, require=None, cycle: Optional[str] = None, baseline: str = "mtpa", strategy: str = "lmc", ax=None):
    """Designs ranked by what they cost and what they sustain: ``strategy``'s DC-link energy on
    ``cycle`` (x; default the sweep's first) against the S1 torque at base speed (y), from an
    `lmc.sweep` result (or its `lmc.savings` table). Designs that meet ``require`` (see
    `lmc.savings`) are filled and numbered by rank, the others hollow; the Pareto front of
    energy against sustained torque is the line; a required S1 torque is the dashed line."""
    from .sweeps import savings

    ax = _axes(ax)
    s = frame if "pareto" in frame.columns else savings(frame, baseline, strategy, require=require)
    if len(s) == 0:
        ax.set_title("no design with both strategies ok")
        return ax
    cycle = cycle or s["cycle"].iloc[0]
    s = s[s["cycle"] == cycle]
    energy = f"{strategy}_dc_wh"
    meets = s["meets_requirement"].to_numpy(dtype=bool)
    ax.scatter(s[energy][meets], s["s1_torque_nm"][meets], color="C0", label="meets the requirement")
    ax.scatter(s[energy][~meets], s["s1_torque_nm"][~meets], facecolors="none", edgecolors="C7", label="does not")
    front = s[s["pareto"]].sort_values(energy)
    ax.plot(front[energy], front["s1_torque_nm"], "C3-", lw=1.2, label="Pareto front")
    for _, r in s[meets].iterrows():
        ax.annotate(f"{int(r['rank'])}. {r['design']}", (r[energy], r["s1_torque_nm"]), fontsize="x-small", xytext=(3, 3), textcoords="offset points")
    if require and "s1_torque_nm" in require:
        ax.axhline(require["s1_torque_nm"], color="k", ls="--", lw=0.8, label="required S1")
    ax.set_xlabel(f"DC-link energy on {cycle} with {strategy} (Wh)")
    ax.set_ylabel("S1 torque at base speed (N·m)")
    ax.set_title(f"Designs by energy and sustained torque on {cycle}")
    ax.legend(fontsize="small")
    return ax

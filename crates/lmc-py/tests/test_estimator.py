"""lmc.TemperatureEstimator on seeded constant-parameter machines against a plant written out
here — its thermal network integrated in numpy, the voltage equation at its temperatures, an
inverter residual along the current, noise and a sensor gain error; the estimator believes a
network 30 % off — and the contract's bad inputs. Never compared with the estimator's own earlier output."""
import math

import numpy as np
import pytest

import lmc

BASE = dict(ld=375e-6, lq=835e-6, rs=9.5e-3, psi_m=0.074, poles=6, i_max=400.0, vdc=240.0, c_fe=2.1e-2, c_str=3.0e-8, gamma=1.5, rpm_max=11000.0)


def machine(seed):
    """4–10 poles, ψm/Ld 0.6–1.4 of i_max, α_ψ −0.0009 … −0.0013 /K."""
    rng = np.random.default_rng(seed)
    p = dict(BASE)
    p["poles"] = int(rng.choice([4, 6, 8, 10]))
    p["psi_m"] = float(rng.uniform(0.05, 0.12))
    p["ld"] = p["psi_m"] / (float(rng.uniform(0.6, 1.4)) * p["i_max"])
    p["lq"] = p["ld"] * float(rng.uniform(1.5, 2.5))
    p["psi_m_temp_coeff"] = float(rng.uniform(-0.0013, -0.0009))
    return lmc.Motor(**p), p


#: The plant's thermal network (the traction default) and the controller's belief of it:
#: resistances ×1.3, capacitances ×0.8.
PLANT = dict(c_winding_j_per_k=4000.0, c_magnet_j_per_k=6000.0, c_housing_j_per_k=20000.0, r_winding_housing_k_per_w=0.03, r_magnet_housing_k_per_w=0.12, r_housing_coolant_k_per_w=0.01)
BELIEF = {k: v * (1.3 if k.startswith("r_") else 0.8) for k, v in PLANT.items()}


def plant_temperatures(p, idq, omega, dt, coolant=65.0):
    """The plant: the three-node network written out (explicit Euler at 10 ms) heated by the
    paper's loss model (copper, iron, stray; a fifth of iron + stray in the rotor)."""
    n, step = len(omega), int(round(0.01 / dt))
    tw = tm = th = coolant
    out = np.empty((2, n))
    for k0 in range(0, n, step):
        sl = slice(k0, min(k0 + step, n))
        i2 = np.mean(idq[0][sl] ** 2 + idq[1][sl] ** 2)
        w = np.mean(omega[sl])
        psi_d, psi_q = p["ld"] * np.mean(idq[0][sl]) + p["psi_m"], p["lq"] * np.mean(idq[1][sl])
        core = p["c_fe"] * abs(w) ** p["gamma"] * (psi_d**2 + psi_q**2) + p["c_str"] * w * w * i2
        cu = 1.5 * p["rs"] * (1 + 0.00393 * (tw - 20)) * i2
        P = PLANT
        h = 0.01
        dtw = (cu - (tw - th) / P["r_winding_housing_k_per_w"]) / P["c_winding_j_per_k"]
        dtm = (0.2 * core - (tm - th) / P["r_magnet_housing_k_per_w"]) / P["c_magnet_j_per_k"]
        dth = (0.8 * core + (tw - th) / P["r_winding_housing_k_per_w"] + (tm - th) / P["r_magnet_housing_k_per_w"] - (th - coolant) / P["r_housing_coolant_k_per_w"]) / P["c_housing_j_per_k"]
        out[0][sl], out[1][sl] = tm, tw
        tw, tm, th = tw + h * dtw, tm + h * dtm, th + h * dth
    return out


def log_of(p, seed, seconds=600.0, dt=1e-3, residual_v=0.8):
    """A drive's log: 2–10 s segments of random speed (ramped) and current, a fifth coasting."""
    rng = np.random.default_rng(seed + 100)
    n = int(seconds / dt)
    t = np.arange(n) * dt
    seg = np.cumsum(rng.uniform(2.0, 10.0, 400))
    k = np.searchsorted(seg, t)
    i = np.where(rng.random(400) < 0.2, 0.0, rng.uniform(0.05, 0.6, 400) * p["i_max"])[k]
    beta = rng.uniform(0.1, 0.8, 400)[k]
    target = rng.uniform(0.3, 0.9, 400)[k] * p["rpm_max"]
    rpm = np.convolve(target, np.ones(1000) / 1000, mode="full")[:n]  # 1 s ramps
    rpm[:1000] = target[:1000]
    idq = (-i * np.sin(beta), i * np.cos(beta))
    omega = rpm * math.pi / 30 * p["poles"] / 2
    theta, winding = plant_temperatures(p, idq, omega, dt)
    rs = p["rs"] * (1 + 0.00393 * (winding - 20))
    psi_d = p["ld"] * idq[0] + p["psi_m"] * (1 + p["psi_m_temp_coeff"] * (theta - 20))
    fade = np.minimum(i / (0.03 * p["i_max"]), 1.0)
    along = np.where(i > 0, residual_v * fade / np.maximum(i, 1e-9), 0.0)
    noise = np.random.default_rng(seed + 7).normal(0.0, 0.2, (2, n))
    uq = rs * idq[1] + omega * psi_d + along * idq[1] + noise[0]
    ud = rs * idq[0] - omega * p["lq"] * idq[1] + along * idq[0] + noise[1]
    return dict(dt_s=dt, id_a=1.005 * idq[0], iq_a=1.005 * idq[1], ud_v=ud, uq_v=uq, speed_rpm=rpm), theta


def judge(est, theta, dt):
    e = (est - theta)[int(60.0 / dt):]
    return float(np.max(np.abs(e))), float(np.sqrt(np.mean(e**2)))


@pytest.mark.parametrize("seed", range(4))
def test_fused_follows_the_plant_within_5_k_and_beats_either_alone(seed):
    m, p = machine(seed)
    log, theta = log_of(p, seed)
    est = {mode: lmc.TemperatureEstimator(m, mode=mode, thermal=BELIEF).run(**log)["magnet_c"] for mode in ("fused", "thermal", "flux")}
    fused, thermal, flux = (judge(est[k], theta, log["dt_s"]) for k in ("fused", "thermal", "flux"))
    assert fused[0] <= 5.0, (fused, thermal, flux)
    assert fused[1] < flux[1] and fused[1] < thermal[1], (fused, thermal, flux)


def test_results_are_per_sample_and_a_second_run_continues():
    m, p = machine(1)
    log, _ = log_of(p, 1, seconds=60.0)
    whole = lmc.TemperatureEstimator(m, initial_c=50.0).run(**log)
    assert set(whole) >= {"magnet_c", "winding_c", "magnet_sigma_k", "observed"}
    assert all(len(v) == len(log["id_a"]) for v in whole.values())
    est = lmc.TemperatureEstimator(m, initial_c=50.0)
    h = len(log["id_a"]) // 2
    est.run(log["dt_s"], *(log[k][:h] for k in ("id_a", "iq_a", "ud_v", "uq_v", "speed_rpm")))
    second = est.run(log["dt_s"], *(log[k][h:] for k in ("id_a", "iq_a", "ud_v", "uq_v", "speed_rpm")))
    assert second["magnet_c"][-1] == whole["magnet_c"][-1] == est.magnet_c
    assert est.winding_c == second["winding_c"][-1]


def test_nan_samples_are_skipped_without_poisoning_what_follows():
    m, p = machine(2)
    log, _ = log_of(p, 2, seconds=120.0)
    clean = lmc.TemperatureEstimator(m).run(**log)["magnet_c"]
    dirty = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in log.items()}
    dirty["uq_v"][5000::3001] = np.nan
    dirty["id_a"][7000::4001] = np.inf
    est = lmc.TemperatureEstimator(m, coolant_c=65.0)
    out = est.run(**dirty, coolant_c=np.where(np.arange(len(clean)) % 999 == 0, np.nan, 65.0))
    assert np.all(np.isfinite(out["magnet_c"]))
    assert np.max(np.abs(out["magnet_c"] - clean)) < 0.5


def test_the_thermal_network_alone_ignores_the_voltages():
    m, p = machine(3)
    log, _ = log_of(p, 3, seconds=30.0)
    a = lmc.TemperatureEstimator(m, mode="thermal").run(**log)["magnet_c"]
    log2 = dict(log, uq_v=log["uq_v"] * 1.1)
    b = lmc.TemperatureEstimator(m, mode="thermal").run(**log2)["magnet_c"]
    np.testing.assert_array_equal(a, b)
    assert not lmc.TemperatureEstimator(m, mode="thermal").run(**log)["observed"].any()


@pytest.mark.parametrize(
    "kwargs,needle",
    [
        (dict(mode="psychic"), "mode"),
        (dict(thermal={"r_magnet_housing": 0.1}), "r_magnet_housing"),
        (dict(thermal={"c_magnet_j_per_k": -1.0}), "c_magnet_j_per_k"),
        (dict(coolant_c=float("nan")), "coolant_c"),
        (dict(initial_c=float("inf")), "initial_c"),
    ],
)
def test_bad_construction_is_a_value_error_naming_it(kwargs, needle):
    m, _ = machine(0)
    with pytest.raises(ValueError, match=needle):
        lmc.TemperatureEstimator(m, **kwargs)


@pytest.mark.parametrize(
    "change,needle",
    [
        (dict(iq_a=np.zeros(3)), "iq_a"),
        (dict(speed_rpm=np.zeros(11)), "speed_rpm"),
        (dict(dt_s=0.0), "dt_s"),
        (dict(dt_s=-1e-3), "dt_s"),
        (dict(dt_s=float("nan")), "dt_s"),
        (dict(dt_s=float("inf")), "dt_s"),
        (dict(coolant_c=np.zeros(4)), "coolant_c"),
    ],
)
def test_bad_logs_are_a_value_error_naming_it(change, needle):
    m, _ = machine(0)
    log = dict(dt_s=1e-3, id_a=np.zeros(10), iq_a=np.zeros(10), ud_v=np.zeros(10), uq_v=np.zeros(10), speed_rpm=np.zeros(10))
    with pytest.raises(ValueError, match=needle):
        lmc.TemperatureEstimator(m).run(**{**log, **change})


def test_simulate_runs_the_estimators_and_names_bad_keywords():
    m = lmc.Motor(**BASE, psi_m_temp_coeff=-0.0011)
    s = lmc.simulate("drive-cycle", motor=m, cycle="us06", thermal=True, estimator="fused",
                     controller_thermal={"r_magnet_housing_k_per_w": 0.156}, magnet_temps_c=[-40, 20, 80, 150], log_every=0)
    for k in ("fused_magnet_worst_k", "thermal_magnet_worst_k", "flux_magnet_worst_k", "reference_torque_error"):
        assert k in s and k in lmc.SIMULATE_KEYS and math.isfinite(s[k])
    assert 0 < s["fused_magnet_worst_k"] <= 5.0
    assert s["thermal_magnet_worst_k"] > s["fused_magnet_worst_k"]
    with pytest.raises(ValueError, match="estimator"):
        lmc.simulate("torque-steps", estimator="oracle")
    with pytest.raises(ValueError, match="dead_time_s"):
        lmc.simulate("torque-steps", dead_time_s=-1e-6)
    with pytest.raises(ValueError, match="coolant"):
        lmc.simulate("torque-steps", estimator="fused", controller_thermal={"coolant_temp_c": float("nan")})


def test_the_estimate_figure_reads_back_the_simulators_estimate(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    m = lmc.Motor(**BASE, psi_m_temp_coeff=-0.0011)
    out = tmp_path / "us06.mcap"
    s = lmc.simulate("drive-cycle", motor=m, cycle="us06", thermal=True, estimator="fused", magnet_temps_c=[-40, 20, 80, 150], out=out)
    from lmc import plot

    ax = plot.temperature_estimate(lmc.read_mcap(out))
    # The log's 50 Hz instants against the summary's 10 Hz judgement: the same run.
    assert abs(ax.lmc_errors["worst_k"] - s["fused_magnet_worst_k"]) < 0.5, (ax.lmc_errors, s["fused_magnet_worst_k"])

"""Electro-thermal ratings: the motor's [thermal] table as part of the motor, and
Motor.thermal_envelope checked against closed forms, a simulated hold of the network and
the electrical envelope (the Rust tests check it against brute-force holds)."""
import math
import pickle

import numpy as np
import pytest

import lmc

NETWORK = dict(
    c_winding_j_per_k=1200.0,
    c_magnet_j_per_k=6000.0,
    c_housing_j_per_k=20000.0,
    r_winding_housing_k_per_w=0.04,
    r_magnet_housing_k_per_w=0.12,
    r_housing_coolant_k_per_w=0.01,
)


def hot_paper(**thermal):
    m = lmc.Motor.paper()
    return m.with_thermal({**NETWORK, **thermal})


def test_the_thermal_table_travels_with_the_motor(tmp_path):
    m = hot_paper(winding_max_c=155.0)
    assert m.thermal["winding_max_c"] == 155.0 and m.thermal["magnet_max_c"] == 150.0
    assert "[thermal]" in m.to_toml()
    path = tmp_path / "m.toml"
    path.write_text(m.to_toml())
    again = lmc.Motor.from_toml(path)
    assert again.thermal == m.thermal and again == m
    assert pickle.loads(pickle.dumps(m)).thermal == m.thermal
    assert lmc.Motor.paper().thermal is None
    assert m.with_thermal(None).thermal is None
    # Motor(**kwargs) takes it too.
    params = {k: getattr(m, k) for k in ("ld", "lq", "rs", "psi_m", "poles", "i_max", "vdc", "c_fe", "gamma", "rpm_max")}
    assert lmc.Motor(**params, thermal=NETWORK).thermal["c_winding_j_per_k"] == 1200.0


@pytest.mark.parametrize(
    "key, value, named",
    [
        ("r_housing_coolant_k_per_w", "-0.01", "r_housing_coolant_k_per_w"),
        ("winding_max_c", "40.0", "winding_max_c"),
        ("c_windng_j_per_k", "1.0", "c_windng_j_per_k"),
    ],
)
def test_a_bad_thermal_table_is_an_error_naming_the_key(tmp_path, key, value, named):
    text = hot_paper().to_toml()
    if key in text:
        lines = [f"{key} = {value}" if line.startswith(f"{key} =") else line for line in text.splitlines()]
        text = "\n".join(lines)
    else:
        text += f"{key} = {value}\n"
    path = tmp_path / "m.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=named):
        lmc.Motor.from_toml(path)


def test_envelopes_shrink_with_duration_and_stay_within_the_electrical_one():
    m = hot_paper()
    speeds = np.linspace(500.0, 10_500.0, 9)
    electrical = m.max_torques(speeds)
    curves = [m.thermal_envelope(speeds, duration_s=d) for d in (10.0, 30.0, 60.0, None)]
    for c in curves:
        assert c.shape == speeds.shape
        assert np.all(c <= electrical * (1 + 1e-6)) and np.all(c >= 0.0)
    for shorter, longer in zip(curves, curves[1:]):
        assert np.all(longer <= shorter * (1 + 1e-9)), (shorter, longer)
    s1, peak_10s = curves[3], curves[0]
    assert np.all(s1 < 0.95 * electrical)  # continuously, heat limits it everywhere
    assert np.any(peak_10s > 1.5 * s1)
    assert m.thermal_envelope(np.array([[1000.0, -1000.0]])).shape == (1, 2)
    left, right = m.thermal_envelope([1000.0, -1000.0])
    assert left == right


def test_a_copper_only_s1_rating_is_the_closed_form():
    # No iron or stray loss, rs and psi_m constant: the winding reaches its limit when
    # coolant + (R_hc + R_wh)·P_cu = winding_max, P_cu = 3/2·rs·I², at MTPA for the torque.
    m = lmc.Motor(**{k: getattr(lmc.Motor.paper(), k) for k in ("ld", "lq", "rs", "psi_m", "poles", "i_max", "vdc", "gamma", "rpm_max")}, c_fe=0.0, c_str=0.0, rs_temp_coeff=0.0, psi_m_temp_coeff=0.0)
    m = m.with_thermal(NETWORK)
    s1 = float(m.thermal_envelope(1000.0, winding_max_c=140.0, magnet_max_c=240.0))
    p_cu = (140.0 - 65.0) / (0.01 + 0.04)
    current = math.sqrt(p_cu / (1.5 * m.rs))
    beta = np.linspace(0.0, math.pi / 2, 40001)
    best = max(m.torque(-current * math.sin(b), current * math.cos(b)) for b in beta[::4])
    assert s1 == pytest.approx(best, rel=1e-3)


def test_a_short_rating_holds_in_a_simulated_hold_of_the_network():
    # Step the thermal network (backward Euler, 0.05 s) with the loss of the optimal point
    # at the temperatures reached: the rated torque ends at its limit, 1 % more goes past it.
    m = hot_paper()
    speed, duration = 3000.0, 120.0
    t = float(m.thermal_envelope(speed, duration_s=duration))
    n = NETWORK

    def hottest_winding(torque):
        # The zero-torque steady state first (long steps), then the hold.
        w = mg = h = 65.0
        for dt, steps, tq in ((200.0, 400, 0.0), (0.05, int(duration / 0.05), torque)):
            for _ in range(steps):
                op = m.optimal_current(tq, speed, magnet_temp_c=min(mg, 150.0), winding_temp_c=w)
                core = op.iron_w + op.stray_w
                q = (op.copper_w, 0.2 * core, 0.8 * core)
                cw, cm, ch = n["c_winding_j_per_k"] / dt, n["c_magnet_j_per_k"] / dt, n["c_housing_j_per_k"] / dt
                gw, gm, gc = 1 / n["r_winding_housing_k_per_w"], 1 / n["r_magnet_housing_k_per_w"], 1 / n["r_housing_coolant_k_per_w"]
                # Backward Euler: solve the three nodes' linear equations.
                a = np.array([[cw + gw, 0, -gw], [0, cm + gm, -gm], [-gw, -gm, ch + gw + gm + gc]])
                b = np.array([cw * w + q[0], cm * mg + q[1], ch * h + q[2] + gc * 65.0])
                w, mg, h = np.linalg.solve(a, b)
        return w, mg

    w, mg = hottest_winding(t)
    assert w == pytest.approx(180.0, abs=0.3) and mg < 150.0
    assert hottest_winding(1.01 * t)[0] > 180.0


@pytest.mark.parametrize(
    "kwargs, named",
    [
        (dict(duration_s=0.0), "duration_s"),
        (dict(duration_s=-5.0), "duration_s"),
        (dict(duration_s=math.nan), "duration_s"),
        (dict(winding_max_c=60.0), "winding_max_c"),
        (dict(magnet_max_c=65.0), "magnet_max_c"),
        (dict(coolant_c=math.nan), "coolant"),
        (dict(vdc=0.0), "vdc"),
        (dict(thermal={"c_winding_j_per_k": -1.0}), "c_winding_j_per_k"),
        (dict(thermal={"r_windng": 1.0}), "r_windng"),
    ],
)
def test_bad_rating_inputs_raise_value_errors_naming_them(kwargs, named):
    with pytest.raises(ValueError, match=named):
        hot_paper().thermal_envelope(1000.0, **kwargs)


def test_bad_speeds_raise_value_errors():
    m = hot_paper()
    with pytest.raises(ValueError, match="element 1"):
        m.thermal_envelope([1000.0, math.nan])
    with pytest.raises(ValueError):
        m.thermal_envelope(1e6)


def test_a_motor_without_a_thermal_table_is_rated_on_the_documented_default_network():
    bare = lmc.Motor.paper()
    default = dict(c_winding_j_per_k=4000.0, c_magnet_j_per_k=6000.0, c_housing_j_per_k=20000.0, r_winding_housing_k_per_w=0.03, r_magnet_housing_k_per_w=0.12, r_housing_coolant_k_per_w=0.01)
    speeds = [1000.0, 6000.0]
    assert np.array_equal(bare.thermal_envelope(speeds), bare.with_thermal(default).thermal_envelope(speeds))

"""What the drive pays: the motor's [inverter], its loss in Python, and the drive objective
against a brute-force scan of motor + inverter loss written out here again."""
import math
import pickle

import numpy as np
import pytest

import lmc

P = dict(ld=0.18e-3, lq=0.45e-3, rs=0.012, psi_m=0.06, poles=8, i_max=600.0, vdc=400.0, c_fe=3.0, c_str=1e-10, gamma=1.5, rpm_max=12000.0)


def inverter_w(inv, i, vdc):
    """The averaged two-level model: (6/pi)(V0 + f_sw e_sw (Vdc/Vref)/Iref) |i| + 1.5 r |i|^2."""
    per_amp = inv["f_sw_hz"] * inv["e_sw_j"] * (vdc / inv["e_sw_ref_v"]) / inv["e_sw_ref_a"]
    return 6 / math.pi * (inv["vce0_v"] + per_amp) * i + 1.5 * inv["r_on_ohm"] * i * i


def motor_w(p, id, iq, speed_rpm):
    w = speed_rpm * math.pi / 30 * p["poles"] / 2
    i2 = id * id + iq * iq
    return 1.5 * p["rs"] * i2 + p["c_fe"] * abs(w) ** p["gamma"] * ((p["ld"] * id + p["psi_m"]) ** 2 + (p["lq"] * iq) ** 2) + p["c_str"] * w * w * i2


def test_inverter_defaults_sized_to_the_motor_and_given_values_kept():
    m = lmc.Motor(**P)
    assert m.inverter == dict(vce0_v=1.5, r_on_ohm=0.0, e_sw_j=4e-3, e_sw_ref_a=600.0, e_sw_ref_v=400.0, f_sw_hz=8e3, dead_time_s=2e-6, model="averaged")
    inv = dict(vce0_v=0.0, r_on_ohm=2e-3, e_sw_j=5e-3, e_sw_ref_a=500.0, e_sw_ref_v=350.0, f_sw_hz=1e4, dead_time_s=1e-6, model="paper")
    m2 = lmc.Motor(**P, inverter=inv)
    assert m2.inverter == inv
    assert pickle.loads(pickle.dumps(m2)).inverter == inv
    assert lmc.Motor.from_toml_str(m2.to_toml()).inverter == inv
    assert [n for n, *_ in lmc.INVERTER_PARAMETERS] == ["vce0_v", "r_on_ohm", "e_sw_j", "e_sw_ref_a", "e_sw_ref_v", "f_sw_hz", "dead_time_s"]


@pytest.mark.parametrize("inv,needle", [(dict(vce0_v=-1.0), "vce0_v"), (dict(f_sw_hz=float("nan")), "f_sw_hz"), (dict(e_sw=1e-3), "e_sw"), (dict(model="ideal"), "inverter model")])
def test_bad_inverter_is_a_value_error_naming_it(inv, needle):
    with pytest.raises(ValueError, match=needle):
        lmc.Motor(**P, inverter=inv)


def test_loss_carries_the_inverters_and_the_sum():
    m = lmc.Motor(**P)
    b = m.loss(-200.0, 300.0, 5000.0, vdc=350.0)
    assert b.inverter_w == pytest.approx(inverter_w(m.inverter, math.hypot(200, 300), 350.0), rel=1e-12)
    assert b.drive_w == pytest.approx(b.total_w + b.inverter_w, rel=1e-15)
    assert b.total_w == pytest.approx(motor_w(P, -200.0, 300.0, 5000.0), rel=1e-12)
    op = m.optimal_current(100.0, 3000.0, objective="drive")
    assert op.inverter_w == pytest.approx(inverter_w(m.inverter, op.current_a, 400.0), rel=1e-9)


def brute_force(m, p, t, speed, vdc, drive):
    """Least objective over a fine scan of the torque curve within both limits."""
    ids = np.linspace(-p["i_max"], 0.0, 200001)
    iq = t / (0.75 * p["poles"] * (p["psi_m"] + (p["ld"] - p["lq"]) * ids))
    w = speed * math.pi / 30 * p["poles"] / 2
    v = w * np.hypot(p["ld"] * ids + p["psi_m"], p["lq"] * iq)
    ok = (np.hypot(ids, iq) <= p["i_max"]) & (v <= vdc / math.sqrt(3))
    i2 = ids * ids + iq * iq
    loss = 1.5 * p["rs"] * i2 + p["c_fe"] * abs(w) ** p["gamma"] * ((p["ld"] * ids + p["psi_m"]) ** 2 + (p["lq"] * iq) ** 2) + p["c_str"] * w * w * i2
    if drive:
        loss = loss + inverter_w(m.inverter, np.sqrt(i2), vdc)
    return np.min(loss[ok])


def test_each_objective_beats_brute_force_on_its_own_loss_and_drive_beats_motor_on_the_drive_loss():
    m = lmc.Motor(**P)
    rng = np.random.default_rng(33)
    for _ in range(40):
        speed = rng.uniform(500, 11000)
        vdc = 400.0 * rng.uniform(0.6, 1.0)
        t = rng.uniform(0.05, 0.95) * m.max_torque(speed, vdc)
        d = m.optimal_current(t, speed, vdc, objective="drive")
        mo = m.optimal_current(t, speed, vdc, objective="motor")
        drive_of = lambda op: m.loss(op.id_a, op.iq_a, speed, vdc).drive_w
        assert drive_of(d) <= brute_force(m, P, t, speed, vdc, True) * (1 + 1e-6)
        assert mo.loss_w <= brute_force(m, P, t, speed, vdc, False) * (1 + 1e-6)
        assert drive_of(d) <= drive_of(mo) * (1 + 1e-9)
        assert mo.loss_w <= d.loss_w * (1 + 1e-9)


def test_vectorised_table_and_maps_take_the_objective():
    m = lmc.Motor(**P)
    ops = m.optimal_currents([50.0, 150.0], 4000.0, objective="drive")
    one = m.optimal_current(150.0, 4000.0, objective="drive")
    assert ops.id_a[1] == pytest.approx(one.id_a, rel=1e-12) and ops.inverter_w[1] == pytest.approx(one.inverter_w, rel=1e-12)
    tab = lmc.Table.generate(m, objective="drive")
    c = tab.lookup(150.0, 4000.0, 400.0)
    assert abs(c.id_a - one.id_a) < 0.02 * P["i_max"]
    with pytest.raises(ValueError, match="objective"):
        m.optimal_current(10.0, 1000.0, objective="dc")
    from lmc import plot
    _, _, eff_drive, _ = plot.efficiency_map_data(m, n_speed=6, n_torque=5, objective="drive", of="drive")
    _, _, eff_motor, _ = plot.efficiency_map_data(m, n_speed=6, n_torque=5, objective="drive", of="motor")
    inside = ~np.isnan(eff_drive)
    assert inside.any() and np.all(eff_drive[inside] < eff_motor[inside])


def test_the_simulator_compares_both_objectives():
    m = lmc.Motor(**P)
    # Torque steps within the envelope: the same electromagnetic torque (the shaft's differs by
    # the iron loss's drag), so what each strategy pays for it is its motor + inverter loss.
    s = {k: lmc.simulate("torque-steps", strategy=k, motor=m, speed_rpm=2000.0) for k in ("lmc-drive", "lmc-motor", "mtpa")}
    paid = {k: v["motor_loss_j"] + v["inverter_j"] for k, v in s.items()}
    assert paid["lmc-drive"] <= min(paid["lmc-motor"], paid["mtpa"]) * (1 + 1e-4), paid
    assert all(v["clipped_j"] == 0.0 for v in s.values())
    assert 0 < s["mtpa"]["min_vdc_v"] <= s["mtpa"]["max_vdc_v"]


# --- A new user's first hour (issue 34): paths where Motors are taken, extras named ---

def test_simulate_takes_a_motor_file_path_as_sweep_does(tmp_path):
    from pathlib import Path
    root = Path(__file__).resolve().parents[3]
    path = root / "motors" / "strong-iron.toml"
    by_motor = lmc.simulate("torque-steps", motor=lmc.Motor.from_toml(path))
    for m in (path, str(path)):
        assert lmc.simulate("torque-steps", motor=m)["dc_j"] == by_motor["dc_j"]
    with pytest.raises(OSError):
        lmc.simulate("torque-steps", motor=tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="lmc.Motor or the path"):
        lmc.simulate("torque-steps", motor=3.5)


def test_simulate_documents_every_scenario_and_strategy():
    import re
    for bad, kind in (("scenario_name", "warp"), ("strategy", "warp")):
        kw = {"strategy": "warp"} if bad == "strategy" else {}
        with pytest.raises(ValueError) as e:
            lmc.simulate("warp" if bad == "scenario_name" else "torque-steps", **kw)
        names = re.findall(r"'([a-z0-9-]+)'", str(e.value))
        assert len(names) >= 5, str(e.value)
        for n in names:
            if n != "warp":
                assert f'"{n}"' in lmc.simulate.__doc__, n


def test_a_missing_optional_package_names_the_extra(monkeypatch):
    import sys
    for mod in ("femagtools", "femagtools.bch"):
        monkeypatch.setitem(sys.modules, mod, None)
    with pytest.raises(ImportError, match=r"lmc\[femag\]"):
        lmc.FluxMap.from_femagtools("any.bch")
    for mod in ("scipy", "scipy.io"):
        monkeypatch.setitem(sys.modules, mod, None)
    with pytest.raises(ImportError, match=r"lmc\[syre\]"):
        lmc.FluxMap.from_syre("any.mat")


def test_a_misspelt_keyword_gets_the_nearest_name():
    kw = {k: v for k, v in P.items() if k != "psi_m"}
    with pytest.raises(ValueError, match="did you mean `psi_m`"):
        lmc.Motor(**kw, psim=0.06)


def test_a_temperature_a_single_table_ignores_is_warned_about_and_a_set_says_what_it_is():
    m = lmc.Motor.paper()
    single = lmc.Table.generate(m, n_speed=8, n_torque=4)
    with pytest.warns(UserWarning, match="changes nothing"):
        c = single.lookup(100.0, 2000.0, 240.0, magnet_temp_c=140.0)
    # ... and flagged: the table covers its reference temperature only.
    assert c.flags & lmc.FLAG_TEMPERATURE_CLAMPED
    assert not single.lookup(100.0, 2000.0, 240.0, magnet_temp_c=20.0).flags & lmc.FLAG_TEMPERATURE_CLAMPED
    with pytest.warns(UserWarning, match="changes nothing"):
        many = single.lookup_many([100.0], [2000.0], [240.0], magnet_temp_c=140.0)
    assert many.flags[0] & lmc.FLAG_TEMPERATURE_CLAMPED
    # A set of a motor whose flux does not depend on the magnet temperature is warned about.
    with pytest.warns(UserWarning, match="does not depend on the magnet temperature"):
        lmc.Table.generate(m, n_speed=8, n_torque=4, magnet_temps_c=[20.0, 80.0])
    hot = lmc.Motor(**{**dict(ld=375e-6, lq=835e-6, rs=9.5e-3, psi_m=0.074, poles=6, i_max=400.0, vdc=240.0, c_fe=2.1e-2, gamma=1.5, rpm_max=11000.0), "psi_m_temp_coeff": -0.0011})
    s = lmc.Table.generate(hot, n_speed=8, n_torque=4, magnet_temps_c=[20.0, 80.0])
    assert "magnet_temps_c=[20.0, 80.0]" in repr(s) and "magnet_temps_c" not in repr(single)

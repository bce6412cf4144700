"""Temperature: motors of both kinds at magnet and winding temperatures, and tables over
magnet temperature — each checked against an independently built motor or table."""
import math
import pickle

import numpy as np
import pytest

import lmc

P = dict(ld=375e-6, lq=835e-6, rs=9.5e-3, psi_m=0.074, poles=6, i_max=400.0, vdc=240.0, c_fe=1.5, c_str=3.0e-8, gamma=1.6, rpm_max=11000.0)
ALPHA = -0.0011


def hot_paper():
    return lmc.Motor(**P, psi_m_temp_coeff=ALPHA)


def test_defaults_leave_todays_motor_unchanged():
    m = lmc.Motor(**P)
    assert (m.temp_ref_c, m.psi_m_temp_coeff, m.rs_temp_coeff) == (20.0, 0.0, 0.00393)
    a, b = m.optimal_current(150, 3000), m.optimal_current(150, 3000, magnet_temp_c=20.0, winding_temp_c=20.0)
    assert (a.id_a, a.iq_a, a.loss_w) == (b.id_a, b.iq_a, b.loss_w)


def test_a_motor_at_temperature_is_the_motor_with_scaled_psi_m_and_rs():
    m = hot_paper()
    for magnet, winding in [(150.0, 180.0), (-40.0, -40.0), (80.0, 20.0)]:
        scaled = lmc.Motor(**{**P, "psi_m": P["psi_m"] * (1 + ALPHA * (magnet - 20)), "rs": P["rs"] * (1 + 0.00393 * (winding - 20))})
        kw = dict(magnet_temp_c=magnet, winding_temp_c=winding)
        a, b = m.optimal_current(120, 4000, 200.0, **kw), scaled.optimal_current(120, 4000, 200.0)
        assert (a.id_a, a.iq_a, a.copper_w) == (b.id_a, b.iq_a, b.copper_w)
        assert m.max_torque(6000, **kw) == scaled.max_torque(6000)
        assert m.mtpa(100, **kw) == scaled.mtpa(100)
        a, b = m.mtpa_field_weakening(40, 6000, **kw), scaled.mtpa_field_weakening(40, 6000)
        assert (a.id_a, a.iq_a, a.loss_w) == (b.id_a, b.iq_a, b.loss_w)
        np.testing.assert_array_equal(m.max_torques([0, 5000], **kw), scaled.max_torques([0, 5000]))
        np.testing.assert_array_equal(m.optimal_currents([50, 100], 3000, **kw).id_a, scaled.optimal_currents([50, 100], 3000).id_a)
    # Hot magnets: less torque per ampere (−10 % of ψm at 150 °C for the paper motor).
    assert m.max_torque(0, magnet_temp_c=150) < m.max_torque(0) < m.max_torque(0, magnet_temp_c=-40)


def test_bad_temperatures_raise():
    m = hot_paper()
    for bad in [float("nan"), float("inf"), -200.0, 1000.0]:
        with pytest.raises(ValueError, match="magnet_temp_c"):
            m.optimal_current(100, 1000, magnet_temp_c=bad)
        with pytest.raises(ValueError, match="winding_temp_c"):
            m.max_torque(1000, winding_temp_c=bad)
    with pytest.raises(TypeError):
        m.mtpa(100, magnet_temp_c="hot")
    with pytest.raises(ValueError, match="psi_m_temp_coeff"):
        lmc.Motor(**P, psi_m_temp_coeff=-0.5)


def test_a_table_set_at_a_slice_temperature_is_that_temperatures_table():
    m = hot_paper()
    temps = [-40.0, 20.0, 80.0, 150.0]
    s = lmc.Table.generate(m, magnet_temps_c=temps)
    assert s.magnet_temps_c == temps
    rng = np.random.default_rng(3)
    t, w, v = rng.uniform(-300, 300, 200), rng.uniform(-11000, 11000, 200), rng.uniform(150, 240, 200)
    for temp in temps:
        scaled = lmc.Motor(**{**P, "psi_m": P["psi_m"] * (1 + ALPHA * (temp - 20))})
        one = lmc.Table.generate(scaled)
        a, b = s.lookup_many(t, w, v, magnet_temp_c=temp), one.lookup_many(t, w, v)
        np.testing.assert_array_equal(a.id_a, b.id_a)
        np.testing.assert_array_equal(a.iq_a, b.iq_a)
        np.testing.assert_array_equal(a.flags, b.flags)


def test_between_slices_the_set_is_near_the_exact_optimum_and_one_table_is_not():
    m = hot_paper()
    s = lmc.Table.generate(m, magnet_temps_c=[-40, 20, 80, 150])
    one = lmc.Table.generate(m)
    worst_set, worst_one = 0.0, 0.0
    for temp, torque, speed in [(120.0, 220.0, 1500.0), (-20.0, 150.0, 3000.0), (135.0, 60.0, 7000.0)]:
        exact = m.optimal_current(torque, speed, magnet_temp_c=temp)
        for table, worst in [(s, "set"), (one, "one")]:
            c = table.lookup(torque, speed, 240.0, **({"magnet_temp_c": temp} if worst == "set" else {}))
            hot = lmc.Motor(**{**P, "psi_m": P["psi_m"] * (1 + ALPHA * (temp - 20))})
            err = abs(hot.torque(c.id_a, c.iq_a) - exact.torque_nm) / exact.torque_nm
            if worst == "set":
                worst_set = max(worst_set, err)
            else:
                worst_one = max(worst_one, err)
    assert worst_set < 0.005
    assert worst_one > 0.02


def test_a_set_outside_its_range_clamps_and_flags_and_saves(tmp_path):
    s = lmc.Table.generate(hot_paper(), magnet_temps_c=[-40, 20, 80, 150])
    c = s.lookup(100, 2000, 240, magnet_temp_c=200)
    assert "TEMPERATURE_CLAMPED" in lmc.flag_names(c.flags) and math.isfinite(c.iq_a)
    assert not lmc.flag_names(s.lookup(100, 2000, 240, magnet_temp_c=100).flags)
    with pytest.raises(ValueError, match="magnet_temp_c"):
        s.lookup(100, 2000, 240, magnet_temp_c=float("nan"))
    path = tmp_path / "set.bin"
    s.save(path)
    back = lmc.Table.load(path)
    assert back.magnet_temps_c == s.magnet_temps_c
    a, b = back.lookup(150, 4000, 200, magnet_temp_c=55), s.lookup(150, 4000, 200, magnet_temp_c=55)
    assert (a.id_a, a.iq_a, a.flags) == (b.id_a, b.iq_a, b.flags)


def test_bad_temperature_lists_raise():
    m = hot_paper()
    for bad in [[20, -40], [20, 20], [20], [float("nan"), 20], list(range(20))]:
        with pytest.raises(ValueError):
            lmc.Table.generate(m, magnet_temps_c=bad)


def _map_csv(psi_m, n=13, i_max=400.0):
    """An analytic saturated machine's map with magnet flux psi_m (Wb)."""
    rows = ["id_a,iq_a,psi_d_wb,psi_q_wb"]
    for iq in np.linspace(-i_max, i_max, 2 * n - 1):
        for id_ in np.linspace(-i_max, 0, n):
            pd = psi_m + 375e-6 * id_ - 0.15 * 375e-6 * id_ * id_ / 400 - 0.15 * 375e-6 / 400 * iq * iq
            pq = 835e-6 * iq - 0.2 * 835e-6 * iq**3 / 400**2 - 0.3 * 375e-6 / 400 * id_ * iq
            rows.append(f"{float(id_)!r},{float(iq)!r},{float(pd)!r},{float(pq)!r}")
    return "\n".join(rows) + "\n"


BASE = 'name = "sat"\npoles = 8\nrs = 0.01\ni_max = 400.0\nvdc = 240.0\nrpm_max = 8000.0\nc_fe = 1.5\ngamma = 1.6\n'


def test_flux_maps_at_two_temperatures_interpolate_linearly(tmp_path):
    (tmp_path / "cold.csv").write_text(_map_csv(0.074))
    (tmp_path / "hot.csv").write_text(_map_csv(0.064))
    (tmp_path / "mid.csv").write_text(_map_csv(0.069))
    toml = BASE + '\n[[flux_maps]]\nmagnet_temp_c = 20.0\nfile = "cold.csv"\n[[flux_maps]]\nmagnet_temp_c = 120.0\nfile = "hot.csv"\n'
    (tmp_path / "m.toml").write_text(toml)
    (tmp_path / "mid.toml").write_text(BASE + 'flux_map = "mid.csv"\n')
    m, mid = lmc.Motor.from_toml(tmp_path / "m.toml"), lmc.Motor.from_toml(tmp_path / "mid.toml")
    a, b = m.optimal_current(150, 3000, magnet_temp_c=70.0), mid.optimal_current(150, 3000)
    # The blended map equals the map made at 70 °C up to the rounding of its node values
    # (ψ is linear in ψm here), so the optimum agrees to the solver's tolerance.
    assert a.id_a == pytest.approx(b.id_a, abs=1e-4) and a.iq_a == pytest.approx(b.iq_a, abs=1e-4)
    with pytest.raises(ValueError, match="magnet_temp_c"):
        m.optimal_current(150, 3000, magnet_temp_c=130.0)  # beyond the maps
    # Travels as text, both maps with it.
    again = pickle.loads(pickle.dumps(m))
    assert again == m
    assert again.optimal_current(150, 3000, magnet_temp_c=70.0).id_a == a.id_a
    s = lmc.Table.generate(m, magnet_temps_c=[20, 70, 120])
    assert s.lookup(100, 2000, 240, magnet_temp_c=70).iq_a == pytest.approx(lmc.Table.generate(mid).lookup(100, 2000, 240).iq_a, abs=1e-3)


def test_flux_maps_on_different_grids_or_out_of_order_are_errors_naming_the_file(tmp_path):
    (tmp_path / "cold.csv").write_text(_map_csv(0.074))
    (tmp_path / "coarse.csv").write_text(_map_csv(0.064, n=9))
    (tmp_path / "m.toml").write_text(BASE + '[[flux_maps]]\nmagnet_temp_c = 20.0\nfile = "cold.csv"\n[[flux_maps]]\nmagnet_temp_c = 120.0\nfile = "coarse.csv"\n')
    with pytest.raises(ValueError, match="coarse.csv"):
        lmc.Motor.from_toml(tmp_path / "m.toml")
    (tmp_path / "o.toml").write_text(BASE + '[[flux_maps]]\nmagnet_temp_c = 120.0\nfile = "cold.csv"\n[[flux_maps]]\nmagnet_temp_c = 20.0\nfile = "cold.csv"\n')
    with pytest.raises(ValueError, match="increasing"):
        lmc.Motor.from_toml(tmp_path / "o.toml")
    (tmp_path / "b.toml").write_text(BASE + 'flux_map = "cold.csv"\n[[flux_maps]]\nmagnet_temp_c = 20.0\nfile = "cold.csv"\n')
    with pytest.raises(ValueError, match="not both"):
        lmc.Motor.from_toml(tmp_path / "b.toml")


def test_one_flux_map_changes_rs_only_with_temperature(tmp_path):
    (tmp_path / "cold.csv").write_text(_map_csv(0.074))
    (tmp_path / "m.toml").write_text(BASE + 'flux_map = "cold.csv"\n')
    m = lmc.Motor.from_toml(tmp_path / "m.toml")
    a, b = m.optimal_current(150, 3000), m.optimal_current(150, 3000, magnet_temp_c=140.0, winding_temp_c=20.0)
    assert (a.id_a, a.iq_a) == (b.id_a, b.iq_a)
    hot = m.optimal_current(150, 3000, winding_temp_c=120.0)
    assert hot.copper_w > a.copper_w


def test_the_torque_error_figure_shows_the_set_beside_one_table(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from lmc import plot

    m = hot_paper()
    s = lmc.Table.generate(m, magnet_temps_c=[-40, 20, 80, 150])
    one = lmc.Table.generate(m)
    ax = plot.temperature_torque_error(m, s, one, [-40, 20, 80, 150], n=60)
    e = ax.lmc_errors
    assert max(e["set"]) < 0.5 and max(e["one"]) > 2.0
    ax.figure.savefig(tmp_path / "temperature.png")
    assert (tmp_path / "temperature.png").stat().st_size > 5000


def test_simulate_takes_temperatures_and_logs_them(tmp_path):
    m = hot_paper()
    one = lmc.simulate("torque-steps", motor=m, magnet_temp_c=150.0, winding_temp_c=150.0)
    sched = lmc.simulate("torque-steps", motor=m, magnet_temp_c=150.0, winding_temp_c=150.0, magnet_temps_c=[-40, 20, 80, 150])
    assert sched["mean_torque_error_nm"] < 0.2 * one["mean_torque_error_nm"]
    out = tmp_path / "run.mcap"
    r = lmc.simulate("drive-cycle", motor=m, cycle="us06", thermal=True, initial_temp_c=25.0, out=out, log_every=800)
    assert r["max_winding_c"] > 30.0 and r["end_magnet_c"] > 25.0
    log = lmc.read_mcap(out)
    assert "/temperature" in log and np.all(np.diff(log["/temperature"]["winding_c"]) > -5)
    for bad in [dict(magnet_temp_c=float("nan")), dict(thermal=True, magnet_temp_c=20.0), dict(thermal={"c_magnet_j_per_k": -1.0}), dict(magnet_temps_c=[20, -40]), dict(repeat=0), dict(repeat=-3)]:
        with pytest.raises(ValueError):
            lmc.simulate("torque-steps", motor=m, **bad)


def test_a_winding_axis_moves_the_lookup_to_the_hot_winding_optimum():
    # Copper-light, iron-heavy: the interior optimum moves with rs (exact solver as the truth).
    m = lmc.Motor(**{**P, "c_fe": 4.0}, psi_m_temp_coeff=ALPHA)
    plain = lmc.Table.generate(m, n_speed=24, n_torque=16, magnet_temps_c=[20.0, 100.0])
    axis = lmc.Table.generate(m, n_speed=24, n_torque=16, magnet_temps_c=[20.0, 100.0], winding_temps_c=[-40.0, 180.0])
    assert axis.winding_temps_c == [-40.0, 180.0] and plain.winding_temps_c is None
    closer = 0
    for torque, rpm in [(60.0, 3000.0), (100.0, 2500.0), (40.0, 2500.0), (150.0, 2000.0)]:
        exact = m.optimal_current(torque, rpm, magnet_temp_c=60.0, winding_temp_c=170.0)
        a = axis.lookup(torque, rpm, 240.0, magnet_temp_c=60.0, winding_temp_c=170.0)
        b = plain.lookup(torque, rpm, 240.0, magnet_temp_c=60.0, winding_temp_c=170.0)
        assert a.flags == 0 and b.flags == 0
        closer += abs(a.id_a - exact.id_a) < abs(b.id_a - exact.id_a)
        many = axis.lookup_many([torque], [rpm], [240.0], magnet_temp_c=60.0, winding_temp_c=170.0)
        assert many.id_a[0] == np.float32(a.id_a)
    assert closer == 4
    # Outside the axis: the nearest node, flagged.
    c = axis.lookup(60.0, 3000.0, 240.0, winding_temp_c=200.0)
    assert c.flags & lmc.FLAG_TEMPERATURE_CLAMPED
    for bad in ([180.0, -40.0], [20.0, 900.0]):
        with pytest.raises(ValueError, match="winding"):
            lmc.Table.generate(m, n_speed=8, n_torque=8, magnet_temps_c=[20.0, 100.0], winding_temps_c=bad)
    with pytest.raises(ValueError, match="winding_temp_c"):
        axis.lookup(60.0, 3000.0, 240.0, winding_temp_c=float("nan"))


def test_simulate_blends_the_winding_axis_at_the_plant_winding():
    m = lmc.Motor(**{**P, "c_fe": 4.0}, psi_m_temp_coeff=ALPHA)
    kw = dict(motor=m, magnet_temp_c=80.0, winding_temp_c=170.0, magnet_temps_c=[20.0, 100.0])
    plain = lmc.simulate("torque-steps", **kw)
    axis = lmc.simulate("torque-steps", **kw, winding_temps_c=[-40.0, 180.0])
    # The hot winding's optimum of the objective (motor + inverter): no more drive loss.
    drive = lambda r: r["motor_loss_j"] + r["inverter_j"]  # noqa: E731
    assert drive(axis) <= drive(plain) * (1 + 1e-6), (drive(axis), drive(plain))
    assert abs(axis["mean_torque_error_nm"] - plain["mean_torque_error_nm"]) < 0.05
    with pytest.raises(ValueError, match="winding"):
        lmc.simulate("torque-steps", **kw, winding_temps_c=[180.0, -40.0])

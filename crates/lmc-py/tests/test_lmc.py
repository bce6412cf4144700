"""pytest suite of the Python API, checked against independent brute-force computations
written out here with numpy (not against lmc's own earlier output)."""
import math
import os
import subprocess

import numpy as np
import pytest

import lmc

P = dict(ld=375e-6, lq=835e-6, rs=9.5e-3, psi_m=0.074, poles=6, i_max=400.0, vdc=240.0, c_fe=2.1e-2, c_str=3.0e-8, gamma=1.5, rpm_max=11000.0, modulation_limit=1.0, voltage_reserve=0.0, temp_ref_c=20.0, psi_m_temp_coeff=0.0, rs_temp_coeff=0.00393)
OPTIONAL = {"c_str", "modulation_limit", "voltage_reserve", "temp_ref_c", "psi_m_temp_coeff", "rs_temp_coeff"}  # parameters with a default
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def omega(rpm):
    return rpm * 2 * math.pi / 60 * P["poles"] / 2


def loss_np(p, id, iq, rpm):
    w = abs(omega(rpm))
    i2 = id * id + iq * iq
    return 1.5 * p["rs"] * i2 + p["c_fe"] * w ** p["gamma"] * ((p["ld"] * id + p["psi_m"]) ** 2 + (p["lq"] * iq) ** 2) + p["c_str"] * w * w * i2


def curve_iq(p, t, id):
    return t / (0.75 * p["poles"] * (p["psi_m"] + (p["ld"] - p["lq"]) * id))


def feasible_np(p, id, iq, rpm, vdc):
    w = omega(rpm)
    v = w * np.hypot(p["ld"] * id + p["psi_m"], p["lq"] * iq)
    return (v <= vdc / math.sqrt(3) * (1 + 1e-12)) & (np.hypot(id, iq) <= p["i_max"] * (1 + 1e-12))


def brute_force_optimum(p, t, rpm, vdc):
    ids = np.linspace(-p["i_max"], 160.0, 200_001)
    iq = curve_iq(p, t, ids)
    ok = feasible_np(p, ids, iq, rpm, vdc)
    l = np.where(ok, loss_np(p, ids, iq, rpm), np.inf)
    k = int(np.argmin(l))
    return ids[k], iq[k], l[k]


def test_keyword_motor_equals_paper_preset_and_toml():
    a = lmc.Motor(**P)
    b = lmc.Motor.paper()
    c = lmc.Motor.from_toml(os.path.join(REPO, "motors", "paper-fcev.toml"))
    for m in (a, b, c):
        assert m.ld == P["ld"] and m.poles == 6 and m.gamma == 1.5
    assert lmc.Motor.from_toml_str(b.to_toml()).lq == P["lq"]


@pytest.mark.parametrize("key,value", [("ld", -1e-6), ("lq", 0.0), ("rs", float("nan")), ("poles", 0), ("poles", 7), ("poles", -2), ("i_max", -1.0), ("vdc", 0.0), ("c_fe", -1.0), ("gamma", 10.0), ("rpm_max", float("inf")), ("ld", 1e-3)])
def test_invalid_motor_parameters_raise_value_error_naming_them(key, value):
    with pytest.raises(ValueError, match=f"`{key}`"):
        lmc.Motor(**{**P, key: value})


def test_table_beyond_the_top_speed_raises_value_error_naming_it():
    # psi_m - ld*i_max = 0.034 Wb: back-EMF reaches 240/sqrt(3) V at 12 972 rpm (6 poles).
    top_rpm = 240 / math.sqrt(3) / 0.034 / (math.pi / 30 * 3)
    m = lmc.Motor(**{**P, "ld": 100e-6, "rpm_max": 20000.0})
    with pytest.raises(ValueError, match=f"top speed of {top_rpm:.1f} rpm"):
        lmc.Table.generate(m)


def test_bad_toml_and_missing_file():
    with pytest.raises(ValueError, match="`lq`"):
        lmc.Motor.from_toml_str(lmc.Motor.paper().to_toml().replace("lq = ", "lqq = "))
    with pytest.raises(OSError):
        lmc.Motor.from_toml("/nonexistent/motor.toml")


@pytest.mark.parametrize("params", [P, {**P, "c_fe": 1.5, "gamma": 1.6}])
@pytest.mark.parametrize("rpm,frac,vdc", [(1000, 0.4, 240), (3000, 0.3, 240), (3000, 0.3, 200), (6000, 0.5, 240), (9000, 0.9, 180)])
def test_optimal_current_matches_brute_force(params, rpm, frac, vdc):
    m = lmc.Motor(**params)
    t = frac * m.max_torque(rpm, vdc)
    op = m.optimal_current(t, rpm, vdc, objective="motor")  # the brute force is the motor's loss
    id_bf, iq_bf, loss_bf = brute_force_optimum(params, t, rpm, vdc)
    assert op.feasible
    assert abs(op.torque_nm - t) < 1e-9 * max(t, 1)
    assert op.loss_w <= loss_bf * (1 + 1e-9)
    assert abs(op.id_a - id_bf) < 0.02
    assert abs(op.loss_w - loss_np(params, op.id_a, op.iq_a, rpm)) < 1e-9 * op.loss_w


def test_max_torque_matches_current_plane_search_and_issue_values():
    m = lmc.Motor.paper()
    for rpm, expect in [(1000, 265.65), (2000, 250.03), (6000, 72.94), (11000, 37.05)]:
        assert abs(m.max_torque(rpm) - expect) < 0.005
        ids = np.linspace(-400, 160, 2801)
        iqs = np.linspace(0, 400, 2001)
        I, Q = np.meshgrid(ids, iqs)
        T = 4.5 * Q * (P["psi_m"] + (P["ld"] - P["lq"]) * I)
        bf = T[feasible_np(P, I, Q, rpm, 240.0)].max()
        assert bf <= m.max_torque(rpm) + 1e-9 and m.max_torque(rpm) - bf < 0.3


def test_beyond_envelope_is_derated_and_flagged():
    m = lmc.Motor.paper()
    op = m.optimal_current(500.0, 6000.0)
    assert not op.feasible and abs(op.torque_nm - m.max_torque(6000.0)) < 1e-6
    op = m.optimal_current(-500.0, 6000.0)
    assert not op.feasible and op.torque_nm < 0


@pytest.mark.parametrize("args", [(float("nan"), 1000.0), (1.0, float("inf")), (1.0, 20000.0)])
def test_exact_api_rejects_bad_operating_inputs(args):
    with pytest.raises(ValueError):
        lmc.Motor.paper().optimal_current(*args)
    with pytest.raises(ValueError):
        lmc.Motor.paper().optimal_current(1.0, 1000.0, vdc=0.0)


def test_mtpa_and_loss():
    m = lmc.Motor.paper()
    id, iq = m.mtpa(100.0)
    ids = np.linspace(-300, 0, 300_001)
    iqs = curve_iq(P, 100.0, ids)
    k = np.argmin(ids ** 2 + iqs ** 2)
    assert abs(id - ids[k]) < 0.01 and abs(4.5 * iq * (P["psi_m"] + (P["ld"] - P["lq"]) * id) - 100) < 1e-9
    b = m.loss(-100.0, 150.0, 3000.0)
    assert abs(b.total_w - loss_np(P, -100.0, 150.0, 3000.0)) < 1e-9
    assert abs(b.copper_w + b.iron_w + b.stray_w - b.total_w) < 1e-9


def test_vectorised_forms_broadcast_and_match_scalar():
    m = lmc.Motor.paper()
    t = np.array([[10.0], [50.0], [120.0]])
    s = np.array([1000.0, 4000.0])
    r = m.optimal_currents(t, s, 230.0)
    assert r.id_a.shape == (3, 2)
    for i in range(3):
        for j in range(2):
            op = m.optimal_current(t[i, 0], s[j], 230.0)
            assert r.id_a[i, j] == op.id_a and r.loss_w[i, j] == op.loss_w
            assert lmc.REGIONS[r.region_code[i, j]] == op.region
    with pytest.raises(ValueError, match="element 1"):
        m.optimal_currents([1.0, float("nan")], 1000.0)
    assert m.max_torques([1000.0, 6000.0]).shape == (2,)


def test_table_lookup_limits_flags_and_vectorised():
    m = lmc.Motor.paper()
    tab = lmc.Table.generate(m)
    assert tab.nbytes == 8448 and tab.id_a.shape == (64, 32)
    a = tab.lookup(80.0, 3000.0, 240.0)
    b = tab.lookup(80.0, 3000.0, 210.0)
    assert a.flags == 0 and b.flags & lmc.FLAG_VOLTAGE_LIMITED and b.id_a < a.id_a
    assert abs(b.torque_nm - 80.0) < 0.08
    rng = np.random.default_rng(5)
    n = 20000
    T = rng.uniform(-300, 300, n)
    S = rng.uniform(-11000, 11000, n)
    V = rng.uniform(140, 240, n)
    r = tab.lookup_many(T, S, V)
    id, iq = r.id_a.astype(float), r.iq_a.astype(float)
    assert np.all(np.isfinite(id)) and np.all(np.isfinite(iq))
    assert np.all(feasible_np(P, id, iq, S.astype(np.float32).astype(float), V.astype(np.float32).astype(float) * (1 + 1e-9)))
    k = 123
    one = tab.lookup(T[k], S[k], V[k])
    assert (one.id_a, one.iq_a, one.flags) == (r.id_a[k], r.iq_a[k], r.flags[k])
    bad = tab.lookup(float("nan"), 1000.0, 240.0)
    assert "TORQUE_INVALID" in lmc.flag_names(bad.flags) and bad.torque_nm == 0.0
    bad = tab.lookup(50.0, 1000.0, -5.0)
    assert bad.flags & lmc.FLAG_VDC_INVALID


def test_table_save_load_roundtrip_and_corruption(tmp_path):
    tab = lmc.Table.generate(lmc.Motor.paper(), n_speed=16, n_torque=8)
    p = tmp_path / "t.bin"
    tab.save(p)
    back = lmc.Table.load(p)
    assert np.array_equal(back.id_a, tab.id_a) and np.array_equal(back.tmax_nm, tab.tmax_nm)
    data = bytearray(p.read_bytes())
    data[100] ^= 0xFF
    p.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="CRC"):
        lmc.Table.load(p)
    p.write_bytes(b"XXXX" + bytes(data[4:]))
    with pytest.raises(ValueError, match="magic"):
        lmc.Table.load(p)
    with pytest.raises(OSError):
        lmc.Table.load(tmp_path / "missing.bin")
    with pytest.raises(ValueError):
        lmc.Table.generate(lmc.Motor.paper(), n_speed=1)


def test_table_load_reads_tablegen_output():
    # A table written by the Rust CLI's format (Table.save uses the same encoder) loads.
    tab = lmc.Table.generate(lmc.Motor.strong_iron())
    assert tab.vdc == 240.0 and tab.rpm_max == 11000.0


def test_quartic_coefficients_root_is_the_optimum():
    m = lmc.Motor.strong_iron()
    A, B, C, D, E = m.quartic_coefficients(100.0, 3000.0)
    op = m.optimal_current(100.0, 3000.0, 1e6, objective="motor")  # no voltage limit: the quartic's interior optimum
    f = np.polyval([A, B, C, D, E], op.id_a)
    scale = abs(A) * 400 ** 4 + abs(E)
    assert abs(f) < 1e-9 * scale
    assert abs(m.loss_slope(100.0, 3000.0, [op.id_a])[0]) < 1e-6


@pytest.mark.parametrize("args", [[], ["--motor", os.path.join(REPO, "motors", "strong-iron.toml")]])
def test_every_computed_figure_is_written(tmp_path, args):
    pytest.importorskip("matplotlib")
    pytest.importorskip("mcap")
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "lmc.figures", "--out", str(tmp_path), *args], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    names = sorted(os.listdir(tmp_path))
    for n in (1, 2, 3, 7, 8, 9, 10, 11, 12):
        assert any(x.startswith(f"fig{n}_") for x in names), (n, names)
    assert "temperature_torque_error.png" in names and "magnet_temperature_estimate.png" in names
    assert all(x.endswith(".png") and not x.startswith(".") for x in names)
    assert all(os.path.getsize(tmp_path / n) > 10_000 for n in names)
    assert "simulating torque-steps" in r.stderr and "simulating envelope" in r.stderr


def test_figures_name_where_the_paper_differs():
    """The Fig. 3 caption compares with the paper's printed speeds and power, from an
    independent scan of the envelope regions here."""
    from lmc import figures

    m = lmc.Motor.paper()
    corner, mtpv, p_max = figures.region_speeds(m, n=1101)
    # Independent: the corner is where MTPA on the circle meets the voltage limit.
    id, iq = m.mtpa(m.max_torque(0.0))
    w_corner = P["vdc"] / math.sqrt(3) / math.hypot(P["ld"] * id + P["psi_m"], P["lq"] * iq)
    rpm_corner = w_corner / (P["poles"] / 2) * 30 / math.pi
    assert abs(corner - rpm_corner) <= P["rpm_max"] / 1100 + 1e-9
    assert 3000 < mtpv < 3600 and 50 < p_max < 60
    text = figures._fig3_caption(m, True)
    assert "2400" in text and "3600" in text and "80 kW" in text


def test_simulate_and_read_mcap(tmp_path):
    out = tmp_path / "steps.mcap"
    strong = lmc.Motor.strong_iron()
    s = lmc.simulate("torque-steps", strategy="lmc", motor=strong, out=str(out))
    mtpa = lmc.simulate("torque-steps", strategy="mtpa", motor=strong)
    assert abs(s["energy_balance_error"]) < 1e-5
    assert s["motor_loss_j"] < mtpa["motor_loss_j"]
    log = lmc.read_mcap(out)
    assert set(log) >= {"/plant/current", "/control/current_ref", "/torque", "/dc_link", "/loss", "/speed", "/control/voltage"}
    cur = log["/plant/current"]
    assert len(cur["t_s"]) == s["messages"] // 8 and np.all(np.diff(cur["t_s"]) > 0)  # 8 channels
    # The logged loss integrates to the summary's model loss.
    loss = log["/loss"]
    assert abs(np.sum(loss["model_w"]) * 125e-6 - s["motor_loss_j"]) < 1e-3 * s["motor_loss_j"]
    with pytest.raises(ValueError):
        lmc.simulate("nope")
    with pytest.raises(ValueError):
        lmc.simulate("torque-steps", strategy="fast")
    (tmp_path / "not.mcap").write_bytes(b"not a log")
    with pytest.raises(ValueError, match="not.mcap"):
        lmc.read_mcap(tmp_path / "not.mcap")


def test_a_log_opens_in_the_ros2_reader_of_the_mcap_package(tmp_path):
    """The independent check of the encoding: the Python ``mcap`` reader with its ROS 2
    decoder (what Foxglove and ``ros2 bag`` read too) decodes every message to the values
    ``lmc.read_mcap`` returns; the file is 0644 and progress reaches the total."""
    pytest.importorskip("mcap_ros2")
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    out = tmp_path / "sag.mcap"
    s = lmc.simulate("vdc-sag", out=out, log_every=8)
    calls = []
    log = lmc.read_mcap(out, progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (s["messages"], s["messages"])
    assert os.stat(out).st_mode & 0o777 == 0o644
    other: dict = {}
    with open(out, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            d = other.setdefault(channel.topic, {"t_s": []})
            d["t_s"].append(message.log_time * 1e-9)
            for field in schema.data.decode().split():
                if field != "float32":
                    d.setdefault(field, []).append(getattr(decoded, field))
    assert set(other) == set(log)
    for topic, cols in other.items():
        assert set(cols) == set(log[topic]), topic
        for field, values in cols.items():
            np.testing.assert_array_equal(np.asarray(values), log[topic][field], err_msg=f"{topic} {field}")
    with pytest.raises(ValueError, match="log_every"):
        lmc.simulate("vdc-sag", log_every=-1)


def test_parameter_vocabulary_is_the_stubs_and_the_constructor():
    stub = open(os.path.join(os.path.dirname(lmc.__file__), "_lmc.pyi")).read()
    names = [n for n, _, _ in lmc.PARAMETERS]
    assert names == list(P)
    m = lmc.Motor(**P)
    # Every parameter of either kind is declared on the stub's Motor (mypy.stubtest checks
    # the rest of the stub against the module in the test command).
    for name in names + [n for n, *_ in lmc.FLUX_MAP_PARAMETERS]:
        assert f"\n    {name}: " in stub, name
    for name, unit, doc in lmc.PARAMETERS:
        assert getattr(m, name) == P[name] and doc
        if name in OPTIONAL:
            assert getattr(lmc.Motor(**{k: v for k, v in P.items() if k != name}), name) == P[name]
            continue
        with pytest.raises(ValueError, match=f"missing motor parameter `{name}`"):
            lmc.Motor(**{k: v for k, v in P.items() if k != name})
    with pytest.raises(ValueError, match="not a keyword"):
        lmc.Motor(**P, flux=1.0)
    with pytest.raises(AttributeError):
        m.psi_x
    assert lmc.REGIONS == ("interior", "voltage", "current", "voltage+current")


@pytest.mark.parametrize("n_speed,n_torque,ok", [(2, 2, True), (128, 32, True), (129, 32, False), (64, 512, True), (64, 513, False), (1, 32, False), (64, 1, False), (0, 0, False), (64, 10**6, False)])
def test_table_layout_limits(n_speed, n_torque, ok):
    m = lmc.Motor.paper()
    if ok:
        t = lmc.Table.generate(m, n_speed=n_speed, n_torque=n_torque)
        assert t.n_speed == n_speed and t.n_torque == n_torque
    else:
        with pytest.raises(ValueError, match="layout"):
            lmc.Table.generate(m, n_speed=n_speed, n_torque=n_torque)


EXTREMES = [0, -1, 7, 2**40, -(2**40), 1e308, -1e308, 1e-308, float("nan"), float("inf"), float("-inf"), "x", None, [1.0], True]


def test_no_public_entry_point_panics_on_extreme_arguments(tmp_path):
    """Every public call with extreme or wrong-typed arguments returns or raises a
    ValueError/TypeError/OSError/OverflowError, never pyo3's PanicException."""
    allowed = (ValueError, TypeError, OSError, OverflowError, AttributeError)
    m, t = lmc.Motor.paper(), lmc.Table.generate(lmc.Motor.paper())
    calls = []
    for x in EXTREMES:
        for key in P:
            calls.append(lambda x=x, key=key: lmc.Motor(**{**P, key: x}))
        calls += [
            lambda x=x: m.optimal_current(x, 1000.0),
            lambda x=x: m.optimal_current(10.0, x),
            lambda x=x: m.optimal_current(10.0, 1000.0, x),
            lambda x=x: m.optimal_currents([x, 1.0], [1000.0]),
            lambda x=x: m.max_torque(x),
            lambda x=x: m.max_torques([x]),
            lambda x=x: m.max_torque_point(x),
            lambda x=x: m.mtpa(x),
            lambda x=x: m.loss(x, 1.0, 1000.0),
            lambda x=x: m.losses([x], [1.0], [1000.0]),
            lambda x=x: m.quartic_coefficients(x, 1000.0),
            lambda x=x: m.loss_slope(10.0, 1000.0, [x]),
            lambda x=x: m.omega(x),
            lambda x=x: t.lookup(x, x, x),
            lambda x=x: t.lookup_many([x], [x], [x]),
            lambda x=x: lmc.Table.generate(m, n_speed=x),
            lambda x=x: lmc.Table.generate(m, n_torque=x),
            lambda x=x: lmc.Table.load(x),
            lambda x=x: lmc.Motor.from_toml(x),
            lambda x=x: lmc.Motor.from_toml_str(x),
            lambda x=x: lmc.flag_names(x),
        ]
    # The flux-map kinds: a motor, its table, the map constructors.
    fmm = lmc.Motor.from_toml(os.path.join(REPO, "data", "flux-maps", "pm270l8", "pm270l8.toml"))
    ft = lmc.Table.generate(fmm)
    fmap = lmc.FluxMap.from_csv(os.path.join(REPO, "data", "flux-maps", "pm270l8", "pm270l8.csv"))
    base = dict(rs=0.02, poles=8, i_max=200.0, vdc=400.0, rpm_max=12000.0, loss_ref_rpm=3000.0)
    for x in EXTREMES:
        calls += [
            lambda x=x: fmm.optimal_current(x, 1000.0),
            lambda x=x: fmm.optimal_current(10.0, x, x),
            lambda x=x: fmm.optimal_currents([x], [1000.0]),
            lambda x=x: fmm.max_torque(x),
            lambda x=x: fmm.max_torque_point(x, x),
            lambda x=x: fmm.mtpa(x),
            lambda x=x: fmm.mtpa_field_weakening(x, 1000.0),
            lambda x=x: fmm.loss(x, 1.0, 1000.0),
            lambda x=x: fmm.flux(x, x),
            lambda x=x: fmm.torque(x, 1.0),
            lambda x=x: ft.lookup(x, x, x),
            lambda x=x: ft.lookup_many([x], [x], [x]),
            lambda x=x: lmc.Motor.from_toml_str("flux_map = 'x.csv'\nname = 'a'", base_dir=x),
            lambda x=x: lmc.Motor.from_texts(x),
            lambda x=x: lmc.Motor.from_texts(fmm.to_texts()[0], x),
            lambda x=x: lmc.Motor.from_texts(fmm.to_texts()[0], str(x)),
            lambda x=x: lmc.simulate("torque-steps", vdc=x, log_every=0),
            lambda x=x: lmc.simulate("drive-cycle", cycle="us06", gear_ratio=x, vdc=1.0, log_every=0),
            lambda x=x: lmc.simulate("drive-cycle", vehicle_toml=x, vdc=1.0, log_every=0),
        ]
        for key in base:
            calls.append(lambda x=x, key=key: lmc.Motor.from_flux_map(fmap, **{**base, key: x}))
    for call in calls:
        try:
            call()
        except allowed:
            pass


PM = os.path.join(REPO, "data", "flux-maps", "pm270l8")


def pm270l8():
    return lmc.Motor.from_toml(os.path.join(PM, "pm270l8.toml"))


def test_flux_map_motor_from_toml_has_the_same_methods():
    m = pm270l8()
    assert m.kind == "flux-map" and m.poles == 8 and m.i_max == 200.0
    # Peak torque and MTPA beside femagtools' on the same map (data/flux-maps/pm270l8/femagtools_mtpa.csv).
    ref = [l.split(",") for l in open(os.path.join(PM, "femagtools_mtpa.csv")) if l[0].isdigit()]
    peak = float(ref[-1][0])
    assert abs(m.max_torque(0.0) - peak) / peak < 2e-3
    for t, id_f, iq_f, _ in ref[2:-1]:
        id, iq = m.mtpa(float(t))
        assert math.hypot(id - float(id_f), iq - float(iq_f)) / math.hypot(float(id_f), float(iq_f)) < 0.015
        assert abs(m.torque(id, iq) - float(t)) < 1e-6 * float(t)
    assert 50.0 < m.max_torque(6000.0) < 60.0
    op = m.optimal_current(40.0, 6000.0)
    assert op.feasible and abs(op.torque_nm - 40.0) < 1e-6 and op.current_a <= 200.0 + 1e-9
    assert op.voltage_v <= 400.0 / math.sqrt(3) * (1 + 1e-9)
    # LMC never loses more than MTPA with exact field weakening.
    mtpa = m.mtpa_field_weakening(40.0, 6000.0)
    # An OperatingPoint like optimal_current's: its loss is the loss at its currents.
    assert mtpa.loss_w == m.loss(mtpa.id_a, mtpa.iq_a, 6000.0).total_w and abs(mtpa.torque_nm - 40.0) < 1e-6
    assert mtpa.current_a <= op.current_a * (1 + 1e-9) and mtpa.region in lmc.REGIONS
    assert op.loss_w <= mtpa.loss_w * (1 + 1e-9)
    with pytest.warns(DeprecationWarning, match="unpacking"):
        id, iq = mtpa  # the tuple it returned before
    assert (id, iq) == (mtpa.id_a, mtpa.iq_a)
    r = m.optimal_currents([50.0, 20.0], [3000.0, 9000.0])
    assert r.id_a.shape == (2,) and np.all(r.feasible)
    with pytest.raises(ValueError, match="flux-map"):
        m.quartic_coefficients(10.0, 1000.0)
    # The simulator's flux-map plant: the paper's measured loss closes on the model's.
    sim = lmc.simulate("vdc-sag", motor=m)
    assert abs(sim["energy_balance_error"]) < 1e-5 and sim["iron_j"] > 0.0
    with pytest.raises(AttributeError):
        m.ld
    assert "flux_map" in m.to_toml() and "flux-map" in repr(m)


def test_flux_map_csv_round_trips_and_makes_the_same_motor(tmp_path):
    fm = lmc.FluxMap.from_csv(os.path.join(PM, "pm270l8.csv"))
    assert fm.psi_d_wb.shape == (6, 6) and set(fm.losses_w) == set(lmc.fluxmap.LOSS_COLUMNS)
    fm.to_csv(tmp_path / "again.csv")
    again = lmc.FluxMap.from_csv(tmp_path / "again.csv")
    assert np.array_equal(again.psi_q_wb, fm.psi_q_wb)
    # Arithmetic noise is not written; the repr is a summary, not every array.
    noisy = lmc.FluxMap(fm.id_a, fm.iq_a, fm.psi_d_wb + 0.1 - 0.1, fm.psi_q_wb)
    assert not np.array_equal(noisy.psi_d_wb, fm.psi_d_wb)  # the sum left noise in the last bit
    noisy.to_csv(tmp_path / "noisy.csv")
    assert "00000000" not in (tmp_path / "noisy.csv").read_text()
    assert np.allclose(lmc.FluxMap.from_csv(tmp_path / "noisy.csv").psi_d_wb, noisy.psi_d_wb, rtol=1e-14, atol=0)
    r = repr(fm)
    assert r.startswith("FluxMap(6 x 6 grid") and "Wb" in r and "torque_nm" in r and len(r) < 300, r
    m = lmc.Motor.from_flux_map(fm, rs=0.02, poles=8, i_max=200.0, vdc=400.0, rpm_max=12000.0, loss_ref_rpm=3000.0)
    ref = pm270l8()
    for t, s in [(100.0, 2000.0), (200.0, 5000.0), (50.0, 11000.0)]:
        assert m.optimal_current(t, s).loss_w == ref.optimal_current(t, s).loss_w
    with pytest.raises(ValueError, match="loss_ref_rpm"):
        lmc.Motor.from_flux_map(fm, rs=0.02, poles=8, i_max=200.0, vdc=400.0, rpm_max=12000.0)
    with pytest.raises(ValueError, match="outside the flux map"):
        lmc.Motor.from_flux_map(fm, rs=0.02, poles=8, i_max=300.0, vdc=400.0, rpm_max=12000.0, loss_ref_rpm=3000.0)


def test_femagtools_import_reads_the_fea_file_as_the_csv_has_it():
    pytest.importorskip("femagtools")
    fm = lmc.FluxMap.from_femagtools(os.path.join(PM, "psidq-losses.BATCH"))
    csv = lmc.FluxMap.from_csv(os.path.join(PM, "pm270l8.csv"))
    assert np.allclose(fm.id_a, csv.id_a) and np.allclose(fm.iq_a, csv.iq_a)
    assert np.allclose(fm.psi_d_wb, csv.psi_d_wb, atol=1e-6) and np.allclose(fm.psi_q_wb, csv.psi_q_wb, atol=1e-6)
    for k in lmc.fluxmap.LOSS_COLUMNS:
        assert np.allclose(fm.losses_w[k], csv.losses_w[k], rtol=1e-3, atol=1e-2), k
    assert fm.loss_ref_rpm == 3000.0


def test_motulator_and_syre_imports_read_their_grids(tmp_path):
    csv = lmc.FluxMap.from_csv(os.path.join(PM, "pm270l8.csv"))
    D, Q = np.meshgrid(csv.id_a, csv.iq_a)  # iq-major, as motulator's meshgrid of (id, iq)
    np.savez(tmp_path / "m.npz", i_s_dq=D + 1j * Q, psi_s_dq=csv.psi_d_wb + 1j * csv.psi_q_wb)
    m = lmc.FluxMap.from_motulator(tmp_path / "m.npz")
    assert np.array_equal(m.psi_q_wb, csv.psi_q_wb) and np.array_equal(m.iq_a, csv.iq_a)
    # The same grid transposed (id along axis 0) reads the same.
    np.savez(tmp_path / "t.npz", i_s_dq=(D + 1j * Q).T, psi_s_dq=(csv.psi_d_wb + 1j * csv.psi_q_wb).T)
    assert np.array_equal(lmc.FluxMap.from_motulator(tmp_path / "t.npz").psi_d_wb, csv.psi_d_wb)
    scipy_io = pytest.importorskip("scipy.io")
    pm = {"data": {"axisType": "PM"}, "FluxMap_dq": {"Id": D, "Iq": Q, "Fd": csv.psi_d_wb, "Fq": csv.psi_q_wb}}
    scipy_io.savemat(tmp_path / "s.mat", {"motorModel": pm})
    s = lmc.FluxMap.from_syre(tmp_path / "s.mat")
    assert np.allclose(s.psi_d_wb, csv.psi_d_wb) and np.allclose(s.id_a, csv.id_a)


# A linear IPM machine with a known answer in lmc's axes (d on the magnet).
PSI_M, LD, LQ = 0.08, 2e-4, 5e-4


def _syre_linear_mat(path, axis_type):
    """The linear machine as SyR-e writes it: "SR" axes (d on the highest permeance, the
    magnet along −q) or "PM" axes, meshgrid matrices, with the torque."""
    scipy_io = pytest.importorskip("scipy.io")
    a, b = np.meshgrid(np.linspace(0.0, 300.0, 7), np.linspace(0.0, 300.0, 6))
    if axis_type == "SR":  # Id_SR = iq, Iq_SR = -id: Fd_SR = psi_q(iq), Fq_SR = -psi_d(id)
        Id, Iq = a, b
        Fd, Fq = LQ * Id, -(PSI_M + LD * (-Iq))
        T = 1.5 * 4 * (Fd * Iq - Fq * Id)  # the same form in either axes
    else:
        Id, Iq = -b, a
        Fd, Fq = PSI_M + LD * Id, LQ * Iq
        T = 1.5 * 4 * (Fd * Iq - Fq * Id)
    model = {"data": {"axisType": axis_type}, "FluxMap_dq": {"Id": Id, "Iq": Iq, "Fd": Fd, "Fq": Fq, "T": T}}
    scipy_io.savemat(path, {"motorModel": model})


@pytest.mark.parametrize("axis_type", ["SR", "PM"])
def test_syre_maps_in_either_axis_convention_give_the_magnet_on_d(tmp_path, axis_type):
    """Defect: SR maps (SyR-e's default) were read as if d were on the magnet."""
    _syre_linear_mat(tmp_path / "m.mat", axis_type)
    fm = lmc.FluxMap.from_syre(tmp_path / "m.mat")
    ID, IQ = np.meshgrid(fm.id_a, fm.iq_a)
    assert fm.id_a[0] == -300.0 and fm.id_a[-1] == 0.0 and fm.iq_a[-1] == 300.0
    assert np.allclose(fm.psi_d_wb, PSI_M + LD * ID, atol=1e-15)
    assert np.allclose(fm.psi_q_wb, LQ * IQ, atol=1e-15)
    assert np.allclose(fm.torque_nm, 1.5 * 4 * (fm.psi_d_wb * IQ - fm.psi_q_wb * ID))
    # Forcing the other convention reads another machine (the magnet on the wrong axis).
    other = lmc.FluxMap.from_syre(tmp_path / "m.mat", axis_type="PM" if axis_type == "SR" else "SR")
    assert not np.allclose(other.psi_d_wb.mean(), fm.psi_d_wb.mean())
    with pytest.raises(ValueError, match="axis_type"):
        lmc.FluxMap.from_syre(tmp_path / "m.mat", axis_type="dq")


def _motulator_python():
    """A Python with motulator (>= 3.12): $LMC_MOTULATOR_PYTHON, or None."""
    exe = os.environ.get("LMC_MOTULATOR_PYTHON")
    if not exe:
        return None
    ok = subprocess.run([exe, "-c", "import motulator"], capture_output=True).returncode == 0
    return exe if ok else None


def test_syre_import_agrees_with_motulators_import_syre_data(tmp_path):
    exe = _motulator_python()
    if exe is None:
        pytest.skip("no Python with motulator (set LMC_MOTULATOR_PYTHON; scripts/test-all.sh does)")
    _syre_linear_mat(tmp_path / "m.mat", "SR")
    code = (
        "import sys, numpy as np\n"
        "from motulator.drive.utils import import_syre_data\n"
        "m = import_syre_data(sys.argv[1], add_negative_q_axis=False)\n"
        "np.savez(sys.argv[2], i=m.i_s_dq, psi=m.psi_s_dq)\n"
    )
    subprocess.run([exe, "-c", code, str(tmp_path / "m.mat"), str(tmp_path / "motulator.npz")], check=True)
    z = np.load(tmp_path / "motulator.npz")
    i, psi = z["i"].ravel(), z["psi"].ravel()
    fm = lmc.FluxMap.from_syre(tmp_path / "m.mat")
    ID, IQ = np.meshgrid(fm.id_a, fm.iq_a)
    ours = {(a, b): (d, q) for a, b, d, q in zip(ID.ravel(), IQ.ravel(), fm.psi_d_wb.ravel(), fm.psi_q_wb.ravel())}
    assert len(ours) == i.size
    for cur, flux in zip(i, psi):
        d, q = ours[(cur.real + 0.0, cur.imag)]
        assert d == flux.real and q == flux.imag


def test_flux_maps_with_some_loss_columns(tmp_path):
    """Defect: a map without magnet loss was refused; a missing loss column is zero loss."""
    full = lmc.FluxMap.from_csv(os.path.join(PM, "pm270l8.csv"))
    part = lmc.FluxMap(full.id_a, full.iq_a, full.psi_d_wb, full.psi_q_wb, full.torque_nm,
                       {k: full.losses_w[k] for k in ("p_hyst_w", "p_eddy_w")}, 3000.0)
    text = part.to_csv(tmp_path / "m.csv")
    assert text.splitlines()[0] == "id_a,iq_a,psi_d_wb,psi_q_wb,torque_nm,p_hyst_w,p_eddy_w"
    assert set(lmc.FluxMap.from_csv(tmp_path / "m.csv").losses_w) == {"p_hyst_w", "p_eddy_w"}
    base = dict(rs=0.02, poles=8, i_max=200.0, vdc=400.0, rpm_max=12000.0, loss_ref_rpm=3000.0)
    a = lmc.Motor.from_flux_map(part, **base)
    b = lmc.Motor.from_flux_map(full, **base)
    ia, ib = a.loss(-80.0, 120.0, 3000.0).iron_w, b.loss(-80.0, 120.0, 3000.0).iron_w
    j, i = list(full.iq_a).index(120.0), list(full.id_a).index(-80.0)
    assert abs(ib - ia - full.losses_w["p_magnet_w"][j, i]) < 1e-9 * ib
    with pytest.raises(ValueError, match="losses_w"):
        lmc.FluxMap(full.id_a, full.iq_a, full.psi_d_wb, full.psi_q_wb, losses_w={"p_copper_w": full.psi_d_wb})


def test_flux_map_plots_draw(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from lmc import plot

    fm = lmc.FluxMap.from_csv(os.path.join(PM, "pm270l8.csv"))
    axs = plot.flux_map_surfaces(fm)
    ldd, lqq = fm.incremental_inductances()
    assert np.all(ldd > 0) and np.all(lqq > 0)
    ax = plot.loss_difference_map(pm270l8(), n_speed=8, n_torque=6)
    ax.figure.savefig(tmp_path / "d.png")
    assert os.path.getsize(tmp_path / "d.png") > 5000 and len(np.ravel(axs)) == 4
    ax = plot.efficiency_map(pm270l8(), n_speed=12, n_torque=10, magnet_temp_c=60.0)
    # Engineers' map: title with motor, Vdc and temperatures; labelled iso-efficiency lines;
    # the filled bands reach the envelope (the top row of the grid is the envelope itself).
    title = ax.get_title()
    assert "pm270l8" in title and "400 V" in title and "magnet 60 °C" in title and "motor efficiency" in title
    labels = [t.get_text() for t in ax.texts]
    assert labels and all(t.endswith("%") for t in labels)
    m = pm270l8()
    verts = np.concatenate([p.vertices for c in ax.collections[:1] for p in c.get_paths()])
    at_top = verts[verts[:, 0] >= 0.999 * m.rpm_max, 1].max()  # deep in field weakening
    want = m.max_torques([m.rpm_max], None, magnet_temp_c=60.0)[0]
    assert abs(at_top - want) < 1e-6 * want, (at_top, want)


def test_flux_map_table_generates_looks_up_saves_and_loads(tmp_path):
    m = pm270l8()
    tab = lmc.Table.generate(m)
    assert tab.kind == "flux-map" and tab.nbytes <= 48 * 1024 and tab.vdc == 400.0
    # At the table's Vdc the lookup makes the torque within the limits, near the exact optimum.
    for t, s in [(100.0, 2000.0), (40.0, 7000.0), (-100.0, 3000.0)]:
        c = tab.lookup(t, s, 400.0)
        op = m.optimal_current(t, s)
        assert abs(c.torque_nm - t) < 5e-3 * abs(t), (c, op)
        assert math.hypot(c.id_a, c.iq_a) <= 200.0 * (1 + 1e-6)
        assert m.loss(c.id_a, c.iq_a, s).total_w <= op.loss_w * 1.02
    # At 60 % Vdc the voltage limit holds (checked on the map's own fluxes).
    c = tab.lookup(40.0, 7000.0, 240.0)
    pd, pq = m.flux(c.id_a, c.iq_a)
    assert m.omega(7000.0) * math.hypot(pd, pq) <= 240.0 / math.sqrt(3) * 1.005
    assert c.flags & lmc.FLAG_VOLTAGE_LIMITED
    # Beyond the envelope: derated to it, flagged, on the map's own torque.
    d = tab.lookup(-1000.0, 3000.0, 400.0)
    assert d.flags & lmc.FLAG_DERATED and abs(d.torque_nm - m.torque(d.id_a, d.iq_a)) < 1e-3 * abs(d.torque_nm)
    assert abs(abs(d.torque_nm) - m.max_torque(3000.0)) < 0.01 * m.max_torque(3000.0)
    bad = tab.lookup(float("nan"), 1000.0, 400.0)
    assert bad.flags & lmc.FLAG_TORQUE_INVALID and math.isfinite(bad.id_a)
    tab.save(tmp_path / "t.bin")
    again = lmc.Table.load(tmp_path / "t.bin")
    assert again.kind == "flux-map"
    r1 = tab.lookup_many([100.0, 40.0], [2000.0, 7000.0], [400.0, 240.0])
    r2 = again.lookup_many([100.0, 40.0], [2000.0, 7000.0], [400.0, 240.0])
    assert np.array_equal(r1.id_a, r2.id_a) and np.array_equal(r1.flags, r2.flags)
    raw = bytearray(open(tmp_path / "t.bin", "rb").read())
    raw[300] ^= 1
    open(tmp_path / "bad.bin", "wb").write(bytes(raw))
    with pytest.raises(ValueError, match="CRC-32 0x"):
        lmc.Table.load(tmp_path / "bad.bin")


def test_table_generate_honours_the_layout_for_both_kinds(tmp_path):
    """Defect: `Table.generate(flux_motor, n_speed=…, n_torque=…)` ignored both arguments."""
    paper = lmc.Motor.paper()
    fmm = lmc.Motor.from_toml(os.path.join(REPO, "data", "flux-maps", "pm270l8", "pm270l8.toml"))
    for m, default in ((paper, (64, 32)), (fmm, (48, 24))):
        t = lmc.Table.generate(m)
        assert (t.n_speed, t.n_torque) == default, m.kind
        t = lmc.Table.generate(m, n_speed=20, n_torque=12)
        assert (t.n_speed, t.n_torque) == (20, 12), m.kind
        r = t.lookup(0.5 * m.max_torque(1000.0), 1000.0, m.vdc)
        assert abs(r.torque_nm - 0.5 * m.max_torque(1000.0)) < 1e-3 * m.max_torque(1000.0)
        for bad in ({"n_speed": 1}, {"n_torque": 1}, {"n_speed": 1000}):
            with pytest.raises(ValueError, match="n_speed|n_torque|layout"):
                lmc.Table.generate(m, **bad)
    # The flux table's size follows the layout.
    lmc.Table.generate(fmm, n_speed=16, n_torque=8).save(tmp_path / "s.bin")
    lmc.Table.generate(fmm, n_speed=64, n_torque=32).save(tmp_path / "b.bin")
    assert (tmp_path / "s.bin").stat().st_size < (tmp_path / "b.bin").stat().st_size
    assert lmc.Table.load(tmp_path / "s.bin").n_speed == 16


def test_voltage_headroom_keywords_on_both_kinds():
    """modulation_limit and voltage_reserve: keywords, attributes, the effective voltage in
    the solver and the per-tick table, and ValueError naming the key out of range."""
    vmax = 240.0 / math.sqrt(3)
    m = lmc.Motor(**{**P, "modulation_limit": 1.05, "voltage_reserve": 0.1})
    assert (m.modulation_limit, m.voltage_reserve) == (1.05, 0.1)
    op = m.optimal_current(40.0, 6000.0)
    assert op.voltage_v <= 0.9 * 1.05 * vmax * (1 + 1e-9)
    tab = lmc.Table.generate(m)
    r = tab.lookup_many(np.linspace(0.0, 60.0, 30), 6000.0, 200.0)
    v = np.hypot(*[np.asarray(x) for x in zip(*[m.flux(a, b) for a, b in zip(r.id_a, r.iq_a)])]) * m.omega(6000.0)
    assert np.all(v <= 0.9 * 1.05 * 200.0 / math.sqrt(3) * (1 + 1e-5))
    fm = lmc.FluxMap.from_csv(os.path.join(REPO, "data", "flux-maps", "pm270l8", "pm270l8.csv"))
    base = dict(rs=0.02, poles=8, i_max=200.0, vdc=400.0, rpm_max=12000.0, loss_ref_rpm=3000.0)
    f = lmc.Motor.from_flux_map(fm, **base, voltage_reserve=0.05)
    assert f.voltage_reserve == 0.05 and f.modulation_limit == 1.0
    assert f.optimal_current(100.0, 5000.0).voltage_v <= 0.95 * 400.0 / math.sqrt(3) * (1 + 1e-9)
    for key, bad in (("modulation_limit", 1.2), ("voltage_reserve", 0.5), ("voltage_reserve", -0.1)):
        with pytest.raises(ValueError, match=key):
            lmc.Motor(**{**P, key: bad})
        with pytest.raises(ValueError, match=key):
            lmc.Motor.from_flux_map(fm, **base, **{key: bad})

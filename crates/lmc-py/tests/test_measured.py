"""Measured maps as tools and benches write them (issue 29, item 1): motulator's ``.npz`` and
``.mat`` in its 2-D and flat layouts, and scattered measured points resampled onto a grid,
each checked against the analytic map it was written from; the torque column compared with the
torque the fluxes imply; bad files with their errors."""
import math
import os
import warnings

import numpy as np
import pytest

import lmc

pytest.importorskip("scipy")
import scipy.io  # noqa: E402

POLES = 10


def truth(d, q, ridge=0.0):
    """A saturated PM-SyRM-like map (the issue's reproduction family): ψd increases along id,
    ψq saturates along iq, a cross term and optionally a ridge along iq = 0."""
    psi_d = 0.04 + 2.5e-4 * d + 2e-7 * q * q + ridge * np.exp(-(q / 5) ** 2 - (d / 30) ** 2)
    psi_q = 0.12 * np.tanh(q / 200.0) + 1e-7 * d * q
    return psi_d, psi_q


def grid(step=5.0, lim=145.0):
    d = np.arange(-lim, 5.0 + 1e-9, step)
    q = np.arange(-lim, lim + 1e-9, step)
    return np.meshgrid(d, q, indexing="ij")  # motulator's layout: d along axis 0


def implied_torque(d, q, psi_d, psi_q):
    return 1.5 * POLES / 2 * (psi_d * q - psi_q * d)


@pytest.mark.parametrize("ext", ["npz", "mat"])
@pytest.mark.parametrize("layout", ["ij", "iq-major", "flat"])
def test_every_motulator_layout_reads_the_same_map(tmp_path, ext, layout):
    D, Q = grid()
    psi_d, psi_q = truth(D, Q)
    i, psi = D + 1j * Q, psi_d + 1j * psi_q
    tau = implied_torque(D, Q, psi_d, psi_q) / 1.012
    if layout == "iq-major":
        i, psi, tau = i.T, psi.T, tau.T
    elif layout == "flat":
        perm = np.random.default_rng(1).permutation(i.size)  # rows in any order
        i, psi, tau = i.ravel()[perm], psi.ravel()[perm], tau.ravel()[perm]
    path = tmp_path / f"map.{ext}"
    arrays = dict(i_s_dq=i, psi_s_dq=psi, tau_M=tau)
    np.savez(path, **arrays) if ext == "npz" else scipy.io.savemat(path, arrays)
    fm = lmc.FluxMap.from_motulator(path)
    Dq, Qq = np.meshgrid(fm.id_a, fm.iq_a)  # lmc's iq-major grid
    want_d, want_q = truth(Dq, Qq)
    assert fm.psi_d_wb.shape == (59, 31) and fm.extrapolated is None
    np.testing.assert_allclose(fm.psi_d_wb, want_d, rtol=0, atol=1e-15)
    np.testing.assert_allclose(fm.psi_q_wb, want_q, rtol=0, atol=1e-15)
    # The measured torque is 1.2 % below what the fluxes imply: reported as such.
    agree = fm.torque_agreement(POLES)
    assert abs(agree["median_pct"] - 1.2) < 1e-6 and agree["cells"] > 100
    # Making a motor of it says so too (the warning tablegen prints).
    with pytest.warns(UserWarning, match="FEA torque"):
        m = lmc.Motor.from_flux_map(fm, rs=0.02, poles=POLES, i_max=145.0, vdc=400.0, rpm_max=9000.0, c_fe=0.0, gamma=1.5)
    assert m.optimal_current(30.0, 1000.0).feasible


def test_a_measured_cloud_is_resampled_exactly_where_the_truth_is_planar(tmp_path):
    """A rig that cannot reach high current at strong field weakening: points with
    id < −100 A and |iq| > 100 A are missing. For a planar map the triangulation and the linear
    extension are exact, so the resampled grid equals the truth everywhere; the missing corner
    is marked as extrapolated and warned about."""
    D, Q = grid(step=10.0)
    keep = ~((D < -100) & (np.abs(Q) > 100))
    d, q = D[keep], Q[keep]
    psi_d, psi_q = 0.04 + 2.5e-4 * d + 1e-5 * q, 6e-4 * q + 2e-5 * d
    lines = ["id_a,iq_a,psi_d_wb,psi_q_wb"] + [f"{a},{b},{float(c)!r},{float(e)!r}" for a, b, c, e in zip(d, q, psi_d, psi_q)]
    (tmp_path / "bench.csv").write_text("\n".join(lines) + "\n")
    with pytest.warns(UserWarning, match="outside the measured points' hull"):
        fm = lmc.FluxMap.from_csv(tmp_path / "bench.csv")
    Dq, Qq = np.meshgrid(fm.id_a, fm.iq_a)
    np.testing.assert_allclose(fm.psi_d_wb, 0.04 + 2.5e-4 * Dq + 1e-5 * Qq, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fm.psi_q_wb, 6e-4 * Qq + 2e-5 * Dq, rtol=0, atol=1e-12)
    # Outside the convex hull of the measured points: the far tips of the missing corners
    # (cells inside the hull are interpolated, also exactly for a plane).
    corner = (Dq < -100) & (np.abs(Qq) > 100)
    assert fm.extrapolated.any() and not (fm.extrapolated & ~corner).any() and "extrapolated" in repr(fm)
    lmc.Motor.from_flux_map(fm, rs=0.02, poles=POLES, i_max=145.0, vdc=400.0, rpm_max=9000.0, c_fe=0.0, gamma=1.5)
    # Written out and read back (an `extrapolated` column, which tablegen's findings count).
    fm.to_csv(tmp_path / "grid.csv")
    assert "extrapolated" in (tmp_path / "grid.csv").read_text().splitlines()[0]
    back = lmc.FluxMap.from_csv(tmp_path / "grid.csv")
    np.testing.assert_array_equal(back.extrapolated, fm.extrapolated)


def test_a_random_cloud_of_a_saturated_map_resamples_within_its_curvature():
    """Random bench points of the saturated truth: the resampled grid is within the
    interpolation error of a linear triangulation (second derivative × spacing²), judged on
    the truth."""
    rng = np.random.default_rng(7)
    d = rng.uniform(-145.0, 5.0, 2500)
    q = rng.uniform(-145.0, 145.0, 2500)
    psi_d, psi_q = truth(d, q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the hull's corners
        fm = lmc.FluxMap.from_scattered(d, q, {"psi_d_wb": psi_d, "psi_q_wb": psi_q}, step_a=5.0)
    Dq, Qq = np.meshgrid(fm.id_a, fm.iq_a)
    want_d, want_q = truth(Dq, Qq)
    inside = ~fm.extrapolated
    assert inside.mean() > 0.9
    assert np.max(np.abs(fm.psi_d_wb - want_d)[inside]) < 2e-4  # 0.5 % of psi_m
    assert np.max(np.abs(fm.psi_q_wb - want_q)[inside]) < 2e-4


def test_bad_measured_files_are_errors_naming_what_is_wrong(tmp_path):
    D, Q = grid(step=29.0)
    np.savez(tmp_path / "no_psi.npz", i_s_dq=D + 1j * Q)
    with pytest.raises(ValueError, match="missing `psi_s_dq`.*i_s_dq"):
        lmc.FluxMap.from_motulator(tmp_path / "no_psi.npz")
    np.savez(tmp_path / "shape.npz", i_s_dq=D + 1j * Q, psi_s_dq=(D + 1j * Q)[:, :-1])
    with pytest.raises(ValueError, match="shape"):
        lmc.FluxMap.from_motulator(tmp_path / "shape.npz")
    with pytest.raises(ValueError, match="at least 3 distinct `id_a`"):
        lmc.FluxMap.from_scattered([0.0, 10.0, 0.0, 10.0], [0.0, 0.0, 5.0, 9.0], {"psi_d_wb": [1, 2, 3, 4], "psi_q_wb": [1, 2, 3, 4]})
    with pytest.raises(ValueError, match="triangulated"):
        x = np.arange(5.0)
        lmc.FluxMap.from_scattered(x, 2 * x, {"psi_d_wb": x, "psi_q_wb": x})
    with pytest.raises(ValueError, match="missing `psi_q_wb`"):
        lmc.FluxMap.from_scattered([0, 1, 2], [0, 1, 2], {"psi_d_wb": [1, 2, 3]})


def test_measurement_noise_is_read_with_a_warning_saying_where_and_how_much():
    """The issue's ridge of ψd along iq = 0 (strong enough that ψd does not increase along id
    there): the map makes a motor, with a UserWarning naming the axis, the size and the place
    of the largest change; the motor's torque and loss-minimizing current are sane."""
    ax = np.arange(-150.0, 150.0 + 1e-9, 5.0)
    D, Q = np.meshgrid(ax, ax)
    psi_d = 0.04 + 2.5e-4 * D + 0.006 * np.exp(-(Q / 5) ** 2 - (D / 8) ** 2)
    fm = lmc.FluxMap(ax, ax, psi_d, 6e-4 * Q)
    with pytest.warns(UserWarning, match=r"psi_d along id does not increase .*measurement noise.* mWb, at \(id"):
        m = lmc.Motor.from_flux_map(fm, rs=0.02, poles=POLES, i_max=145.0, vdc=400.0, rpm_max=9500.0, c_fe=0.0, gamma=1.5)
    op = m.optimal_current(20.0, 3000.0)
    assert op.feasible and abs(op.torque_nm - 20.0) < 1e-6


def test_a_map_whose_halves_differ_is_looked_up_on_the_half_of_the_torque():
    """The issue's asymmetric map (item 4): ψd = 0.04 + 2.5e-4·d + 2e-6·q, ψq = 6e-4·q +
    0.004·tanh(q/50)². The per-tick table solves a negative torque on the measured iq < 0 half
    (it mirrored the iq ≥ 0 half): −30 N·m at 1000 rpm is −30 N·m on the map, as +30 is +30."""
    ax = np.arange(-150.0, 150.0 + 1e-9, 5.0)
    D, Q = np.meshgrid(ax, ax)
    fm = lmc.FluxMap(ax, ax, 0.04 + 2.5e-4 * D + 2e-6 * Q, 6e-4 * Q + 0.004 * np.tanh(Q / 50) ** 2)
    m = lmc.Motor.from_flux_map(fm, rs=0.02, poles=POLES, i_max=145.0, vdc=400.0, rpm_max=9500.0, c_fe=0.0, gamma=1.5)
    tab = lmc.Table.generate(m)
    for t in (30.0, -30.0):
        c = tab.lookup(t, 1000.0, 400.0)
        assert math.copysign(1.0, c.iq_a) == math.copysign(1.0, t)
        assert abs(m.torque(c.id_a, c.iq_a) - t) <= 5e-3 * abs(t), (t, c)
        exact = m.optimal_current(t, 1000.0)
        assert abs(m.torque(exact.id_a, exact.iq_a) - t) <= 1e-6 * abs(t)

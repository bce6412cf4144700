"""lmc.sweep: local and Dask engines, a killed worker, resume, error rows, pickling, CLI.

Bounded to about a minute: 2 designs × 2 short cycles (hwfet, us06) × 2 strategies on the
paper motor's family. Rows are compared with the serial run and with direct `lmc.simulate`
calls (wall-clock and worker columns excepted).
"""
import math
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import lmc

pd = pytest.importorskip("pandas")
distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[3]
PM270 = ROOT / "data" / "flux-maps" / "pm270l8" / "pm270l8.toml"
CYCLES = ["hwfet", "us06"]
STRATEGIES = ["lmc", "mtpa"]
VARYING = {"wall_s", "task_wall_s", "worker"}


def _designs():
    return [lmc.Motor.paper(), lmc.Motor.strong_iron()]


def _comparable(frame):
    cols = [c for c in frame.columns if c not in VARYING]
    return frame[cols].reset_index(drop=True)


def _assert_same_rows(a, b):
    pd.testing.assert_frame_equal(_comparable(a), _comparable(b), check_exact=True)


@pytest.fixture(scope="module")
def serial():
    return lmc.sweep(_designs(), cycles=CYCLES, strategies=STRATEGIES, workers=1, progress=False)


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as c:
        with Client(c) as client:
            yield client


def test_serial_rows_equal_direct_simulate_calls(serial):
    assert len(serial) == 8 and (serial["status"] == "ok").all(), serial[["design", "error"]]
    assert serial["key"].is_unique
    assert set(serial["cycle"]) == set(CYCLES) and set(serial["strategy"]) == set(STRATEGIES)
    # Drive cycles run on a stiff link at each design's own vdc, and the rows say which.
    assert (serial["dc_link"] == "stiff").all()
    own = {d.name: d.motor().vdc for d in (lmc.sweeps.as_design(x, k) for k, x in enumerate(_designs()))}
    assert (serial["vdc"] == serial["design"].map(own)).all()
    assert (serial["min_vdc_v"] == serial["vdc"]).all() and (serial["max_vdc_v"] == serial["vdc"]).all()
    for col in lmc.SIMULATE_KEYS:
        assert col in serial.columns
    row = serial.iloc[5]
    motor = _designs()[1] if row["design"] == "strong-iron" else _designs()[0]
    direct = lmc.simulate("drive-cycle", motor=motor, cycle=row["cycle"], strategy=row["strategy"], log_every=0, thermal=True)
    for k, v in direct.items():
        if k != "wall_s":
            assert row[k] == v, k
    assert row["lmc_version"] == lmc.__version__
    assert 0.0 <= row["voltage_limited_share"] <= 1.0
    # The heat columns: the run's hottest nodes, the design's ratings at its base speed.
    assert row["magnet_max_c"] == direct["max_magnet_c"] and row["winding_max_c"] == direct["max_winding_c"]
    assert row["magnet_max_c"] > 65.0  # heated from the coolant
    base = motor.base_speed_rpm()
    assert row["base_speed_rpm"] == base
    assert 0.0 < row["s1_torque_nm"] < row["peak_30s_torque_nm"] <= motor.max_torque(base) * (1 + 1e-9)
    assert row["s1_torque_nm"] == motor.thermal_envelope(base)


def test_threads_give_the_serial_rows(serial):
    threaded = lmc.sweep(_designs(), cycles=CYCLES, strategies=STRATEGIES, workers=2, progress=False)
    _assert_same_rows(serial, threaded)


def test_local_cluster_of_two_processes_gives_the_serial_rows(serial, cluster):
    frame = lmc.sweep(_designs(), cycles=CYCLES, strategies=STRATEGIES, client=cluster, progress=False)
    _assert_same_rows(serial, frame)
    pids = {w.split(":")[1] for w in frame["worker"]}
    assert str(os.getpid()) not in pids
    assert len(pids) == 2, pids


def _executing(dask_worker):
    return os.getpid(), len(dask_worker.state.executing)


def _kill_a_busy_worker(client, executing, sweep: threading.Thread, patience_s: float = 30.0):
    """SIGKILL the first worker seen executing a task while ``sweep`` runs; its pid, or None."""
    deadline = time.monotonic() + patience_s
    while time.monotonic() < deadline and sweep.is_alive():
        busy = [pid for pid, n in client.run(executing).values() if n > 0]
        if busy:
            time.sleep(0.2)  # well inside a run of about a second
            os.kill(busy[0], signal.SIGKILL)
            return busy[0]
        time.sleep(0.05)
    return None


def test_a_worker_killed_mid_task_loses_and_duplicates_nothing(serial, cluster):
    result = {}

    def run():
        result["frame"] = lmc.sweep(_designs(), cycles=CYCLES, strategies=STRATEGIES, client=cluster, progress=False)

    t = threading.Thread(target=run)
    t.start()
    killed = _kill_a_busy_worker(cluster, _executing, t)
    t.join(120.0)
    assert killed is not None, "no worker was seen executing"
    # The scheduler saw tasks of this sweep lost with the worker (processing -> released by
    # its clean-up) and ran them again elsewhere.
    lost = [e for e in cluster.cluster.scheduler.transition_log
            if str(e[0]).startswith("lmc-sweep-") and e[1] == "processing" and e[2] == "released"
            and "worker" in str(e[4])]
    assert lost, "no task was lost with the killed worker"
    frame = result["frame"]
    assert len(frame) == 8 and frame["key"].is_unique
    assert (frame["status"] == "ok").all(), frame[["design", "cycle", "strategy", "error"]]
    _assert_same_rows(serial, frame)


def test_resume_runs_only_the_rows_not_yet_written(serial, tmp_path):
    out = tmp_path / "sweep"
    designs = [ROOT / "motors" / "paper-fcev.toml", ROOT / "motors" / "strong-iron.toml"]
    cmd = [sys.executable, "-m", "lmc", "sweep", *map(str, designs), "--cycles", ",".join(CYCLES),
           "--out", str(out), "--workers", "1", "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and len(list(out.glob("part-*.parquet"))) < 3:
        time.sleep(0.02)
    proc.kill()
    proc.wait()
    k = len(list(out.glob("part-*.parquet")))
    assert 3 <= k < 8, k
    frame = lmc.sweep(designs, cycles=CYCLES, strategies=STRATEGIES, out=out, workers=2, progress=False)
    here = frame["worker"].str.endswith(f":{os.getpid()}")
    assert here.sum() == 8 - k
    assert len(list(out.glob("part-*.parquet"))) == 8
    assert not list(out.glob(".*tmp"))
    _assert_same_rows(serial.drop(columns=["design", "design_hash", "key"]),
                      frame.drop(columns=["design", "design_hash", "key"]))
    stamps = {f: f.stat().st_mtime_ns for f in out.glob("part-*.parquet")}
    again = lmc.sweep(designs, cycles=CYCLES, strategies=STRATEGIES, out=out, progress=False)
    pd.testing.assert_frame_equal(again, frame)  # wall times too: read back, not run again
    assert stamps == {f: f.stat().st_mtime_ns for f in out.glob("part-*.parquet")}
    dataset = pd.read_parquet(out)
    assert len(dataset) == 8 and set(dataset["key"]) == set(frame["key"])


def test_a_failing_design_gives_error_rows_and_the_others_finish(tmp_path):
    bad = {n: getattr(lmc.Motor.paper(), n) for n, _, _ in lmc.PARAMETERS}
    bad.update(ld=-1.0, name="negative-ld")
    designs = [bad, tmp_path / "missing.toml", lmc.Motor.paper()]
    frame = lmc.sweep(designs, cycles="us06", strategies="mtpa", out=tmp_path / "o", progress=False)
    assert list(frame["status"]) == ["error", "error", "ok"]
    assert "ld" in frame["error"][0]
    assert "missing.toml" in frame["error"][1] and "FileNotFoundError" in frame["error"][1]
    assert math.isnan(frame["dc_j"][0]) and frame["dc_j"][2] > 0


def test_bad_sweep_arguments_are_value_errors():
    m = lmc.Motor.paper()
    with pytest.raises(ValueError, match="cycles"):
        lmc.sweep(m, cycles="nope", progress=False)
    with pytest.raises(ValueError, match="strategies"):
        lmc.sweep(m, strategies="fast", progress=False)
    with pytest.raises(ValueError, match="vdc"):
        lmc.sweep(m, vdc=[-5.0], progress=False)
    with pytest.raises(ValueError, match="retries"):
        lmc.sweep(m, retries=-1, progress=False)
    with pytest.raises(ValueError, match="vdc"):
        lmc.simulate("drive-cycle", vdc=float("nan"))
    with pytest.raises(ValueError, match="gear_ratio"):
        lmc.simulate("drive-cycle", cycle="us06", gear_ratio=0.0)


def test_stiff_dc_link_and_gear_ratio_reach_the_simulation():
    m = lmc.Motor.paper()
    frame = lmc.sweep(m, cycles="us06", strategies="lmc", vdc=[None, 200.0, "fuel-cell"], gear_ratio=[None, 8.0], progress=False)
    assert len(frame) == 6 and (frame["status"] == "ok").all()
    assert list(frame["dc_link"]) == ["stiff"] * 4 + ["fuel-cell"] * 2
    assert list(frame["vdc"][:4]) == [m.vdc, m.vdc, 200.0, 200.0] and frame["vdc"][4:].isna().all()
    # The stack sags under load below its open-circuit voltage (the table's).
    assert (frame["min_vdc_v"][4:] < frame["max_vdc_v"][4:] - 20.0).all()
    direct = lmc.simulate("drive-cycle", motor=m, cycle="us06", vdc=200.0, gear_ratio=8.0, log_every=0, thermal=True)
    assert frame["dc_j"][3] == direct["dc_j"]
    stack = lmc.simulate("drive-cycle", motor=m, cycle="us06", fuel_cell=True, log_every=0, thermal=True)
    assert frame["dc_j"][4] == stack["dc_j"]
    assert len(set(frame["dc_j"])) == 6
    with pytest.raises(ValueError, match="exclude each other"):
        lmc.simulate("drive-cycle", motor=m, vdc=200.0, fuel_cell=True)


@pytest.mark.parametrize("which", ["constant", "flux-map"])
def test_motors_pickle_to_equal_motors_with_identical_simulations(which):
    m = lmc.Motor.strong_iron() if which == "constant" else lmc.Motor.from_toml(PM270)
    back = pickle.loads(pickle.dumps(m))
    assert back == m and back.kind == m.kind and back.name == m.name
    assert back.to_texts() == m.to_texts()
    a = lmc.simulate("torque-steps", motor=m, log_every=0)
    b = lmc.simulate("torque-steps", motor=back, log_every=0)
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b
    assert m != lmc.Motor.paper()


def test_design_family_grid_and_seeded_random():
    base = lmc.Motor.paper()
    grid = lmc.design_family(base, grid={"psi_m": [0.08, 0.1], "poles": [4, 8]})
    assert len(grid) == 4 and len({d.hash for d in grid}) == 4
    motors = [d.motor() for d in grid]
    assert sorted((m.psi_m, m.poles) for m in motors) == [(0.08, 4), (0.08, 8), (0.1, 4), (0.1, 8)]
    r1 = lmc.design_family(base, random={"rs": (0.01, 0.02), "poles": (4, 10)}, n=6, seed=7)
    r2 = lmc.design_family(base, random={"rs": (0.01, 0.02), "poles": (4, 10)}, n=6, seed=7)
    assert [d.toml for d in r1] == [d.toml for d in r2]
    for m in (d.motor() for d in r1):
        assert 0.01 <= m.rs <= 0.02 and m.poles in (4, 6, 8, 10)
        assert m.ld == base.ld
    flux = lmc.design_family(lmc.Motor.from_toml(PM270), grid={"i_max": [150.0, 200.0]})
    assert [d.motor().i_max for d in flux] == [150.0, 200.0] and flux[0].csv is not None
    with pytest.raises(ValueError, match="`n`"):
        lmc.design_family(base, random={"rs": (0.01, 0.02)})
    # A base with an [inverter] table keeps it in every design (it used to be refused).
    inv = dict(vce0_v=0.0, r_on_ohm=2e-3)
    with_inv = lmc.Motor.from_toml_str(lmc.Motor.paper().to_toml() + "\n[inverter]\nvce0_v = 0.0\nr_on_ohm = 2e-3\n")
    family = lmc.design_family(with_inv, grid={"rs": [0.01, 0.02]})
    for d in family:
        got = d.motor().inverter
        assert (got["vce0_v"], got["r_on_ohm"]) == (inv["vce0_v"], inv["r_on_ohm"])
    with pytest.raises(ValueError, match="`inverter` cannot be varied"):
        lmc.design_family(with_inv, grid={"inverter": [1, 2]})


def test_swept_values_are_columns_of_the_rows_and_the_savings(tmp_path):
    """A family's varied keys (``vdc`` too, as ``design_vdc``) are columns of the sweep's rows,
    kept when rows are resumed from ``out``, and of ``lmc.savings``, beside the loss split,
    whose parts add up to the DC saving."""
    fam = lmc.design_family(lmc.Motor.strong_iron(), grid={"psi_m": [0.07, 0.08], "vdc": [240.0, 300.0]})
    assert fam[3].varied == (("psi_m", 0.08), ("vdc", 300.0))
    frame = lmc.sweep(fam, cycles="us06", progress=False, out=tmp_path / "s")
    assert (frame["status"] == "ok").all()
    assert list(frame.columns[13:15]) == ["psi_m", "design_vdc"]
    for d in fam:
        rows = frame[frame["design"] == d.name]
        assert (rows["psi_m"] == d.motor().psi_m).all() and (rows["design_vdc"] == d.motor().vdc).all()
        assert (rows["vdc"] == d.motor().vdc).all()  # run on its own vdc
    again = lmc.sweep(fam, cycles="us06", progress=False, out=tmp_path / "s")
    pd.testing.assert_frame_equal(_comparable(frame), _comparable(again))
    s = lmc.savings(frame)
    assert list(s.columns[:3]) == ["design", "psi_m", "design_vdc"]
    parts = s["motor_loss_saved_wh"] + s["inverter_loss_saved_wh"]
    shaft = s["mtpa_shaft_wh"] - s["lmc_shaft_wh"]
    # DC energy = shaft + motor loss + inverter loss (+ field energy), so the split and the
    # change of shaft work (a run derated near its limits falls behind) explain the saving.
    assert np.allclose(s["saving_wh"], parts + shaft, rtol=0.02, atol=0.05), s[["saving_wh", "motor_loss_saved_wh", "inverter_loss_saved_wh"]]


def test_cli_prints_the_savings_table(tmp_path):
    cmd = [sys.executable, "-m", "lmc", "sweep", str(ROOT / "motors" / "strong-iron.toml"),
           "--cycles", "us06", "--no-progress"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "saving_pct" in p.stdout and "strong-iron" in p.stdout


def test_savings_and_plot(serial):
    s = lmc.savings(serial)
    assert len(s) == 4
    a = serial[(serial.strategy == "lmc")].set_index(["design", "cycle"])["dc_j"]
    b = serial[(serial.strategy == "mtpa")].set_index(["design", "cycle"])["dc_j"]
    want = 100.0 * (b - a) / b.abs()
    got = s.set_index(["design", "cycle"])["saving_pct"]
    assert np.allclose(got.loc[want.index].to_numpy(), want.to_numpy())
    import matplotlib

    matplotlib.use("Agg")
    from lmc.plot import sweep_savings

    ax = sweep_savings(serial)
    assert len(ax.patches) == 4
    assert "saved by lmc against mtpa" in ax.get_title()


def test_savings_rank_designs_that_meet_a_requirement_and_mark_the_pareto_front(serial):
    # Two more designs with different S1 torques: the paper motor with a weaker and a
    # stronger cooling; the requirement leaves one out.
    warm = lmc.Motor.paper().with_thermal({"r_housing_coolant_k_per_w": 0.03})
    warm = lmc.Motor.from_toml_str(warm.to_toml().replace('name = "paper-fcev"', 'name = "paper-warm"'))
    designs = [lmc.Motor.paper(), lmc.Motor.strong_iron(), warm]
    frame = lmc.sweep(designs, cycles=["hwfet"], strategies=STRATEGIES, workers=2, progress=False)
    s1 = frame.drop_duplicates("design").set_index("design")["s1_torque_nm"]
    need = float(s1.sort_values().iloc[1])  # the two strongest meet it
    table = lmc.savings(frame, require={"s1_torque_nm": need})
    assert len(table) == 3
    meets = table.set_index("design")["meets_requirement"]
    assert meets.sum() == 2 and not meets[s1.idxmin()]
    # Rank: the designs that meet it by energy, by brute force over the rows.
    ok = table[table["meets_requirement"]].sort_values("lmc_dc_wh")
    assert list(ok["rank"]) == [1.0, 2.0]
    assert table[~table["meets_requirement"]]["rank"].isna().all()
    # Pareto: no other design has both less energy and more S1 torque.
    for _, r in table.iterrows():
        others = table[table["design"] != r["design"]]
        dominated = ((others["lmc_dc_wh"] <= r["lmc_dc_wh"]) & (others["s1_torque_nm"] >= r["s1_torque_nm"])).any()
        assert r["pareto"] == (not dominated), r
    with pytest.raises(ValueError, match="not a column"):
        lmc.savings(frame, require={"s1_torque": 10.0})
    with pytest.raises(ValueError, match="finite"):
        lmc.savings(frame, require={"s1_torque_nm": float("nan")})
    import matplotlib

    matplotlib.use("Agg")
    from lmc.plot import sweep_ranking

    ax = sweep_ranking(frame, require={"s1_torque_nm": need})
    assert "sustained torque" in ax.get_title()
    assert len(ax.collections) == 2 and len(ax.lines) == 2  # meets/not; front and requirement


def _free_port():
    import socket

    with socket.socket() as so:
        so.bind(("127.0.0.1", 0))
        return so.getsockname()[1]


def test_a_cluster_started_from_its_command_lines_survives_a_killed_worker(serial, tmp_path):
    """`dask scheduler` and two `dask worker` processes as a cluster is started by hand (own
    ports, no LocalCluster); one worker SIGKILLed mid-sweep: every row exactly once."""
    from distributed import Client

    bindir = Path(sys.executable).parent
    dask = str(bindir / "dask")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)]
    try:
        for k in range(2):
            procs.append(subprocess.Popen([dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                                           "--name", f"w{k}", "--local-directory", str(tmp_path / f"w{k}")],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            result = {}

            def run():
                result["frame"] = lmc.sweep(_designs(), cycles=CYCLES, strategies=STRATEGIES, client=client, progress=False)

            def executing(dask_worker):  # local: pickled by value to workers that cannot import this file
                import os

                return os.getpid(), len(dask_worker.state.executing)

            t = threading.Thread(target=run)
            t.start()
            killed = _kill_a_busy_worker(client, executing, t, patience_s=60.0)
            t.join(180.0)
            assert killed is not None, "no worker was seen executing"
            frame = result["frame"]
            assert len(frame) == 8 and frame["key"].is_unique
            assert (frame["status"] == "ok").all(), frame[["design", "cycle", "strategy", "error"]]
            _assert_same_rows(serial, frame)
            assert str(killed) not in {w.split(":")[1] for w in frame["worker"]}
    finally:
        for p in procs:
            p.kill()
            p.wait(timeout=30)


def test_the_slurm_recipe_renders_a_job_script_that_starts_a_worker():
    """The README's SLURM recipe as far as a machine without SLURM allows: dask-jobqueue
    renders the job script, which starts a `dask worker` on the scheduler with its limits."""
    jobqueue = pytest.importorskip("dask_jobqueue")
    # The recipe of help(lmc.sweep): SLURMCluster(cores=1, memory="2GB").
    cluster = jobqueue.SLURMCluster(cores=1, memory="2GB", scheduler_options={"dashboard_address": None})
    try:
        script = cluster.job_script()
        address = cluster.scheduler_address
    finally:
        cluster.close()
    assert script.startswith("#!/usr/bin/env bash")
    for line in ("#SBATCH --cpus-per-task=1", "#SBATCH --mem=2G"):
        assert line in script, script
    worker = next(line for line in script.splitlines() if "dask_worker" in line or "dask worker" in line)
    assert address in worker and "--nthreads 1" in worker and "--memory-limit" in worker, script
    assert "recipe" not in script  # nothing of ours leaked in
    assert "SLURMCluster(cores=1, memory=\"2GB\")" in lmc.sweep.__doc__


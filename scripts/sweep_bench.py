#!/usr/bin/env python3
"""Speed-up of `lmc.sweep`: 16 tasks (8 designs of the paper motor's family × us06 × lmc/mtpa)
serially, on 2 local threads (the default engine), on 2 local processes, and on a Dask
LocalCluster of 2 worker processes. Prints wall times and the ratios to the serial run, all
in one sitting (this machine's wall clock drifts ±30 % between sittings).

    python scripts/sweep_bench.py [--cycle us06] [--designs 8] [--write]

``--write`` puts the table into docs/results.md (section sweep-speedup).
"""
import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import lmc
from lmc.sweeps import _tasks, run_task


def processes(designs, cycle, n):
    tasks = _tasks(designs, [cycle], ["lmc", "mtpa"], None, None, None)
    with ProcessPoolExecutor(max_workers=n) as pool:
        return list(pool.map(run_task, tasks))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycle", default="us06")
    ap.add_argument("--designs", type=int, default=8)
    ap.add_argument("--write", action="store_true", help="write the table into docs/results.md")
    a = ap.parse_args()
    designs = lmc.design_family(lmc.Motor.paper(), random={"psi_m": (0.09, 0.11), "rs": (0.008, 0.014)}, n=a.designs, seed=1)
    kw = dict(cycles=[a.cycle], strategies=["lmc", "mtpa"], progress=False)
    times = {}
    t = time.perf_counter()
    serial = lmc.sweep(designs, workers=1, **kw)
    times["serial (1 thread)"] = time.perf_counter() - t
    t = time.perf_counter()
    threads = lmc.sweep(designs, workers=2, **kw)
    times["2 threads (default engine)"] = time.perf_counter() - t
    t = time.perf_counter()
    processes(designs, a.cycle, 2)
    times["2 processes (ProcessPoolExecutor, incl. start)"] = time.perf_counter() - t
    from distributed import Client, LocalCluster

    t = time.perf_counter()
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as c, Client(c) as client:
        t_up = time.perf_counter() - t
        t = time.perf_counter()
        dask = lmc.sweep(designs, client=client, **kw)
        times["Dask LocalCluster, 2 worker processes"] = time.perf_counter() - t
    assert (serial.status == "ok").all() and (threads.dc_j == serial.dc_j).all() and (dask.dc_j == serial.dc_j).all()
    base = times["serial (1 thread)"]
    lines = [
        f"{len(serial)} tasks ({a.designs} designs × {a.cycle} × lmc/mtpa), one sitting, `python scripts/sweep_bench.py`:",
        "",
        "| engine | wall (s) | speed-up |",
        "|---|---:|---:|",
    ]
    lines += [f"| {name} | {s:.2f} | {base / s:.2f}× |" for name, s in times.items()]
    lines += ["", f"Sum of the serial runs' own wall times {serial.task_wall_s.sum():.2f} s; the LocalCluster took {t_up:.2f} s to start (not counted)."]
    table = "\n".join(lines)
    print(table)
    if a.write:
        import results_section  # beside this script

        results_section.write("sweep-speedup", table)


if __name__ == "__main__":
    main()

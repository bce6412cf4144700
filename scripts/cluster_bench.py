#!/usr/bin/env python3
"""Throughput of `lmc.sweep` on a Dask cluster started the way clusters are: `dask scheduler`
and two `dask worker` processes (one thread each) from their command lines on this machine,
a sweep of DESIGNS designs of the paper motor's seeded family × one cycle × lmc through
`Client(address)`. Prints designs per minute, the per-task wall times and each worker's peak
resident memory (its `ru_maxrss`), all from one sitting.

    python scripts/cluster_bench.py [--designs 200] [--cycle us06] [--write]

``--write`` puts the table into docs/results.md (section cluster-throughput).
"""
import argparse
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import lmc


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def peak_rss_mib(dask_worker) -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--designs", type=int, default=200)
    ap.add_argument("--cycle", default="us06")
    ap.add_argument("--write", action="store_true", help="write the table into docs/results.md")
    a = ap.parse_args()
    from distributed import Client

    designs = lmc.design_family(lmc.Motor.paper(), random={"psi_m": (0.09, 0.11), "rs": (0.008, 0.014)}, n=a.designs, seed=7)
    dask = str(Path(sys.executable).parent / "dask")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    tmp = tempfile.mkdtemp(prefix="lmc-cluster-")
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], **quiet)]
    try:
        for k in range(2):
            cmd = [dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", "--local-directory", f"{tmp}/w{k}"]
            procs.append(subprocess.Popen(cmd, **quiet))
        with Client(address, timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            t = time.perf_counter()
            frame = lmc.sweep(designs, cycles=[a.cycle], strategies=["lmc"], client=client, progress=False)
            wall = time.perf_counter() - t
            rss = sorted(client.run(peak_rss_mib).values())
    finally:
        for p in procs:
            p.kill()
            p.wait(timeout=30)
    ok = int((frame["status"] == "ok").sum())
    task = frame["task_wall_s"]
    lines = [
        f"{a.designs} designs (the paper motor's seeded family) × {a.cycle} × lmc on `dask scheduler` + 2 × "
        f"`dask worker --nthreads 1` (this machine, 2 cores), one sitting, `python scripts/cluster_bench.py`:",
        "",
        "| rows ok | wall (s) | designs per minute | task wall median / max (s) | worker peak RSS (MiB) |",
        "|---:|---:|---:|---:|---:|",
        f"| {ok} / {len(frame)} | {wall:.1f} | {60.0 * a.designs / wall:.1f} | {task.median():.2f} / {task.max():.2f} "
        f"| {' / '.join(f'{r:.0f}' for r in rss)} |",
        "",
        "Each task is the heated drive cycle (`thermal=True`, derating on) and the design's S1 and",
        "30 s ratings at its base speed.",
    ]
    table = "\n".join(lines)
    print(table)
    if a.write:
        import results_section  # beside this script

        results_section.write("cluster-throughput", table)


if __name__ == "__main__":
    os.environ.setdefault("DASK_DISTRIBUTED__WORKER__DAEMON", "False")
    main()

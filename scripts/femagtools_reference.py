"""Reference MTPA of the PM270L8 FEA map from femagtools (another open tool on the same data):
writes data/flux-maps/pm270l8/femagtools_mtpa.csv, which crates/lmc-io/tests/femagtools.rs
compares with lmc's flux-map solver.

    python3 -m venv /tmp/fem && /tmp/fem/bin/pip install femagtools
    /tmp/fem/bin/python scripts/femagtools_reference.py

femagtools' PmRelMachinePsidq(m, p, psid, psiq, r1, id, iq) takes the iq-major grid (rows iq,
columns id) and interpolates it with scipy's RectBivariateSpline; its torque is
m·p/2·(psid·iq − psiq·id) with p pole pairs, the same as lmc's (3/2)(poles/2)(ψd·iq − ψq·id).
"""
import csv
import os
import sys

import femagtools
import numpy as np
from femagtools.machine.pm import PmRelMachinePsidq

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "flux-maps", "pm270l8")
rows = list(csv.DictReader(open(os.path.join(here, "pm270l8.csv"))))
ids = sorted({float(r["id_a"]) for r in rows})
iqs = sorted({float(r["iq_a"]) for r in rows})
grid = {(float(r["id_a"]), float(r["iq_a"])): r for r in rows}
psid = [[float(grid[(d, q)]["psi_d_wb"]) for d in ids] for q in iqs]
psiq = [[float(grid[(d, q)]["psi_q_wb"]) for d in ids] for q in iqs]
pm = PmRelMachinePsidq(3, 4, psid, psiq, 0.02, ids, iqs)
out = os.path.join(here, "femagtools_mtpa.csv")
with open(out + ".tmp", "w") as f:
    f.write(f"# MTPA of pm270l8.csv by femagtools {femagtools.__version__} PmRelMachinePsidq.iqd_torque (scripts/femagtools_reference.py)\n")
    f.write("torque_nm,id_a,iq_a,torque_check_nm\n")
    for t in [25, 50, 100, 150, 200, 250]:
        iq, id = pm.iqd_torque(t)
        f.write(f"{t},{float(id)!r},{float(iq)!r},{float(pm.torque_iqd(iq, id))!r}\n")
    # femagtools' i1 is RMS (|i|/sqrt(2)); 200 A peak is the motor file's current limit.
    tmax = pm.torquemax(200.0 / np.sqrt(2))
    iq, id = pm.iqd_torque(tmax)
    f.write(f"{float(tmax)!r},{float(id)!r},{float(iq)!r},{float(pm.torque_iqd(iq, id))!r}\n")
os.replace(out + ".tmp", out)
print(open(out).read(), file=sys.stderr)

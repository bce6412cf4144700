"""Per-point time of the vectorised Python API against a Python loop over the scalar call,
and `Table.lookup_many` on one thread against the native block lookup on the same inputs
(`examples/lookup_native.rs`, built and run from here), measured in one run.
`python benches/python_vectorised.py` (after installing lmc) from the repository.

RAYON_NUM_THREADS=1 is set before lmc is imported, so lookup_many runs on one thread."""
import os
import subprocess
import tempfile
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import numpy as np

import lmc


def per_point(fn, n, repeat=3):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best / n


def main():
    m = lmc.Motor.paper()
    tab = lmc.Table.generate(m)
    rng = np.random.default_rng(1)
    n_loop, n_vec = 2_000, 200_000
    s = rng.uniform(0, 11000, n_vec)
    t = rng.uniform(0, 1, n_vec) * m.max_torques(s)
    v = rng.uniform(160, 240, n_vec)
    rows = []
    loop = per_point(lambda: [m.optimal_current(t[k], s[k], v[k]) for k in range(n_loop)], n_loop)
    vec = per_point(lambda: m.optimal_currents(t, s, v), n_vec)
    rows.append(("optimal_current(s)", loop, vec))
    loop = per_point(lambda: [tab.lookup(t[k], s[k], v[k]) for k in range(n_loop)], n_loop)
    vec = per_point(lambda: tab.lookup_many(t, s, v), n_vec)
    rows.append(("Table.lookup(_many)", loop, vec))
    print(f"{'function':<22} {'loop/pt':>10} {'vector/pt':>10} {'speed-up':>9}")
    for name, a, b in rows:
        print(f"{name:<22} {a * 1e9:>8.0f}ns {b * 1e9:>8.1f}ns {a / b:>8.0f}x")
    native_vs_python(tab, t, s, v)


def native_vs_python(tab, t, s, v, rounds=3):
    """lookup_many (float32 inputs, one thread) against the native block lookup of the same
    table on the same points, alternating, best of each; prints the ratio."""
    t32, s32, v32 = (np.ascontiguousarray(x, dtype=np.float32) for x in (t, s, v))
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    cmd = ["cargo", "run", "--release", "--quiet", "--example", "lookup_native", "--"]
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "inputs.f32")
        np.concatenate([t32, s32, v32]).astype("<f4").tofile(path)
        native, python = [], []
        for _ in range(rounds):
            out = subprocess.run(cmd + [path], cwd=root, check=True, capture_output=True, text=True)
            native.append(float(out.stdout.strip()))
            python.append(per_point(lambda: tab.lookup_many(t32, s32, v32), len(t32), repeat=5) * 1e9)
    a, b = min(python), min(native)
    threads = os.environ.get("RAYON_NUM_THREADS")
    print(f"lookup_many (RAYON_NUM_THREADS={threads}) {a:.1f} ns/pt, native lookup_block {b:.1f} ns/pt: ratio {a / b:.2f}")


if __name__ == "__main__":
    main()

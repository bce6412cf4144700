"""Per-point time of the vectorised Python API against a Python loop over the scalar call,
measured in one run. `python benches/python_vectorised.py` (after installing lmc)."""
import time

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


if __name__ == "__main__":
    main()

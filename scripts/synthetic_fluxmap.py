"""Write a smooth synthetic saturated IPMSM as an lmc flux-map motor (CSV + TOML), for
trying tablegen, Python and the simulator on a machine with a known analytic truth:

    python3 scripts/synthetic_fluxmap.py OUT_DIR [--n 25] [--strong]

Flux from a co-energy (so the map is reciprocal), self- and cross-saturation:
  W' = psi_m*id + Ld/2*id^2 - (a/3)*Ld*id^3/I0 + Lq/2*iq^2 - (b/4)*Lq*iq^4/I0^2 - (k/2)*(Ld/I0)*id*iq^2
  psi_d = dW'/did, psi_q = dW'/diq
with the paper motor's psi_m, Ld, Lq, I0 = 400 A, a = 0.15, b = 0.2, k = 0.3 (the machine of
crates/lmc-core/tests/fluxmap.rs); --strong: a = 0.3, b = 0.25, k = 0.3, the incremental Lq
falling to 25 % at 400 A (the machine of crates/lmc-sim/tests/flux_plant.rs). Iron loss by
eq. 7 on the map's flux (c_fe = 1.5, gamma = 1.6).
Standard library only.
"""
import argparse
import os

PSI_M, LD, LQ, I0, K = 0.074, 375e-6, 835e-6, 400.0, 0.3
A, B = 0.15, 0.2


def flux(id, iq, a=A, b=B):
    psi_d = PSI_M + LD * id - a * LD * id * id / I0 - 0.5 * K * LD / I0 * iq * iq
    psi_q = LQ * iq - b * LQ * iq**3 / I0**2 - K * LD / I0 * id * iq
    return psi_d, psi_q


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=25, help="grid points per axis (default 25)")
    ap.add_argument("--strong", action="store_true", help="strong saturation (a = 0.3, b = 0.25)")
    args = ap.parse_args()
    a, b, name = (0.3, 0.25, "synthetic-strong") if args.strong else (A, B, "synthetic-saturated")
    os.makedirs(args.out, exist_ok=True)
    i_max, n = 400.0, args.n
    rows = ["id_a,iq_a,psi_d_wb,psi_q_wb"]
    for j in range(n):
        iq = -i_max + 2 * i_max * j / (n - 1)
        for i in range(n):
            id = -i_max + i_max * i / (n - 1)
            d, q = flux(id, iq, a, b)
            rows.append(f"{id!r},{iq!r},{d!r},{q!r}")
    with open(os.path.join(args.out, "synthetic.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    with open(os.path.join(args.out, "synthetic.toml"), "w") as f:
        f.write(f'name = "{name}"\nflux_map = "synthetic.csv"\npoles = 6\nrs = 9.5e-3\ni_max = 400.0\nvdc = 240.0\nrpm_max = 11000.0\nc_str = 3e-8\nc_fe = 1.5\ngamma = 1.6\n')
    print(os.path.join(args.out, "synthetic.toml"))


if __name__ == "__main__":
    main()

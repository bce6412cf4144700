//! The loss minimisation at one operating point as a second-order cone program (SOCP),
//! solved by clarabel with **all** inequality constraints, in scaled units, with a
//! rigorous lower bound on the loss from its dual.
//!
//! Variables `x = (id, iq)/Imax`. With `s = sign(T0)`, `u = ψm + (Ld−Lq)·id`, `v = s·iq`:
//!
//! * minimise the loss of eq. 9, `k1·id² + k2·iq² + k3·id + k4`, divided by a nominal
//!   loss `L0` (convex quadratic);
//! * torque `s·T ≥ |T0|`, i.e. `u·v ≥ c0 = |T0|/(3p/4)` with `u, v ≥ 0` — a rotated cone,
//!   written as the second-order cone `‖(2√c̃, ũ − ṽ)‖ ≤ ũ + ṽ` of `ũ = u/Ψ`, `ṽ = v/Imax`,
//!   `c̃ = c0/(Ψ·Imax)`, `Ψ = ψm + |Ld − Lq|·Imax`. The relaxation is tight: the loss grows
//!   with torque, so the optimum makes exactly `T0`;
//! * current `‖(id, iq)‖/Imax ≤ 1` (eq. 14);
//! * the drive objective's inverter term `a·|i| + b·|i|²` ([`lmc_core::inverter`]): `b` joins
//!   `k1` and `k2`, and `a·|i|` is `a·Imax·t` with the epigraph variable `t ≥ ‖x‖` (a fourth
//!   cone) — still convex (zero for the motor objective);
//! * voltage `‖(vd, vq)‖/Vmax ≤ 1` with `vd = rs'·id − ω·Lq·iq`, `vq = rs'·iq + ω·(Ld·id + ψm)`
//!   (eq. 13; `rs' = 0` for the paper's model, `rs` with the ohmic drop) — affine in `x`.
//!
//! **Scaling.** Currents in units of `Imax`, voltages of `Vmax = Vdc/√3`, fluxes of `Ψ`
//! and loss of `L0` make every entry of the problem O(1), so clarabel's absolute and
//! relative tolerances mean the same for a 48 V scooter motor and an 800 V traction motor.
//!
//! **Lower bound.** For any `z` in the (self-dual) second-order cones, weak duality gives
//! `min loss ≥ g(z) = k4/L0 − bᵀz − ½(q + Aᵀz)ᵀP⁻¹(q + Aᵀz)` over `(id, iq)` (`P` is diagonal
//! and positive there because `rs > 0`), provided the coefficient of `t`, which has no
//! quadratic term, vanishes: `q_t + (Aᵀz)_t = a' − z_t = 0`. [`solve_problem`] projects
//! clarabel's `z` onto the cones, sets the fourth cone's first component to `a'` (scaling its
//! rest into the cone), and evaluates `g` itself, so the bound holds whatever clarabel's
//! status or accuracy: an inaccurate solve gives a weaker bound, never a wrong one.
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use lmc_core::{MachineModel, Motor, VoltageModel};

/// How clarabel ended (its `SolverStatus`, or a setup failure).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to the reduced tolerances.
    AlmostSolved,
    /// Certificate of primal infeasibility.
    PrimalInfeasible,
    /// Nearly a certificate of primal infeasibility.
    AlmostPrimalInfeasible,
    /// Certificate of dual infeasibility.
    DualInfeasible,
    /// Iteration limit reached.
    MaxIterations,
    /// Time limit reached.
    MaxTime,
    /// Numerical error in the interior-point method.
    NumericalError,
    /// Steps became too short.
    InsufficientProgress,
    /// Any other status of a future clarabel.
    Other,
    /// clarabel refused the problem data.
    SetupError,
}

impl Status {
    /// The name written to `crosscheck.csv` (clarabel's spelling).
    pub const fn name(self) -> &'static str {
        match self {
            Status::Solved => "Solved",
            Status::AlmostSolved => "AlmostSolved",
            Status::PrimalInfeasible => "PrimalInfeasible",
            Status::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
            Status::DualInfeasible => "DualInfeasible",
            Status::MaxIterations => "MaxIterations",
            Status::MaxTime => "MaxTime",
            Status::NumericalError => "NumericalError",
            Status::InsufficientProgress => "InsufficientProgress",
            Status::Other => "Other",
            Status::SetupError => "SetupError",
        }
    }

    /// Whether clarabel claims a solution.
    pub const fn solved(self) -> bool {
        matches!(self, Status::Solved | Status::AlmostSolved)
    }

    fn of(s: SolverStatus) -> Status {
        match s {
            SolverStatus::Solved => Status::Solved,
            SolverStatus::AlmostSolved => Status::AlmostSolved,
            SolverStatus::PrimalInfeasible => Status::PrimalInfeasible,
            SolverStatus::AlmostPrimalInfeasible => Status::AlmostPrimalInfeasible,
            SolverStatus::DualInfeasible => Status::DualInfeasible,
            SolverStatus::MaxIterations => Status::MaxIterations,
            SolverStatus::MaxTime => Status::MaxTime,
            SolverStatus::NumericalError => Status::NumericalError,
            SolverStatus::InsufficientProgress => Status::InsufficientProgress,
            _ => Status::Other,
        }
    }
}

/// The clarabel settings of one attempt. Tried in this order by the certificate
/// ([`crate::certificate`]); each later one only where the earlier left the point
/// uncertified.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attempt {
    /// Gap and feasibility tolerances 1e-10 on the O(1) scaled problem (the loss is
    /// wanted to 1e-6 of itself, and `L0` is the loss), 100 iterations, clarabel's
    /// equilibration on.
    Tight,
    /// Equilibration off (the problem is already scaled; clarabel's own rescaling can
    /// misjudge the nearly degenerate cones at the envelope), iterative refinement
    /// tightened, 400 iterations.
    Unequilibrated,
    /// The limits and the torque relaxed by a small fraction (chosen by the certificate so
    /// that the table point is inside: a point on the envelope, where the feasible set is a
    /// single point, otherwise sits on a knife's edge) with the `Unequilibrated` settings.
    Relaxed,
}

impl Attempt {
    /// Every attempt, in the order tried.
    pub const ALL: [Attempt; 3] = [Attempt::Tight, Attempt::Unequilibrated, Attempt::Relaxed];

    fn settings(self) -> DefaultSettings<f64> {
        let mut b = DefaultSettingsBuilder::default();
        b.verbose(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .max_iter(100);
        if self != Attempt::Tight {
            b.equilibrate_enable(false)
                .iterative_refinement_reltol(1e-14)
                .iterative_refinement_abstol(1e-14)
                .max_iter(400);
        }
        b.build().expect("static clarabel settings are valid")
    }
}

/// One operating point's SOCP in scaled units (see the module docs).
#[derive(Clone, Debug)]
pub struct Problem {
    /// `diag(P)` of the scaled objective `½xᵀPx + qᵀx + c`, `x = (x_d, x_q, t)`.
    p_diag: [f64; 3],
    /// `q` of the scaled objective.
    q: [f64; 3],
    /// The constant `c = k4/L0`.
    constant: f64,
    /// Rows of `A` (12 × 3), cone by cone: torque, current, voltage, inverter epigraph.
    a: [[f64; 3]; 12],
    /// `b` (12).
    b: [f64; 12],
    /// The DC link (V) of the problem (the inverter's switching loss is taken at it).
    pub vdc: f64,
    /// Current scale `Imax` (A).
    pub current_a: f64,
    /// Loss scale `L0` (W).
    pub loss_w: f64,
}

impl Problem {
    /// The SOCP of `torque_nm` at `speed_rpm` and `vdc`, with the limits and the torque
    /// relaxed by the fraction `relaxation` (0 for the exact problem) and the loss in units
    /// of `loss_scale_w` (> 0).
    pub fn new(
        motor: &Motor,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
        relaxation: f64,
        loss_scale_w: f64,
    ) -> Problem {
        let p = motor.params();
        let m = motor.machine();
        let omega = motor.omega(speed_rpm);
        let (k, a_inv) = lmc_core::constant::interior::objective_coefficients(motor, omega, vdc);
        let (ia, l0) = (p.drive.i_max, loss_scale_w);
        let vmax = motor.vmax(vdc);
        let s = if torque_nm < 0.0 { -1.0 } else { 1.0 };
        let dl = m.saliency();
        let psi = m.psi_m + dl.abs() * ia;
        let c0 = (torque_nm.abs() * (1.0 - relaxation)).max(0.0) / m.torque_const;
        let rs = if p.drive.voltage_model == VoltageModel::WithOhmicDrop {
            p.drive.rs
        } else {
            0.0
        };
        let (du, dv) = (dl * ia / psi, ia / vmax);
        Problem {
            p_diag: [2.0 * k.k1 * ia * ia / l0, 2.0 * k.k2 * ia * ia / l0, 0.0],
            q: [k.k3 * ia / l0, 0.0, a_inv * ia / l0],
            constant: k.k4 / l0,
            a: [
                // torque: (ũ + ṽ, 2√c̃, ũ − ṽ)
                [-du, -s, 0.0],
                [0.0, 0.0, 0.0],
                [-du, s, 0.0],
                // current: (1, x_d, x_q)
                [0.0, 0.0, 0.0],
                [-1.0, 0.0, 0.0],
                [0.0, -1.0, 0.0],
                // voltage: (1, vd/Vmax, vq/Vmax)
                [0.0, 0.0, 0.0],
                [-rs * dv, omega * m.lq * dv, 0.0],
                [-omega * m.ld * dv, -rs * dv, 0.0],
                // inverter epigraph: (t, x_d, x_q)
                [0.0, 0.0, -1.0],
                [-1.0, 0.0, 0.0],
                [0.0, -1.0, 0.0],
            ],
            b: [
                m.psi_m / psi,
                2.0 * (c0 / (psi * ia)).sqrt(),
                m.psi_m / psi,
                1.0 + relaxation,
                0.0,
                0.0,
                1.0 + relaxation,
                0.0,
                omega * m.psi_m / vmax,
                0.0,
                0.0,
                0.0,
            ],
            vdc,
            current_a: ia,
            loss_w: l0,
        }
    }

    /// The weak-duality lower bound `g(z)` on the scaled loss for `z` projected onto the
    /// cones (see the module docs).
    pub fn dual_bound(&self, z: &[f64]) -> f64 {
        let mut zp = [0.0; 12];
        for c in 0..4 {
            let (mut t, mut w) = project_soc(z[3 * c], [z[3 * c + 1], z[3 * c + 2]]);
            if c == 3 {
                // The epigraph variable t has no quadratic term: its coefficient in the
                // Lagrangian, q_t − z_t, must vanish.
                let a = self.q[2];
                let n = w[0].hypot(w[1]);
                let scale = if n > a { a / n } else { 1.0 };
                (t, w) = (a, [w[0] * scale, w[1] * scale]);
            }
            zp[3 * c] = t;
            zp[3 * c + 1] = w[0];
            zp[3 * c + 2] = w[1];
        }
        let mut g = self.constant;
        let mut r = self.q;
        for (row, (arow, zi)) in self.a.iter().zip(zp).enumerate() {
            g -= self.b[row] * zi;
            for (rj, aj) in r.iter_mut().zip(arow) {
                *rj += aj * zi;
            }
        }
        g - 0.5 * (r[0] * r[0] / self.p_diag[0] + r[1] * r[1] / self.p_diag[1])
    }

    fn matrices(&self) -> (CscMatrix<f64>, CscMatrix<f64>) {
        let [pd, pq, pt] = self.p_diag;
        let p = CscMatrix::from(&[[pd, 0.0, 0.0], [0.0, pq, 0.0], [0.0, 0.0, pt]]);
        (p, CscMatrix::from(&self.a))
    }
}

/// Euclidean projection of `(t, w)` onto the second-order cone `‖w‖ ≤ t`.
fn project_soc(t: f64, w: [f64; 2]) -> (f64, [f64; 2]) {
    let n = w[0].hypot(w[1]);
    if !(t.is_finite() && n.is_finite()) {
        return (0.0, [0.0, 0.0]);
    }
    if n <= t {
        (t, w)
    } else if n <= -t {
        (0.0, [0.0, 0.0])
    } else {
        let a = 0.5 * (t + n);
        (a, [a * w[0] / n, a * w[1] / n])
    }
}

/// One clarabel solve of a [`Problem`], in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KktSolution {
    /// clarabel's d current (A); NaN after a setup error.
    pub id_a: f64,
    /// clarabel's q current (A).
    pub iq_a: f64,
    /// The objective at clarabel's point (W): the motor's loss, plus the inverter's for the
    /// drive objective.
    pub loss_w: f64,
    /// The rigorous lower bound on the loss (W) from the projected dual (`-∞` if none).
    pub lower_bound_w: f64,
    /// KKT multiplier of the current limit (first dual component of its cone).
    pub mu_current: f64,
    /// KKT multiplier of the voltage limit.
    pub mu_voltage: f64,
    /// Whether the current limit is active at clarabel's point (slack ≤ 1e-6).
    pub current_active: bool,
    /// Whether the voltage limit is active at clarabel's point.
    pub voltage_active: bool,
    /// clarabel's status.
    pub status: Status,
    /// Interior-point iterations taken.
    pub iterations: u32,
}

impl KktSolution {
    fn setup_error() -> KktSolution {
        KktSolution {
            id_a: f64::NAN,
            iq_a: f64::NAN,
            loss_w: f64::NAN,
            lower_bound_w: f64::NEG_INFINITY,
            mu_current: f64::NAN,
            mu_voltage: f64::NAN,
            current_active: false,
            voltage_active: false,
            status: Status::SetupError,
            iterations: 0,
        }
    }
}

/// Solve `problem` (of `motor` at `speed_rpm`) with the settings of `attempt`.
pub fn solve_problem(
    motor: &Motor,
    speed_rpm: f64,
    problem: &Problem,
    attempt: Attempt,
) -> KktSolution {
    let (pmat, amat) = problem.matrices();
    let cones = [
        SupportedConeT::SecondOrderConeT(3),
        SupportedConeT::SecondOrderConeT(3),
        SupportedConeT::SecondOrderConeT(3),
        SupportedConeT::SecondOrderConeT(3),
    ];
    let Ok(mut solver) = DefaultSolver::new(
        &pmat,
        &problem.q,
        &amat,
        &problem.b,
        &cones,
        attempt.settings(),
    ) else {
        return KktSolution::setup_error();
    };
    solver.solve();
    let sol = &solver.solution;
    let (x, z, sl) = (&sol.x, &sol.z, &sol.s);
    let (id, iq) = (x[0] * problem.current_a, x[1] * problem.current_a);
    let active = |o: usize| sl[o] - sl[o + 1].hypot(sl[o + 2]) <= 1e-6;
    let bound = problem.dual_bound(z) * problem.loss_w;
    KktSolution {
        id_a: id,
        iq_a: iq,
        loss_w: motor.objective_w(id, iq, motor.omega(speed_rpm), problem.vdc),
        lower_bound_w: if bound.is_nan() {
            f64::NEG_INFINITY
        } else {
            bound
        },
        mu_current: z[3],
        mu_voltage: z[6],
        current_active: active(3),
        voltage_active: active(6),
        status: Status::of(sol.status),
        iterations: sol.iterations,
    }
}

/// Solve the loss minimisation for `torque_nm` at `speed_rpm` and `vdc` once, with
/// [`Attempt::Tight`] and the loss scale `loss_scale_w` (for instance the loss of the
/// point to be checked; see [`crate::certificate::loss_scale_w`]).
pub fn solve(
    motor: &Motor,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    loss_scale_w: f64,
) -> KktSolution {
    let problem = Problem::new(motor, torque_nm, speed_rpm, vdc, 0.0, loss_scale_w);
    solve_problem(motor, speed_rpm, &problem, Attempt::Tight)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lmc_core::MachineModel;

    #[test]
    fn projection_lands_in_the_cone_and_keeps_cone_points() {
        assert_eq!(project_soc(2.0, [1.0, 1.0]), (2.0, [1.0, 1.0]));
        assert_eq!(project_soc(-3.0, [1.0, 1.0]), (0.0, [0.0, 0.0]));
        let (t, w) = project_soc(0.0, [3.0, 4.0]);
        assert!((t - 2.5).abs() < 1e-15 && (w[0].hypot(w[1]) - t).abs() < 1e-15);
        assert_eq!(project_soc(f64::NAN, [0.0, 0.0]), (0.0, [0.0, 0.0]));
    }

    #[test]
    fn any_dual_point_bounds_the_optimum_from_below() {
        // Weak duality: g(z) ≤ the loss of any feasible point, for arbitrary z.
        let motor = Motor::paper();
        let (t, n) = (100.0, 3000.0);
        let op = motor.optimal_current(t, n, 240.0).unwrap();
        let best = motor.objective_w(op.id_a, op.iq_a, motor.omega(n), 240.0);
        let pr = Problem::new(&motor, t, n, 240.0, 0.0, best);
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..1000 {
            let z: Vec<f64> = (0..12).map(|_| rnd()).collect();
            assert!(pr.dual_bound(&z) * pr.loss_w <= best * (1.0 + 1e-12));
        }
        // And clarabel's dual makes the bound tight.
        let sol = solve_problem(&motor, n, &pr, Attempt::Tight);
        let gap = (best - sol.lower_bound_w) / best;
        assert!((0.0..1e-8).contains(&gap), "gap {gap:e}");
    }
}

//! The cross-check the paper's Kuhn–Tucker remark asks for: each operating point solved
//! again as a convex program with **all** inequality constraints, by clarabel.
//!
//! Variables `x = (id, iq)`. With `s = sign(T0)`, `u = ψm + (Ld−Lq)·id`, `v = s·iq`:
//!
//! * minimise the loss of eq. 9, `k1·id² + k2·iq² + k3·id + k4` (convex quadratic);
//! * torque `s·T ≥ |T0|`, i.e. `u·v ≥ |T0|/(3p/4)` with `u, v ≥ 0` — a rotated cone,
//!   written as the second-order cone `‖(2√(|T0|/(3p/4)), u − v)‖ ≤ u + v`. The relaxation is
//!   tight: the loss grows with torque, so the optimum makes exactly `T0`;
//! * current `‖(id, iq)‖ ≤ Imax` (eq. 14);
//! * voltage `‖(vd, vq)‖ ≤ Vdc/√3` with `vd = rs'·id − ω·Lq·iq`, `vq = rs'·iq + ω·(Ld·id + ψm)`
//!   (eq. 13; `rs' = 0` for the paper's model, `rs` with the ohmic drop) — affine in `x`,
//!   so a second-order cone as well.
//!
//! This is an SOCP; clarabel finds its global optimum, independently of the quartic.
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use lmc_core::{Motor, OperatingPoint, VoltageModel};

/// Agreement the cross-check demands between the quartic method and clarabel: currents
/// within this many amperes …
pub const TOLERANCE_A: f64 = 0.05;
/// … and losses within this fraction (of the loss, plus [`TOLERANCE_LOSS_FLOOR_W`]).
pub const TOLERANCE_LOSS: f64 = 1e-4;
/// Absolute loss tolerance (W) for points of (near) zero loss, e.g. standstill at zero
/// torque.
pub const TOLERANCE_LOSS_FLOOR_W: f64 = 1e-6;

/// One clarabel solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KktSolution {
    /// d current (A).
    pub id_a: f64,
    /// q current (A).
    pub iq_a: f64,
    /// Loss at the solution (W).
    pub loss_w: f64,
    /// KKT multiplier of the current limit (first dual component of its cone).
    pub mu_current: f64,
    /// KKT multiplier of the voltage limit.
    pub mu_voltage: f64,
    /// Whether clarabel reports the current limit active (slack ≤ 1e-6 relative).
    pub current_active: bool,
    /// Whether clarabel reports the voltage limit active.
    pub voltage_active: bool,
    /// clarabel's status (`Solved`, `AlmostSolved`, …).
    pub status: &'static str,
    /// Whether the status is a solution.
    pub solved: bool,
}

fn status_name(s: SolverStatus) -> (&'static str, bool) {
    match s {
        SolverStatus::Solved => ("Solved", true),
        SolverStatus::AlmostSolved => ("AlmostSolved", true),
        SolverStatus::PrimalInfeasible => ("PrimalInfeasible", false),
        SolverStatus::AlmostPrimalInfeasible => ("AlmostPrimalInfeasible", false),
        SolverStatus::DualInfeasible => ("DualInfeasible", false),
        SolverStatus::MaxIterations => ("MaxIterations", false),
        SolverStatus::MaxTime => ("MaxTime", false),
        SolverStatus::NumericalError => ("NumericalError", false),
        SolverStatus::InsufficientProgress => ("InsufficientProgress", false),
        _ => ("Other", false),
    }
}

/// Solve the loss minimisation for `torque_nm` at `speed_rpm` and `vdc` as an SOCP.
pub fn solve(motor: &Motor, torque_nm: f64, speed_rpm: f64, vdc: f64) -> KktSolution {
    let p = motor.params();
    let m = motor.machine();
    let omega = motor.omega(speed_rpm);
    let k = motor.loss_coefficients(omega);
    let vmax = motor.vmax(vdc);
    let s = if torque_nm < 0.0 { -1.0 } else { 1.0 };
    let dl = m.saliency();
    let c0 = torque_nm.abs() / m.torque_const;
    let rs = if p.voltage_model == VoltageModel::WithOhmicDrop {
        p.rs
    } else {
        0.0
    };

    let pmat = CscMatrix::from(&[[2.0 * k.k1, 0.0], [0.0, 2.0 * k.k2]]);
    let q = vec![k.k3, 0.0];
    // Rows of A and b with s = b − A·x in the cones.
    let a = CscMatrix::from(&[
        // torque: (u + v, 2√c0, u − v)
        [-dl, -s],
        [0.0, 0.0],
        [-dl, s],
        // current: (Imax, id, iq)
        [0.0, 0.0],
        [-1.0, 0.0],
        [0.0, -1.0],
        // voltage: (Vmax, vd, vq)
        [0.0, 0.0],
        [-rs, omega * m.lq],
        [-omega * m.ld, -rs],
    ]);
    let b = vec![
        m.psi_m,
        2.0 * c0.sqrt(),
        m.psi_m,
        p.i_max,
        0.0,
        0.0,
        vmax,
        0.0,
        omega * m.psi_m,
    ];
    let cones = [
        SupportedConeT::SecondOrderConeT(3),
        SupportedConeT::SecondOrderConeT(3),
        SupportedConeT::SecondOrderConeT(3),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(200)
        .build()
        .expect("static clarabel settings are valid");
    let failed = |status| KktSolution {
        id_a: f64::NAN,
        iq_a: f64::NAN,
        loss_w: f64::NAN,
        mu_current: f64::NAN,
        mu_voltage: f64::NAN,
        current_active: false,
        voltage_active: false,
        status,
        solved: false,
    };
    let Ok(mut solver) = DefaultSolver::new(&pmat, &q, &a, &b, &cones, settings) else {
        return failed("SetupError");
    };
    solver.solve();
    let (status, solved) = status_name(solver.solution.status);
    if !solved {
        return failed(status);
    }
    let x = &solver.solution.x;
    let z = &solver.solution.z;
    let sl = &solver.solution.s;
    let (id, iq) = (x[0], x[1]);
    let active = |o: usize| {
        let slack = sl[o] - (sl[o + 1].powi(2) + sl[o + 2].powi(2)).sqrt();
        slack <= 1e-6 * sl[o].abs().max(1e-12)
    };
    KktSolution {
        id_a: id,
        iq_a: iq,
        loss_w: motor.loss(id, iq, omega).total_w,
        mu_current: z[3],
        mu_voltage: z[6],
        current_active: active(3),
        voltage_active: active(6),
        status,
        solved,
    }
}

/// A point of the cross-check.
#[derive(Clone, Copy, Debug)]
pub struct CrossRow {
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Torque (N·m).
    pub torque_nm: f64,
    /// The quartic method's point.
    pub op: OperatingPoint,
    /// clarabel's.
    pub kkt: KktSolution,
}

impl CrossRow {
    /// `max(|Δid|, |Δiq|)` (A).
    pub fn current_diff_a(&self) -> f64 {
        (self.op.id_a - self.kkt.id_a)
            .abs()
            .max((self.op.iq_a - self.kkt.iq_a).abs())
    }

    /// `(loss_quartic − loss_kkt)/loss_kkt`: > 0 where clarabel found less loss.
    pub fn loss_diff_rel(&self) -> f64 {
        (self.op.loss.total_w - self.kkt.loss_w) / self.kkt.loss_w.max(1e-12)
    }

    /// Whether this point agrees within [`TOLERANCE_A`] and [`TOLERANCE_LOSS`].
    pub fn agrees(&self) -> bool {
        let loss_ok = (self.op.loss.total_w - self.kkt.loss_w).abs()
            <= TOLERANCE_LOSS * self.kkt.loss_w.abs() + TOLERANCE_LOSS_FLOOR_W;
        self.kkt.solved && self.current_diff_a() <= TOLERANCE_A && loss_ok
    }
}

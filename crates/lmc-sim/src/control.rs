//! The controller of the paper's Fig. 4: a torque command turned into current references by
//! a strategy, and PI current controllers with decoupling and back-EMF compensation.
use lmc_core::{Flags, Motor, MotorParams, TableLayout};
use lmc_io::owned::OwnedTable;
use nalgebra::Vector2;

lmc_core::vocabulary! {
    /// How torque commands become current references.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum StrategyKind("strategy") {
        /// The lmc table (the motor's losses) with the run-time Vdc correction — the firmware path.
        Lmc = "lmc",
        /// MTPA with exact field weakening: the same table machinery for a copper-only loss,
        /// i.e. least current, moved onto the voltage limit when needed (the industrial baseline).
        Mtpa = "mtpa",
        /// The exact solver (f64) at every torque refresh.
        Exact = "exact",
    }
}

/// Fraction of the DC-link voltage kept free for current-control dynamics: references are
/// computed for `(1 − VOLTAGE_HEADROOM)·Vdc` (an optimum exactly on the voltage limit leaves
/// the PI controllers no voltage to act with, and they saturate).
pub const VOLTAGE_HEADROOM: f64 = 0.05;

/// A reference strategy, ready to run.
#[derive(Debug)]
pub struct Strategy {
    kind: StrategyKind,
    motor: Motor,
    table: Option<OwnedTable>,
}

/// Current references from a strategy.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct References {
    /// d current (A).
    pub id_a: f64,
    /// q current (A).
    pub iq_a: f64,
    /// The torque these references make (N·m).
    pub torque_nm: f64,
    /// Per-tick flags (lmc/mtpa) or DERATED/UNREACHABLE (exact).
    pub flags: Flags,
}

impl Strategy {
    /// Build `kind` for `motor` (tables are made at the motor's `vdc`, the largest DC-link
    /// voltage, and corrected on line).
    pub fn new(kind: StrategyKind, motor: &Motor) -> Result<Self, lmc_core::TableError> {
        let table = match kind {
            StrategyKind::Lmc => Some(OwnedTable::generate(motor, TableLayout::DEFAULT)?),
            StrategyKind::Mtpa => {
                let copper_only = Motor::new(MotorParams {
                    c_fe: 0.0,
                    c_str: 0.0,
                    ..*motor.params()
                })
                .expect("same motor without iron/stray loss is valid");
                Some(OwnedTable::generate(&copper_only, TableLayout::DEFAULT)?)
            }
            StrategyKind::Exact => None,
        };
        Ok(Strategy {
            kind,
            motor: *motor,
            table,
        })
    }

    /// Which strategy.
    pub fn kind(&self) -> StrategyKind {
        self.kind
    }

    /// References for `torque_nm` at `speed_rpm` and the measured `vdc`, leaving
    /// [`VOLTAGE_HEADROOM`] of the voltage for the current controllers' dynamics.
    pub fn references(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> References {
        let vdc = vdc * (1.0 - VOLTAGE_HEADROOM);
        match &self.table {
            Some(t) => {
                let c = t
                    .table()
                    .lookup(torque_nm as f32, speed_rpm as f32, vdc as f32);
                References {
                    id_a: f64::from(c.id_a),
                    iq_a: f64::from(c.iq_a),
                    torque_nm: f64::from(c.torque_nm),
                    flags: c.flags,
                }
            }
            None => {
                let p = self.motor.params();
                let speed = speed_rpm.clamp(-p.rpm_max, p.rpm_max);
                let t = if torque_nm.is_finite() {
                    torque_nm
                } else {
                    0.0
                };
                match self.motor.optimal_current(t, speed, vdc.max(1e-3)) {
                    Ok(op) => References {
                        id_a: op.id_a,
                        iq_a: op.iq_a,
                        torque_nm: op.torque_nm,
                        flags: if op.derated {
                            Flags::DERATED
                        } else {
                            Flags::empty()
                        },
                    },
                    Err(_) => References {
                        id_a: (-p.psi_m / p.ld).max(-p.i_max),
                        iq_a: 0.0,
                        torque_nm: 0.0,
                        flags: Flags::UNREACHABLE | Flags::DERATED,
                    },
                }
            }
        }
    }
}

/// PI current controllers (d and q) with decoupling and back-EMF feed-forward, designed
/// by pole-zero cancellation for a closed-loop bandwidth `bandwidth_hz`:
/// `Kp = L·ωc`, `Ki = rs·ωc`. Conditional integration stops the integrators while the
/// inverter saturates (anti-windup).
#[derive(Clone, Debug)]
pub struct CurrentController {
    motor: Motor,
    kp: Vector2<f64>,
    ki: Vector2<f64>,
    integral: Vector2<f64>,
    step_s: f64,
}

impl CurrentController {
    /// Controller for `motor` sampled every `step_s` s with bandwidth `bandwidth_hz`.
    pub fn new(motor: &Motor, step_s: f64, bandwidth_hz: f64) -> Self {
        let p = motor.params();
        let wc = 2.0 * std::f64::consts::PI * bandwidth_hz;
        CurrentController {
            motor: *motor,
            kp: Vector2::new(p.ld * wc, p.lq * wc),
            ki: Vector2::new(p.rs * wc, p.rs * wc),
            integral: Vector2::zeros(),
            step_s,
        }
    }

    /// Voltage request (V) for references `i_ref` given measured currents `i` at electrical
    /// speed `omega`. `saturated` tells whether the previous request was limited.
    pub fn update(
        &mut self,
        i_ref: Vector2<f64>,
        i: Vector2<f64>,
        omega: f64,
        saturated: bool,
    ) -> Vector2<f64> {
        let p = self.motor.params();
        let e = i_ref - i;
        if !saturated {
            self.integral += self.ki.component_mul(&e) * self.step_s;
        }
        let ff = Vector2::new(-omega * p.lq * i.y, omega * (p.ld * i.x + p.psi_m));
        self.kp.component_mul(&e) + self.integral + ff
    }
}

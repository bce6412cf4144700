//! The controller of the paper's Fig. 4: a torque command turned into current references by
//! a strategy, and PI current controllers with decoupling and back-EMF compensation.
use lmc_core::AtTemperature as _;
use lmc_core::Flags;
use lmc_core::MachineModel;
use lmc_core::drive::Objective;
use lmc_io::AnyMotor;
use lmc_io::PerTickTable as _;
use lmc_io::owned::{OwnedAnyTable, OwnedTables};
use nalgebra::{Matrix2, Vector2};

use crate::Error;

lmc_core::vocabulary! {
    /// How torque commands become current references.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum StrategyKind("strategy") {
        /// The lmc table of the motor's own objective (its `objective`: the motor's loss by
        /// default) with the run-time Vdc correction — the firmware path (the ellipse table of
        /// a constant-parameter motor, the flux table of a map).
        Lmc = "lmc",
        /// The lmc table minimizing the motor's loss alone (the paper's objective).
        LmcMotor = "lmc-motor",
        /// The lmc table minimizing motor + inverter loss (what the DC link pays).
        LmcDrive = "lmc-drive",
        /// MTPA with exact field weakening: the same table machinery for a copper-only loss,
        /// i.e. least current, moved onto the voltage limit when needed (the industrial baseline).
        Mtpa = "mtpa",
        /// The exact solver (f64, the motor's kind) at every torque refresh.
        Exact = "exact",
    }
}

/// Where a strategy's references come from.
#[derive(Debug)]
enum Source {
    /// The motor's per-tick tables (one table, or a set over magnet temperature) and the
    /// working table looked up, blended at `at_c` (a set's; a single table's is itself).
    Tables {
        tables: Box<OwnedTables>,
        working: Option<Box<OwnedAnyTable>>,
        at_c: f64,
        /// The winding temperature the working table was blended at (a set with a winding
        /// axis; NaN: none given yet).
        at_winding_c: f64,
    },
    /// The exact solver of the motor (its base, and at the estimated temperature).
    Exact(Box<(AnyMotor, AnyMotor)>),
}

/// The estimated magnet temperature moves the working table when it has moved this much (°C).
pub const REBLEND_C: f64 = 0.25;

/// A reference strategy, ready to run.
#[derive(Debug)]
pub struct Strategy {
    kind: StrategyKind,
    source: Source,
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
    ///
    /// `scheduled_c`: magnet temperatures (°C) of a table set the lookups blend at the
    /// controller's magnet-temperature estimate ([`Strategy::set_magnet_temp`]); `None`: one
    /// table at the motor's reference temperature (the exact strategy solves at the estimate).
    pub fn new(
        kind: StrategyKind,
        motor: &AnyMotor,
        scheduled_c: Option<&[f64]>,
    ) -> Result<Self, Error> {
        Self::new_over(kind, motor, scheduled_c, &[])
    }

    /// [`Self::new`] with a winding axis too: `winding_c` (°C; empty: none) are the winding
    /// temperatures of the table set ([`OwnedTables::generate_over`]), blended at the
    /// controller's winding estimate ([`Strategy::set_temperatures`]).
    pub fn new_over(
        kind: StrategyKind,
        motor: &AnyMotor,
        scheduled_c: Option<&[f64]>,
        winding_c: &[f64],
    ) -> Result<Self, Error> {
        let table_of = |m: &AnyMotor| -> Result<Source, Error> {
            let tables = OwnedTables::generate_over(m, None, None, scheduled_c, winding_c)?;
            Ok(Source::Tables {
                tables: Box::new(tables),
                working: None,
                at_c: m.reference_magnet_temp_c(),
                at_winding_c: f64::NAN,
            })
        };
        let source = match kind {
            StrategyKind::Lmc => table_of(motor)?,
            StrategyKind::LmcMotor => table_of(&motor.with_objective(Objective::Motor)?)?,
            StrategyKind::LmcDrive => table_of(&motor.with_objective(Objective::Drive)?)?,
            StrategyKind::Mtpa => table_of(&motor.copper_only()?)?,
            StrategyKind::Exact => Source::Exact(Box::new((motor.clone(), motor.clone()))),
        };
        Ok(Strategy { kind, source })
    }

    /// The controller's magnet-temperature estimate (°C): a table set's working table is
    /// blended again when it moved by [`REBLEND_C`]; the exact strategy's motor follows it.
    pub fn set_magnet_temp(&mut self, magnet_c: f64) -> Result<(), Error> {
        self.set_temperatures(magnet_c, None)
    }

    /// [`Self::set_magnet_temp`] with the controller's winding-temperature estimate (°C) too:
    /// a set with a winding axis blends at both, the exact strategy's motor takes both
    /// (`None`: the winding at the motor's reference, as [`Self::set_magnet_temp`]).
    pub fn set_temperatures(&mut self, magnet_c: f64, winding_c: Option<f64>) -> Result<(), Error> {
        match &mut self.source {
            Source::Tables {
                tables,
                working,
                at_c,
                at_winding_c,
            } if tables.is_set() => {
                let w = winding_c.filter(|_| tables.winding_temps_c().is_some());
                let winding_moved = w.is_some_and(|w| {
                    at_winding_c.is_nan() || (w - *at_winding_c).abs() >= REBLEND_C
                });
                if (magnet_c - *at_c).abs() >= REBLEND_C || winding_moved {
                    let (t, _) = tables
                        .blend_at_temperatures(magnet_c as f32, w.map(|w| w as f32))
                        .map_err(lmc_io::Error::Image)?;
                    *working = Some(Box::new(t));
                    (*at_c, *at_winding_c) = (magnet_c, w.unwrap_or(f64::NAN));
                }
            }
            Source::Exact(motors) => {
                let (lo, hi) = motors.0.magnet_range_c();
                motors.1 = motors
                    .0
                    .at_temperatures(Some(magnet_c.clamp(lo, hi)), winding_c)?
                    .into_owned();
            }
            _ => {}
        }
        Ok(())
    }

    /// Which strategy.
    pub fn kind(&self) -> StrategyKind {
        self.kind
    }

    /// The largest torque (N·m) the references make at `speed_rpm` and `vdc`: the envelope as
    /// the controller knows it (its table's, corrected for the DC link; the exact solver's).
    pub fn envelope_nm(&self, speed_rpm: f64, vdc: f64) -> f64 {
        /// A request beyond any envelope (finite: the lookup derates it to the envelope).
        const BEYOND_NM: f64 = 1e9;
        self.references(BEYOND_NM, speed_rpm, vdc).torque_nm.abs()
    }

    /// References for `torque_nm` at `speed_rpm` for the measured DC-link voltage `vdc` (the
    /// table keeps the motor's voltage reserve).
    pub fn references(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> References {
        let (t, n, v) = (torque_nm as f32, speed_rpm as f32, vdc as f32);
        let c = match &self.source {
            Source::Tables {
                tables, working, ..
            } => working.as_deref().unwrap_or(tables.table()).lookup(t, n, v),
            Source::Exact(motors) => return exact(&motors.1, torque_nm, speed_rpm, vdc),
        };
        References {
            id_a: f64::from(c.id_a),
            iq_a: f64::from(c.iq_a),
            torque_nm: f64::from(c.torque_nm),
            flags: c.flags,
        }
    }
}

/// The exact solver's references; on an input it rejects, zero torque at the current that
/// cancels the magnet's flux as far as the current limit allows, flagged.
fn exact(m: &AnyMotor, torque_nm: f64, speed_rpm: f64, vdc: f64) -> References {
    let speed = speed_rpm.clamp(-m.drive().rpm_max, m.drive().rpm_max);
    let t = if torque_nm.is_finite() {
        torque_nm
    } else {
        0.0
    };
    match m.optimal_current(t, speed, vdc.max(1e-3)) {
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
            id_a: demagnetising_current(m),
            iq_a: 0.0,
            torque_nm: 0.0,
            flags: Flags::UNREACHABLE | Flags::DERATED,
        },
    }
}

/// The d current (A, ≤ 0, at most the current limit) that brings ψd nearest zero at iq = 0.
fn demagnetising_current(m: &AnyMotor) -> f64 {
    let i_max = m.drive().i_max;
    let psi_d = |id: f64| m.flux_and_inductance(id, 0.0).0[0];
    if psi_d(-i_max) >= 0.0 {
        return -i_max;
    }
    lmc_core::numeric::bisect_to_edge(|id| psi_d(id) >= 0.0, (0.0, -i_max), 60)
}

/// PI current controllers with decoupling and back-EMF feed-forward, designed by pole-zero
/// cancellation for a closed-loop bandwidth `ωc = 2π·bandwidth_hz`:
///
/// ```text
/// v = Kp·(i_ref − i) + Ki·∫(i_ref − i)dt + ω·(−ψq(i), ψd(i)),   Kp = ωc·L_inc,  Ki = ωc·rs
/// ```
///
/// `L_inc = ∂ψ/∂i` is the incremental inductance matrix (cross-saturation terms included)
/// at the **current reference**, re-evaluated at every reference refresh
/// ([`CurrentController::set_operating_point`]): the small-signal plant about the
/// reference is `L_inc·di/dt = v − rs·i − (rotation)`, so this gain cancels its pole and the
/// loop is first order with bandwidth ωc wherever the machine saturates. For constant
/// parameters `L_inc = diag(Ld, Lq)` and `ψ(i) = (Ld·id + ψm, Lq·iq)`: the textbook
/// design. The feed-forward uses the map's flux at the measured current. Conditional
/// integration stops the integrators while the inverter saturates (anti-windup).
#[derive(Clone, Debug)]
pub struct CurrentController {
    motor: AnyMotor,
    wc: f64,
    kp: Matrix2<f64>,
    ki: f64,
    integral: Vector2<f64>,
    step_s: f64,
}

fn inductance(motor: &AnyMotor, i: Vector2<f64>) -> Matrix2<f64> {
    let l = motor.flux_and_inductance(i.x, i.y).1;
    Matrix2::new(l[0][0], l[0][1], l[1][0], l[1][1])
}

impl CurrentController {
    /// Controller for `motor` sampled every `step_s` s with bandwidth `bandwidth_hz`, its
    /// gains set at zero current.
    pub fn new(motor: &AnyMotor, step_s: f64, bandwidth_hz: f64) -> Self {
        let wc = 2.0 * std::f64::consts::PI * bandwidth_hz;
        CurrentController {
            motor: motor.clone(),
            wc,
            kp: inductance(motor, Vector2::zeros()) * wc,
            ki: motor.drive().rs * wc,
            integral: Vector2::zeros(),
            step_s,
        }
    }

    /// Re-tune the proportional gain for the incremental inductances at `i_ref` (A).
    pub fn set_operating_point(&mut self, i_ref: Vector2<f64>) {
        self.kp = inductance(&self.motor, i_ref) * self.wc;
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
        let e = i_ref - i;
        if !saturated {
            self.integral += e * (self.ki * self.step_s);
        }
        let psi = self.motor.flux_and_inductance(i.x, i.y).0;
        let ff = Vector2::new(-omega * psi[1], omega * psi[0]);
        self.kp * e + self.integral + ff
    }
}

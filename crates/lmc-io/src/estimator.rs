//! The magnet-temperature estimator of [`lmc_core::estimator`] for a motor of either kind,
//! owning what the core borrows: the motor's flux model (exact for constant parameters, a
//! ψd grid at each map temperature for a flux map), the heat of each slow period from the
//! motor's own loss model, and the offline run over a drive's log.
//!
//! What the estimator believes about the drive is set here, from the motor file:
//! * the inverter's error left after the controller's dead-time compensation is taken as
//!   [`COMPENSATION_RESIDUAL`] of the dead-time voltage plus [`DEVICE_SPREAD`] of the
//!   device threshold (`[inverter] dead_time_s`, `f_sw_hz`, `vce0_v`, at the motor's `vdc`),
//!   fading below [`KNEE_SHARE`] of `i_max` (the ripple crosses zero);
//! * the current's flux ψd − ψm is trusted to [`INDUCTANCE_ERROR`], rs to
//!   [`RESISTANCE_ERROR`];
//! * the observer is blind beyond σ = [`BLIND_SIGMA_K`];
//! * the network walks by [`WALK_K_PER_SQRT_S`] per node and its heat is trusted to
//!   [`HEAT_ERROR`]; every node starts at σ = [`INITIAL_SIGMA_K`]; an observation's error
//!   persists for [`CORRELATION_S`].
//!
//! The observer takes the motor's ψm (or maps) at `temp_ref_c` as right: a 1 % error in ψm
//! is `0.01/|α_ψ|` ≈ 9 K of magnet temperature for NdFeB, and no voltage can tell it from
//! heat. Calibrate ψm on the motor at a known temperature (a cold soak) first.
use lmc_core::MachineModel as _;
use lmc_core::estimator::flux_model::{Axis, GridFlux, LinearFlux, MagnetFlux, Winding};
use lmc_core::estimator::fusion::FusionConfig;
use lmc_core::estimator::heat::{ConstantLoss, PeriodHeat};
use lmc_core::estimator::observer::{ObserverConfig, PeriodMeans, Sample, Seen};
use lmc_core::estimator::{Estimate, EstimatorConfig, EstimatorMode, TemperatureEstimator};
use lmc_core::thermal::{Heat, ThermalParams};
use lmc_core::{AtTemperature as _, LossBreakdown};

use crate::{AnyMotor, Error};

/// Share of the dead-time voltage the estimator allows for after compensation.
pub const COMPENSATION_RESIDUAL: f64 = 0.25;
/// Share of the device threshold the estimator allows for (part to part, temperature).
pub const DEVICE_SPREAD: f64 = 0.1;
/// The inverter's voltage error fades below this share of `i_max` (A/A).
pub const KNEE_SHARE: f64 = 0.05;
/// Relative error of the current's part of ψd.
pub const INDUCTANCE_ERROR: f64 = 0.02;
/// Relative error of rs.
pub const RESISTANCE_ERROR: f64 = 0.05;
/// σ (K) beyond which a tick is blind.
pub const BLIND_SIGMA_K: f64 = 30.0;
/// Random walk of winding, magnet and housing (K/√s).
pub const WALK_K_PER_SQRT_S: [f64; 3] = [0.2, 0.2, 0.1];
/// Relative error of the loss model's heat.
pub const HEAT_ERROR: f64 = 0.2;
/// σ of every node at the start (K).
pub const INITIAL_SIGMA_K: f64 = 25.0;
/// Innovation gate (σ).
pub const GATE_SIGMA: f64 = 6.0;
/// How long an observation's error persists (s; [`FusionConfig::correlation_s`]).
pub const CORRELATION_S: f64 = 1.0;
/// The slow task's period (s).
pub const SLOW_PERIOD_S: f64 = 0.1;
/// Nodes per axis of a flux map's ψd grid.
pub const GRID_NODES: usize = 65;

/// The motor's flux model, owned.
#[derive(Clone, Debug)]
enum OwnedFlux {
    Linear(LinearFlux),
    Grid {
        axes: (Axis, Axis),
        temps_c: Vec<f32>,
        psi_d_wb: Vec<f32>,
        inductance_h: (f32, f32),
        winding: Winding,
    },
}

fn winding(motor: &AnyMotor) -> Winding {
    Winding::of(motor.drive())
}

impl OwnedFlux {
    fn of(motor: &AnyMotor) -> Result<Self, Error> {
        let w = winding(motor);
        let (lo, hi) = motor.magnet_range_c();
        match motor {
            AnyMotor::Constant(m) => {
                let p = m.motor.params();
                Ok(OwnedFlux::Linear(LinearFlux {
                    ld_h: p.ld as f32,
                    lq_h: p.lq as f32,
                    psi_m_wb: p.psi_m as f32,
                    psi_m_temp_coeff: p.psi_m_temp_coeff as f32,
                    winding: w,
                    range_c: (lo as f32, hi as f32),
                }))
            }
            AnyMotor::FluxMap(m) => {
                let temps: Vec<f64> = match &m.temperature_maps {
                    Some(t) => t.maps().iter().map(|x| x.magnet_temp_c).collect(),
                    None => vec![motor.reference_magnet_temp_c()],
                };
                Self::grid(motor, &temps, w)
            }
        }
    }

    /// ψd on a [`GRID_NODES`]² grid over `±i_max` at each of `temps` (°C).
    fn grid(motor: &AnyMotor, temps: &[f64], w: Winding) -> Result<Self, Error> {
        let i_max = motor.drive().i_max;
        let n = GRID_NODES;
        let step = 2.0 * i_max / (n - 1) as f64;
        let axis = Axis {
            first_a: -i_max as f32,
            step_a: step as f32,
            n,
        };
        let mut psi = Vec::with_capacity(temps.len() * n * n);
        for &t in temps {
            let hot = motor.at_temperatures(Some(t), None)?;
            for i in 0..n {
                for j in 0..n {
                    let (id, iq) = (-i_max + step * i as f64, -i_max + step * j as f64);
                    psi.push(hot.flux_wb(id, iq).0 as f32);
                }
            }
        }
        let l = motor.flux_and_inductance(0.0, 0.0).1;
        Ok(OwnedFlux::Grid {
            axes: (axis, axis),
            temps_c: temps.iter().map(|&t| t as f32).collect(),
            psi_d_wb: psi,
            inductance_h: (l[0][0] as f32, l[1][1] as f32),
            winding: w,
        })
    }

    /// The core's view, and what it does with it.
    fn with<R>(&self, f: impl FnOnce(&dyn MagnetFlux) -> R) -> R {
        match self {
            OwnedFlux::Linear(l) => f(l),
            OwnedFlux::Grid {
                axes,
                temps_c,
                psi_d_wb,
                inductance_h,
                winding,
            } => {
                let g = GridFlux::new(*axes, temps_c, psi_d_wb, *inductance_h, *winding)
                    .expect("the grid is built whole by OwnedFlux::grid");
                f(&g)
            }
        }
    }
}

/// A constant motor's loss in f32, the firmware's ([`ConstantLoss`]); `None` for a flux-map
/// motor, whose heat is its map's loss model's.
pub fn constant_loss(motor: &AnyMotor) -> Option<ConstantLoss> {
    let AnyMotor::Constant(m) = motor else {
        return None;
    };
    Some(ConstantLoss::of(m.motor.params()))
}

/// A flux-map motor's heat: copper `1.5·rs(θw)·⟨i²⟩` at the winding estimate, iron and
/// stray from its map's loss model (f64) at the mean current and speed.
struct MapHeat<'a>(&'a AnyMotor);

impl PeriodHeat for MapHeat<'_> {
    fn heat(&self, m: &PeriodMeans, winding_c: f32) -> Heat<f32> {
        let (id, iq, w) = (
            f64::from(m.id_a),
            f64::from(m.iq_a),
            f64::from(m.omega_rad_s),
        );
        let loss = self.0.loss(id, iq, w);
        let rs = winding(self.0).rs_ohm(winding_c);
        let copper_w = 1.5 * f64::from(rs) * f64::from(m.i2_a2);
        let q = Heat::of(&LossBreakdown {
            copper_w,
            iron_w: loss.iron_w,
            stray_w: loss.stray_w,
            total_w: copper_w + loss.iron_w + loss.stray_w,
        });
        Heat {
            winding_w: q.winding_w as f32,
            magnet_w: q.magnet_w as f32,
            housing_w: q.housing_w as f32,
        }
    }
}

/// The estimator's configuration for `motor` in `mode` (module docs).
pub fn config_for(motor: &AnyMotor, mode: EstimatorMode) -> EstimatorConfig {
    let d = motor.drive();
    let inv = &d.inverter;
    let dead = inv.dead_time_s * inv.f_sw_hz * d.vdc;
    let four_over_pi = 4.0 / std::f64::consts::PI;
    let du = four_over_pi * (COMPENSATION_RESIDUAL * dead + DEVICE_SPREAD * inv.vce0_v);
    let w = WALK_K_PER_SQRT_S.map(|x| x as f32);
    EstimatorConfig {
        mode,
        observer: ObserverConfig {
            voltage_error_v: du as f32,
            voltage_error_knee_a: (KNEE_SHARE * d.i_max) as f32,
            voltage_noise_v: (1e-3 * d.vdc) as f32,
            resistance_error: RESISTANCE_ERROR as f32,
            inductance_error: INDUCTANCE_ERROR as f32,
            blind_sigma_k: BLIND_SIGMA_K as f32,
        },
        fusion: FusionConfig {
            walk_k_per_sqrt_s: w,
            heat_error: HEAT_ERROR as f32,
            initial_sigma_k: INITIAL_SIGMA_K as f32,
            inverter_sigma_v: du as f32,
            inductance_sigma: INDUCTANCE_ERROR as f32,
            gate_sigma: GATE_SIGMA as f32,
            correlation_s: CORRELATION_S as f32,
        },
    }
}

/// A motor's temperature estimator (module docs).
#[derive(Clone, Debug)]
pub struct Estimator {
    motor: AnyMotor,
    flux: OwnedFlux,
    core: TemperatureEstimator,
    /// Time since the last slow step (s).
    since_slow_s: f64,
}

/// The estimates of an offline run, one per sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunOutput {
    /// Magnet estimate (°C).
    pub magnet_c: Vec<f64>,
    /// Winding estimate (°C).
    pub winding_c: Vec<f64>,
    /// σ of the magnet estimate (K).
    pub magnet_sigma_k: Vec<f64>,
    /// Whether the last slow step up to the sample took an observation (the observer was
    /// not blind over its period).
    pub observed: Vec<bool>,
}

impl Estimator {
    /// The estimator of `motor` in `mode` with the controller's belief `thermal` of the
    /// network, every node at `initial_c` (°C).
    pub fn new(
        motor: &AnyMotor,
        mode: EstimatorMode,
        thermal: &ThermalParams<f64>,
        initial_c: f64,
    ) -> Result<Self, Error> {
        if !initial_c.is_finite() {
            return Err(Error::Input {
                message: format!("`initial_c` = {initial_c} must be a finite temperature (°C)"),
            });
        }
        Ok(Estimator {
            motor: motor.clone(),
            flux: OwnedFlux::of(motor)?,
            core: TemperatureEstimator::new(
                thermal.to_f32(),
                config_for(motor, mode),
                initial_c as f32,
            ),
            since_slow_s: 0.0,
        })
    }

    /// The mode.
    pub fn mode(&self) -> EstimatorMode {
        self.core.mode()
    }

    /// The magnet estimate (°C).
    pub fn magnet_c(&self) -> f64 {
        f64::from(self.core.magnet_c())
    }

    /// What the last slow step gave.
    pub fn last(&self) -> &Estimate {
        self.core.last()
    }

    /// The fusion's estimate of the inverter's residual voltage error (V).
    pub fn residual_v(&self) -> f64 {
        f64::from(self.core.inverter_residual_v())
    }

    /// The winding estimate (°C).
    pub fn winding_c(&self) -> f64 {
        f64::from(self.core.winding_c())
    }

    /// One control tick.
    pub fn tick(&mut self, s: &Sample) -> Seen {
        self.core.tick(s)
    }

    /// The slow step `dt_s` after the last, the coolant at `coolant_c` (°C): the heat of the
    /// period's mean operating point from the motor's loss model ([`constant_loss`] for a
    /// constant motor, the map's loss for a flux map).
    pub fn slow(&mut self, coolant_c: f64, dt_s: f64) -> Estimate {
        let means = self.core.period();
        let winding_c = self.core.winding_c();
        let heat = match (means.ticks, constant_loss(&self.motor)) {
            (0, _) => Heat {
                winding_w: 0.0,
                magnet_w: 0.0,
                housing_w: 0.0,
            },
            (_, Some(loss)) => loss.heat(&means, winding_c),
            (_, None) => MapHeat(&self.motor).heat(&means, winding_c),
        };
        let core = &mut self.core;
        self.flux
            .with(|m| core.slow(m, heat, coolant_c as f32, dt_s as f32))
    }

    /// Advance by one sample `dt_s` after the last: a tick, and a slow step whenever
    /// [`SLOW_PERIOD_S`] has passed (at least every sample when samples are further apart).
    pub fn advance(&mut self, dt_s: f64, s: &Sample, coolant_c: f64) -> Seen {
        let seen = self.tick(s);
        self.since_slow_s += dt_s;
        if self.since_slow_s >= SLOW_PERIOD_S - 1e-12 {
            self.slow(coolant_c, self.since_slow_s);
            self.since_slow_s = 0.0;
        }
        seen
    }

    /// Run over a log: samples `dt_s` apart (columns of equal length; speed in rpm; the
    /// coolant per sample). A non-finite sample is skipped by the observer and adds no heat
    /// (time still passes); a non-finite coolant holds the last finite one. Continues from
    /// the state the last run left.
    pub fn run(&mut self, dt_s: f64, log: &LogColumns<'_>) -> Result<RunOutput, Error> {
        log.check(dt_s)?;
        let n = log.id_a.len();
        let mut out = RunOutput::default();
        let mut coolant = f64::NAN;
        for k in 0..n {
            let c = log.coolant_c[k.min(log.coolant_c.len() - 1)];
            if c.is_finite() {
                coolant = c;
            }
            let s = Sample {
                id_a: log.id_a[k] as f32,
                iq_a: log.iq_a[k] as f32,
                ud_v: log.ud_v[k] as f32,
                uq_v: log.uq_v[k] as f32,
                omega_rad_s: self.motor.omega(log.speed_rpm[k]) as f32,
            };
            self.advance(dt_s, &s, coolant);
            let last = self.core.last();
            out.magnet_c.push(self.magnet_c());
            out.winding_c.push(self.winding_c());
            out.magnet_sigma_k.push(f64::from(last.magnet_sigma_k));
            out.observed.push(last.observed.is_some());
        }
        Ok(out)
    }
}

/// A drive's log, column by column (`coolant_c`: one value for all, or one per sample).
#[derive(Clone, Copy, Debug)]
pub struct LogColumns<'a> {
    /// Measured d current (A).
    pub id_a: &'a [f64],
    /// Measured q current (A).
    pub iq_a: &'a [f64],
    /// Commanded d voltage (V, after the drive's compensation).
    pub ud_v: &'a [f64],
    /// Commanded q voltage (V).
    pub uq_v: &'a [f64],
    /// Speed (rpm).
    pub speed_rpm: &'a [f64],
    /// Coolant temperature (°C): one value, or one per sample.
    pub coolant_c: &'a [f64],
}

impl LogColumns<'_> {
    /// Equal lengths, a coolant of one or n values, `dt_s` finite and > 0.
    pub fn check(&self, dt_s: f64) -> Result<(), Error> {
        let bad = |message: String| Err(Error::Input { message });
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return bad(format!("`dt_s` = {dt_s} must be finite and > 0 (s)"));
        }
        let n = self.id_a.len();
        let cols = [
            ("iq_a", self.iq_a.len()),
            ("ud_v", self.ud_v.len()),
            ("uq_v", self.uq_v.len()),
            ("speed_rpm", self.speed_rpm.len()),
        ];
        if let Some((name, len)) = cols.iter().find(|c| c.1 != n) {
            return bad(format!(
                "`{name}` has {len} samples, `id_a` {n}: the columns must be of equal length"
            ));
        }
        let c = self.coolant_c.len();
        if !(c == 1 || (c == n && n > 0)) {
            return bad(format!(
                "`coolant_c` has {c} values: give one, or one per sample ({n})"
            ));
        }
        Ok(())
    }
}

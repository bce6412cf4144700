//! Magnet temperature without a sensor: the flux observer ([`observer`], per tick) fused
//! with the thermal network ([`fusion`], slow task) — the estimate that blends a table set
//! over magnet temperature.
//!
//! | module | content |
//! |---|---|
//! | [`flux_model`] | the machine's ψd(id, iq, θm) and rs(θw) in f32: [`flux_model::LinearFlux`] (constant parameters), [`flux_model::GridFlux`] (a flux map at its temperatures) |
//! | [`observer`] | per tick: the magnet temperature the voltages imply, its variance, blind where it must be |
//! | [`fusion`] | slow task: a Kalman filter on the thermal network, the observation its measurement |
//! | [`heat`] | the heat of a slow period from the machine's loss at its mean operating point ([`heat::PeriodHeat`], [`heat::ConstantLoss`]) |
//!
//! [`TemperatureEstimator`] puts them together in one of three [`EstimatorMode`]s. The
//! firmware calls [`TemperatureEstimator::tick`] every control tick and
//! [`TemperatureEstimator::slow`] at the slow rate (e.g. 10 Hz) with the heat of the
//! period's mean operating point ([`TemperatureEstimator::period`] gives it), then blends
//! its table set at [`TemperatureEstimator::magnet_c`].
//!
//! The winding estimate is the network's, corrected through its covariance with the magnet
//! node. rs is not observed separately: the d-axis equation `ud = rs·id − ω·ψq` carries rs
//! beside `ω·ψq`, whose inductance error is larger than `rs·id` at any speed where the
//! inverter's error does not already dominate.
pub mod flux_model;
pub mod fusion;
pub mod heat;
pub mod observer;

#[allow(unused_imports)] // no_std: the float methods come from num_traits
use crate::sqrt::Sqrt as _;

use crate::thermal::{Heat, ThermalParams};
use crate::vocabulary;
use flux_model::MagnetFlux;
use fusion::{FusionConfig, MagnetMeasurement, ThermalKalman};
use observer::{FluxObserver, ObserverConfig, PeriodMeans, Sample, Seen};

vocabulary! {
    /// Where the magnet-temperature estimate comes from.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub enum EstimatorMode("estimator mode") {
        /// The observer fused with the thermal network (Kalman filter).
        #[default]
        Fused = "fused",
        /// The thermal network alone, heated by the loss model.
        Thermal = "thermal",
        /// The observer alone: its last pooled observation, held while it is blind.
        Flux = "flux",
    }
}

/// How well the fusion's models of the inverter's residual (along the current, fading below
/// the ripple) and of the inductance error (proportional to `Ld·id`) fit their real shapes:
/// the share of `(h_U·ΔU)² + (h_L·ε_L)²` they leave in an observation's variance.
pub const SHAPE_ERROR: f32 = 0.2;

/// The estimator's configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorConfig {
    /// Which estimate.
    pub mode: EstimatorMode,
    /// The observer's trust.
    pub observer: ObserverConfig,
    /// The filter's trust.
    pub fusion: FusionConfig,
}

/// The estimate after a slow step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Magnet temperature (°C).
    pub magnet_c: f32,
    /// Winding temperature (°C).
    pub winding_c: f32,
    /// σ of the magnet estimate (K; the observer's own in `flux` mode).
    pub magnet_sigma_k: f32,
    /// The period's observation, if the estimate took one (°C, K² with every error
    /// unknown): not blind, within the fusion's gate.
    pub observed: Option<(f32, f32)>,
}

/// Observer + thermal network (module docs). f32, allocation-free, never NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TemperatureEstimator {
    cfg: EstimatorConfig,
    observer: FluxObserver,
    fusion: ThermalKalman,
    /// The observer-alone estimate and its variance (`flux` mode).
    flux_only: (f32, f32),
    /// What the last slow step gave.
    last: Estimate,
}

impl TemperatureEstimator {
    /// Every node at `initial_c` (°C); the controller's belief of the network `thermal`.
    pub fn new(thermal: ThermalParams<f32>, cfg: EstimatorConfig, initial_c: f32) -> Self {
        let s = cfg.fusion.initial_sigma_k;
        TemperatureEstimator {
            cfg,
            observer: FluxObserver::default(),
            fusion: ThermalKalman::new(thermal, cfg.fusion, initial_c),
            flux_only: (initial_c, s * s),
            last: Estimate {
                magnet_c: initial_c,
                winding_c: initial_c,
                magnet_sigma_k: s,
                observed: None,
            },
        }
    }

    /// The mode.
    pub fn mode(&self) -> EstimatorMode {
        self.cfg.mode
    }

    /// The magnet estimate now (°C).
    pub fn magnet_c(&self) -> f32 {
        match self.cfg.mode {
            EstimatorMode::Flux => self.flux_only.0,
            _ => self.fusion.temps().magnet_c,
        }
    }

    /// The winding estimate now (°C).
    pub fn winding_c(&self) -> f32 {
        self.fusion.temps().winding_c
    }

    /// The fusion's estimate of the inverter's residual voltage error (V).
    pub fn inverter_residual_v(&self) -> f32 {
        self.fusion.residual_v()
    }

    /// One control tick: sums (bounded work, a handful of additions).
    pub fn tick(&mut self, s: &Sample) -> Seen {
        self.observer.tick(s)
    }

    /// The current period's mean operating point (for the heat of [`Self::slow`]), without
    /// ending the period.
    pub fn period(&self) -> PeriodMeans {
        self.observer.means()
    }

    /// The slow step, `dt_s` after the last: the period's observation on `model`, the
    /// network heated by `heat` with the coolant at `coolant_c`, then the observation taken
    /// in; the period starts again.
    pub fn slow<M: MagnetFlux + ?Sized>(
        &mut self,
        model: &M,
        heat: Heat<f32>,
        coolant_c: f32,
        dt_s: f32,
    ) -> Estimate {
        let at = (self.magnet_c(), self.winding_c());
        let (obs, _) = self.observer.take(model, &self.cfg.observer, dt_s, at);
        self.fusion.predict(heat, coolant_c, dt_s);
        let blind = self.cfg.observer.blind_sigma_k * self.cfg.observer.blind_sigma_k;
        let taken = match (self.cfg.mode, obs) {
            (EstimatorMode::Fused, Some(o)) => {
                let persist = (self.cfg.fusion.correlation_s / dt_s).max(1.0);
                let shape = o.inverter_variance_k2 + o.inductance_variance_k2;
                let m = MagnetMeasurement {
                    magnet_c: o.magnet_c,
                    variance_k2: o.variance_k2 + SHAPE_ERROR * SHAPE_ERROR * shape,
                    k_per_v: o.k_per_v,
                    k_per_l: o.k_per_l,
                };
                self.fusion.update(&m, persist)
            }
            (EstimatorMode::Flux, Some(o)) if o.total_variance_k2() <= blind => {
                self.flux_only = (o.magnet_c, o.total_variance_k2());
                true
            }
            _ => false,
        };
        let observed = obs
            .filter(|_| taken)
            .map(|o| (o.magnet_c, o.total_variance_k2()));
        self.last = Estimate {
            magnet_c: self.magnet_c(),
            winding_c: self.winding_c(),
            magnet_sigma_k: match self.cfg.mode {
                EstimatorMode::Flux => self.flux_only.1.max(0.0).square_root(),
                _ => self.fusion.magnet_sigma_k(),
            },
            observed,
        };
        self.last
    }

    /// What the last slow step gave (before the first: the start).
    pub fn last(&self) -> &Estimate {
        &self.last
    }
}

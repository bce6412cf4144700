//! The controller's magnet-temperature estimate in a run: the plant's truth (plus a bias),
//! or an estimator of [`lmc_io::estimator`] fed only what a drive sees — measured
//! currents, the voltages it commanded, the speed, the coolant temperature. The three
//! estimators (fused, thermal alone, observer alone) run side by side so one run measures
//! all three against the plant; the controller's table set follows the one chosen.
use lmc_core::estimator::EstimatorMode;
use lmc_core::estimator::observer::Sample;
use lmc_core::thermal::ThermalParams;
use lmc_io::AnyMotor;
use lmc_io::estimator::Estimator;

use crate::Error;

lmc_core::vocabulary! {
    /// Where the controller's magnet temperature comes from.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub enum EstimatorKind("estimator") {
        /// The plant's own temperature plus `temp_bias_c` (an ideal sensor; runs before
        /// the estimator).
        #[default]
        Truth = "truth",
        /// The flux observer fused with the controller's thermal network.
        Fused = "fused",
        /// The controller's thermal network alone.
        Thermal = "thermal",
        /// The flux observer alone.
        Flux = "flux",
    }
}

impl EstimatorKind {
    /// The core's mode, `None` for the truth.
    pub fn mode(self) -> Option<EstimatorMode> {
        match self {
            EstimatorKind::Truth => None,
            EstimatorKind::Fused => Some(EstimatorMode::Fused),
            EstimatorKind::Thermal => Some(EstimatorMode::Thermal),
            EstimatorKind::Flux => Some(EstimatorMode::Flux),
        }
    }
}

/// The estimates are judged from this time on (s): the first minute is the start-up.
pub const JUDGED_AFTER_S: f64 = 60.0;

/// How far one estimator was from the plant (K), after [`JUDGED_AFTER_S`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EstimateError {
    /// Largest |estimate − plant| of the magnet (K).
    pub magnet_worst_k: f64,
    /// RMS of it (K).
    pub magnet_rms_k: f64,
    /// Largest |estimate − plant| of the winding (K).
    pub winding_worst_k: f64,
    /// Slow steps judged.
    pub steps: u64,
    sq: f64,
}

impl EstimateError {
    fn add(&mut self, magnet_k: f64, winding_k: f64) {
        self.magnet_worst_k = self.magnet_worst_k.max(magnet_k.abs());
        self.winding_worst_k = self.winding_worst_k.max(winding_k.abs());
        self.sq += magnet_k * magnet_k;
        self.steps += 1;
        self.magnet_rms_k = (self.sq / self.steps as f64).sqrt();
    }
}

/// The estimators of a run and their errors.
#[derive(Clone, Debug)]
pub struct Estimation {
    chosen: EstimatorKind,
    /// Fused, thermal, flux (in [`EstimatorMode::ALL`] order).
    estimators: Vec<Estimator>,
    /// Their errors, same order.
    pub errors: [EstimateError; 3],
    coolant_c: f64,
}

impl Estimation {
    /// The estimators for `motor` with the controller's belief `thermal`, starting at
    /// `initial_c`, the coolant at `coolant_c`; none for [`EstimatorKind::Truth`].
    pub fn new(
        chosen: EstimatorKind,
        motor: &AnyMotor,
        thermal: &ThermalParams<f64>,
        initial_c: f64,
        coolant_c: f64,
    ) -> Result<Self, Error> {
        let estimators = match chosen {
            EstimatorKind::Truth => Vec::new(),
            _ => EstimatorMode::ALL
                .iter()
                .map(|&m| Estimator::new(motor, m, thermal, initial_c))
                .collect::<Result<_, _>>()?,
        };
        Ok(Estimation {
            chosen,
            estimators,
            errors: Default::default(),
            coolant_c,
        })
    }

    /// Whether estimators run.
    pub fn active(&self) -> bool {
        !self.estimators.is_empty()
    }

    /// One control tick of every estimator.
    pub fn tick(&mut self, s: &Sample) {
        for e in &mut self.estimators {
            e.tick(s);
        }
    }

    /// The slow step of every estimator, `dt_s` after the last, judged against the plant's
    /// `(magnet, winding)` at time `t_s`.
    pub fn slow(&mut self, dt_s: f64, t_s: f64, plant: (f64, f64)) {
        for (e, err) in self.estimators.iter_mut().zip(&mut self.errors) {
            e.slow(self.coolant_c, dt_s);
            if t_s >= JUDGED_AFTER_S {
                err.add(e.magnet_c() - plant.0, e.winding_c() - plant.1);
            }
        }
    }

    /// The controller's magnet temperature (°C): the chosen estimator's, or `truth_c`.
    pub fn magnet_c(&self, truth_c: f64) -> f64 {
        self.chosen_index()
            .map_or(truth_c, |k| self.estimators[k].magnet_c())
    }

    /// The controller's winding temperature (°C): the chosen estimator's, or `truth_c`.
    pub fn winding_c(&self, truth_c: f64) -> f64 {
        self.chosen_index()
            .map_or(truth_c, |k| self.estimators[k].winding_c())
    }

    /// The index of the chosen estimator among [`EstimatorMode::ALL`], if one is chosen.
    fn chosen_index(&self) -> Option<usize> {
        self.chosen
            .mode()
            .and_then(|m| EstimatorMode::ALL.iter().position(|&x| x == m))
    }
}

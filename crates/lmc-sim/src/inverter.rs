//! The inverter: its voltage limit `m·Vdc/√3` (linear SVPWM for m = 1, overmodulation up
//! to six-step) and its loss, the motor file's `[inverter]` ([`lmc_core::inverter`]: the
//! averaged two-level model, or the paper's §4 model).
use lmc_core::DriveParams;
use lmc_core::inverter::InverterParams;
use nalgebra::Vector2;

/// The simulated inverter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverter {
    /// Its devices and switching ([`InverterParams`]; the motor file's `[inverter]`).
    pub params: InverterParams,
    /// Modulation limit m: the inverter applies at most `m·Vdc/√3` (1 linear SVPWM; the
    /// motor's [`lmc_core::DriveParams::modulation_limit`] in every scenario).
    pub modulation_limit: f64,
}

impl Inverter {
    /// The inverter of a drive: its `[inverter]` and its modulation limit.
    pub fn of_drive(d: &DriveParams) -> Self {
        Inverter {
            params: d.inverter,
            modulation_limit: d.modulation_limit,
        }
    }

    /// The largest voltage it applies (V, peak phase) at DC-link voltage `vdc`: `m·Vdc/√3`.
    pub fn vmax(&self, vdc: f64) -> f64 {
        lmc_core::conventions::vmax_from_vdc(vdc.max(0.0)) * self.modulation_limit
    }

    /// The voltage the inverter applies for a request `v` at DC-link voltage `vdc`: the
    /// request scaled down onto the circle `|v| ≤ m·Vdc/√3` if it asks for more (direction
    /// kept). Returns `(applied, saturated)`.
    pub fn apply(&self, v: Vector2<f64>, vdc: f64) -> (Vector2<f64>, bool) {
        let vmax = self.vmax(vdc);
        let n = v.norm();
        if n > vmax && n > 0.0 {
            (v * (vmax / n), true)
        } else {
            (v, false)
        }
    }

    /// Inverter loss (W) at peak phase current `i_peak_a` and DC link `vdc` (V)
    /// ([`InverterParams::loss_w`]).
    pub fn loss_w(&self, i_peak_a: f64, vdc: f64) -> f64 {
        self.params.loss_w(i_peak_a, vdc)
    }
}

//! The inverter: its voltage limit `m·Vdc/√3` (linear SVPWM for m = 1, overmodulation up
//! to six-step) and the paper's loss model (§4).
use nalgebra::Vector2;

/// Inverter parameters. The paper gives the model but not the device values; the defaults
/// are typical of a 600 V / 400 A IGBT module at 8 kHz and are assumptions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverter {
    /// IGBT on-state voltage Vce_on (V). Default 1.5 V.
    pub vce_on_v: f64,
    /// Turn-on + turn-off energy per PWM pulse E_ts (J). Default 4 mJ.
    pub e_ts_j: f64,
    /// Switching frequency (Hz). Default 8 kHz (the paper's).
    pub f_sw_hz: f64,
    /// Modulation limit m: the inverter applies at most `m·Vdc/√3` (1 linear SVPWM; the
    /// motor's [`lmc_core::DriveParams::modulation_limit`] in every scenario).
    pub modulation_limit: f64,
}

impl Default for Inverter {
    fn default() -> Self {
        Inverter {
            vce_on_v: 1.5,
            e_ts_j: 4e-3,
            f_sw_hz: 8e3,
            modulation_limit: 1.0,
        }
    }
}

impl Inverter {
    /// The inverter of a drive with modulation limit `modulation_limit`, other values default.
    pub fn with_modulation_limit(modulation_limit: f64) -> Self {
        Inverter {
            modulation_limit,
            ..Inverter::default()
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

    /// Inverter loss (W) at peak phase current `i_peak_a`: conduction
    /// `6·(2/π)·Vce_on·I_peak` plus switching `E_ts·f_sw` (paper §4).
    pub fn loss_w(&self, i_peak_a: f64) -> f64 {
        6.0 * (2.0 / std::f64::consts::PI) * self.vce_on_v * i_peak_a + self.e_ts_j * self.f_sw_hz
    }
}

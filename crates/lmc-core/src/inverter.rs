//! The inverter's loss: an averaged two-level voltage-source inverter (six switches with
//! anti-parallel diodes, sinusoidal PWM), the model the drive objective adds to the motor's
//! loss ([`crate::drive::Objective::Drive`]) — and the paper's simpler model (§4) as a
//! variant.
//!
//! **Averaged model** (D. Graovac, M. Pürschel, *IGBT Power Losses Calculation Using the
//! Data-Sheet Parameters*, Infineon AN 2009-01; F. Casanellas, *Losses in PWM inverters using
//! IGBTs*, IEE Proc. EPA 141(5), 1994). Each device is a threshold `V0 = vce0_v` and a slope
//! resistance `r = r_on_ohm` (switch and diode alike); the phase current is `Î·sin(θ − φ)`,
//! the upper switch's duty `½(1 + M·sin θ)` with `M = û/(Vdc/2)`. Over a fundamental period,
//! per switch and per diode:
//!
//! ```text
//! P_T = V0·Î·(1/(2π) + M·cosφ/8) + r·Î²·(1/8 + M·cosφ/(3π))
//! P_D = V0·Î·(1/(2π) − M·cosφ/8) + r·Î²·(1/8 − M·cosφ/(3π))
//! ```
//!
//! and the switching loss of one switch with its complementary diode is
//! `f_sw·e_sw·(Vdc/e_sw_ref_v)·(Î/e_sw_ref_a)/π` (the pulse energy `e_sw` of turn-on,
//! turn-off and recovery, measured at `e_sw_ref_a` and `e_sw_ref_v`, scales linearly with
//! both; the average of `|sin|` over a half period is `2/π`). With one threshold and one resistance for
//! switch and diode, the terms in `M·cosφ` cancel in the sum over the six switches and six
//! diodes:
//!
//! ```text
//! P_inv = (6/π)·V0·Î + (3/2)·r·Î² + (6/π)·f_sw·e_sw·(Vdc/e_sw_ref_v)·Î/e_sw_ref_a
//! ```
//!
//! a norm of the current plus a quadratic — convex in `(id, iq)`, so the drive objective
//! stays convex and the clarabel certificate still applies.
//!
//! **Paper model** (§4): `P_inv = 6·(2/π)·V0·Î + e_sw·f_sw`, the pulse energy fixed.
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

use crate::rule::Rule;
use crate::vocabulary;

vocabulary! {
    /// Which inverter loss model a drive uses.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub enum InverterModel("inverter model") {
        /// The averaged two-level model (module docs): conduction of switch and diode,
        /// switching energy scaled with current and DC voltage.
        #[default]
        Averaged = "averaged",
        /// The paper's §4 model: `6·(2/π)·vce0_v·Î + e_sw_j·f_sw_hz`.
        Paper = "paper",
    }
}

vocabulary! {
    /// A key of a motor file's `[inverter]` table (and of Python's `inverter={...}`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum InverterParam("inverter parameter") {
        /// Threshold voltage of switch and diode `vce0_v` (V).
        Vce0V = "vce0_v",
        /// Slope resistance of switch and diode `r_on_ohm` (Ω).
        ROnOhm = "r_on_ohm",
        /// Switching energy per pulse `e_sw_j` (J): turn-on + turn-off + diode recovery.
        ESwJ = "e_sw_j",
        /// Current `e_sw_ref_a` (A) at which `e_sw_j` is given.
        ESwRefA = "e_sw_ref_a",
        /// DC voltage `e_sw_ref_v` (V) at which `e_sw_j` is given.
        ESwRefV = "e_sw_ref_v",
        /// Switching frequency `f_sw_hz` (Hz).
        FSwHz = "f_sw_hz",
        /// Dead time of each leg `dead_time_s` (s): no loss, a voltage error the controller
        /// compensates and the temperature estimator allows for ([`InverterParams::voltage_error_v`]).
        DeadTimeS = "dead_time_s",
    }
}

impl InverterParam {
    /// The SI unit.
    pub const fn unit(self) -> &'static str {
        match self {
            InverterParam::Vce0V | InverterParam::ESwRefV => "V",
            InverterParam::ROnOhm => "ohm",
            InverterParam::ESwJ => "J",
            InverterParam::ESwRefA => "A",
            InverterParam::FSwHz => "Hz",
            InverterParam::DeadTimeS => "s",
        }
    }

    /// One line on what it is, with its default (ASCII, for file comments and Python docs).
    pub const fn doc(self) -> &'static str {
        match self {
            InverterParam::Vce0V => {
                "threshold voltage of switch and diode (default 1.5 V; a MOSFET inverter: 0)"
            }
            InverterParam::ROnOhm => "slope resistance of switch and diode (default 0)",
            InverterParam::ESwJ => {
                "switching energy per pulse, turn-on + turn-off + recovery (default 4 mJ)"
            }
            InverterParam::ESwRefA => {
                "current at which e_sw_j is given (default: the motor's i_max)"
            }
            InverterParam::ESwRefV => {
                "DC voltage at which e_sw_j is given (default: the motor's vdc)"
            }
            InverterParam::FSwHz => "switching frequency (default 8 kHz)",
            InverterParam::DeadTimeS => {
                "dead time of each leg: a voltage error, no loss (default 2 us)"
            }
        }
    }

    /// What values it accepts.
    pub const fn rule(self) -> Rule {
        match self {
            InverterParam::Vce0V
            | InverterParam::ROnOhm
            | InverterParam::ESwJ
            | InverterParam::DeadTimeS => Rule::NonNegative,
            InverterParam::ESwRefA | InverterParam::ESwRefV | InverterParam::FSwHz => {
                Rule::Positive
            }
        }
    }
}

/// The inverter's constants (SI). [`InverterParams::for_rating`] gives the defaults: the
/// simulator's constants of before (1.5 V, 4 mJ per pulse, 8 kHz) with the pulse energy
/// given at the motor's current limit and DC link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverterParams {
    /// Threshold voltage of switch and diode (V).
    pub vce0_v: f64,
    /// Slope resistance of switch and diode (Ω).
    pub r_on_ohm: f64,
    /// Switching energy per pulse at `e_sw_ref_a`, `e_sw_ref_v` (J).
    pub e_sw_j: f64,
    /// Current of `e_sw_j` (A).
    pub e_sw_ref_a: f64,
    /// DC voltage of `e_sw_j` (V).
    pub e_sw_ref_v: f64,
    /// Switching frequency (Hz).
    pub f_sw_hz: f64,
    /// Dead time of each leg (s).
    pub dead_time_s: f64,
    /// The loss model.
    pub model: InverterModel,
}

/// The dead time of [`InverterParams::for_rating`] (s).
pub const DEFAULT_DEAD_TIME_S: f64 = 2e-6;

/// The inverter's loss at one operating point (W).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InverterLoss {
    /// Conduction loss of one switch (averaged model; the paper's: all conduction / 6).
    pub switch_conduction_w: f64,
    /// Conduction loss of one diode (averaged model; the paper's: 0).
    pub diode_conduction_w: f64,
    /// Switching loss of the whole inverter.
    pub switching_w: f64,
    /// The whole inverter: six switches, six diodes and the switching loss.
    pub total_w: f64,
}

impl InverterParams {
    /// The defaults for a drive of current limit `i_max_a` and DC link `vdc_v`: 1.5 V, 0 Ω,
    /// 4 mJ per pulse at `i_max_a` and `vdc_v`, 8 kHz, 2 µs dead time, averaged model.
    pub const fn for_rating(i_max_a: f64, vdc_v: f64) -> InverterParams {
        InverterParams {
            vce0_v: 1.5,
            r_on_ohm: 0.0,
            e_sw_j: 4e-3,
            e_sw_ref_a: i_max_a,
            e_sw_ref_v: vdc_v,
            f_sw_hz: 8e3,
            dead_time_s: DEFAULT_DEAD_TIME_S,
            model: InverterModel::Averaged,
        }
    }

    /// The value of `param`.
    pub fn get(&self, param: InverterParam) -> f64 {
        match param {
            InverterParam::Vce0V => self.vce0_v,
            InverterParam::ROnOhm => self.r_on_ohm,
            InverterParam::ESwJ => self.e_sw_j,
            InverterParam::ESwRefA => self.e_sw_ref_a,
            InverterParam::ESwRefV => self.e_sw_ref_v,
            InverterParam::FSwHz => self.f_sw_hz,
            InverterParam::DeadTimeS => self.dead_time_s,
        }
    }

    /// Set `param` to `value` (validation is [`Self::first_rejected`]'s).
    pub fn set(&mut self, param: InverterParam, value: f64) {
        *match param {
            InverterParam::Vce0V => &mut self.vce0_v,
            InverterParam::ROnOhm => &mut self.r_on_ohm,
            InverterParam::ESwJ => &mut self.e_sw_j,
            InverterParam::ESwRefA => &mut self.e_sw_ref_a,
            InverterParam::ESwRefV => &mut self.e_sw_ref_v,
            InverterParam::FSwHz => &mut self.f_sw_hz,
            InverterParam::DeadTimeS => &mut self.dead_time_s,
        } = value;
    }

    /// The first parameter (in [`InverterParam::ALL`] order) its rule refuses, with its value.
    pub fn first_rejected(&self) -> Option<(InverterParam, f64)> {
        InverterParam::ALL
            .iter()
            .map(|&p| (p, self.get(p)))
            .find(|&(p, v)| !p.rule().admits(v))
    }

    /// `(a, b, c)` of `P_inv = c + a·Î + b·Î²` (W) at DC link `vdc` (V): the whole inverter's
    /// loss as a function of the peak current `Î` (module docs).
    pub fn coefficients(&self, vdc: f64) -> (f64, f64, f64) {
        let pi = core::f64::consts::PI;
        match self.model {
            InverterModel::Averaged => {
                let per_amp =
                    self.f_sw_hz * self.e_sw_j * (vdc.max(0.0) / self.e_sw_ref_v) / self.e_sw_ref_a;
                (6.0 / pi * (self.vce0_v + per_amp), 1.5 * self.r_on_ohm, 0.0)
            }
            InverterModel::Paper => (12.0 / pi * self.vce0_v, 0.0, self.e_sw_j * self.f_sw_hz),
        }
    }

    /// The mean voltage error of one phase (V) at DC link `vdc` (V) and phase current `i_a`
    /// (A): dead time `t_d·f_sw·Vdc` plus the conducting device's drop `vce0 + r_on·|i|`,
    /// against the current's sign. With the sign of three sinusoidal phase currents, its
    /// fundamental in dq is `(4/π)` times that along the current vector.
    pub fn voltage_error_v(&self, vdc: f64, i_a: f64) -> f64 {
        self.dead_time_s * self.f_sw_hz * vdc.max(0.0) + self.vce0_v + self.r_on_ohm * i_a.abs()
    }

    /// The whole inverter's loss (W) at peak phase current `i_peak_a` (A) and DC link `vdc`
    /// (V). Independent of modulation index and power factor (module docs).
    pub fn loss_w(&self, i_peak_a: f64, vdc: f64) -> f64 {
        let (a, b, c) = self.coefficients(vdc);
        let i = i_peak_a.abs();
        c + a * i + b * i * i
    }

    /// The loss per device and in total (W) at peak phase current `i_peak_a` (A), DC link
    /// `vdc` (V), modulation index `m = û/(Vdc/2)` and power factor `cos_phi` (module docs).
    pub fn loss(&self, i_peak_a: f64, vdc: f64, m: f64, cos_phi: f64) -> InverterLoss {
        let pi = core::f64::consts::PI;
        let i = i_peak_a.abs();
        let (v0, r) = (self.vce0_v, self.r_on_ohm);
        let total_w = self.loss_w(i, vdc);
        match self.model {
            InverterModel::Averaged => {
                let mc = m * cos_phi;
                let sw = v0 * i * (0.5 / pi + mc / 8.0) + r * i * i * (0.125 + mc / (3.0 * pi));
                let di = v0 * i * (0.5 / pi - mc / 8.0) + r * i * i * (0.125 - mc / (3.0 * pi));
                InverterLoss {
                    switch_conduction_w: sw,
                    diode_conduction_w: di,
                    switching_w: total_w - 6.0 * (sw + di),
                    total_w,
                }
            }
            InverterModel::Paper => InverterLoss {
                switch_conduction_w: 2.0 / pi * v0 * i,
                diode_conduction_w: 0.0,
                switching_w: self.e_sw_j * self.f_sw_hz,
                total_w,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A numerical average over one fundamental period of carrier-based sinusoidal PWM: in
    /// each of `pulses` carrier periods the upper switch conducts for the duty
    /// `½(1 + M·sin θ)`, the lower diode for the rest when the current is positive (and the
    /// mirror for negative current); each period switches once at its current.
    fn pwm_average(inv: &InverterParams, i_peak: f64, vdc: f64, m: f64, phi: f64) -> [f64; 3] {
        let pulses = 20_000;
        let (mut sw, mut di, mut switching) = (0.0, 0.0, 0.0);
        for k in 0..pulses {
            let theta = 2.0 * core::f64::consts::PI * (k as f64 + 0.5) / pulses as f64;
            let i = i_peak * (theta - phi).sin();
            let duty = 0.5 * (1.0 + m * theta.sin());
            let drop = inv.vce0_v * i.abs() + inv.r_on_ohm * i * i;
            // Upper switch and lower diode carry a positive current.
            if i > 0.0 {
                sw += duty * drop;
                di += (1.0 - duty) * drop;
            }
            let e = inv.e_sw_j * (i.abs() / inv.e_sw_ref_a) * (vdc / inv.e_sw_ref_v);
            switching += e * inv.f_sw_hz;
        }
        let n = pulses as f64;
        // One phase leg's switching times three phases.
        [sw / n, di / n, 3.0 * switching / n]
    }

    #[test]
    fn the_averaged_model_matches_a_numerical_pwm_average_per_switch_and_diode() {
        let inv = InverterParams {
            r_on_ohm: 2.5e-3,
            ..InverterParams::for_rating(400.0, 300.0)
        };
        for (i, vdc, m, phi) in [
            (300.0, 300.0, 0.9, 0.3),
            (50.0, 250.0, 0.2, 1.2),
            (400.0, 400.0, 1.0, -0.4),
            (120.0, 300.0, 0.6, 2.5),
        ] {
            let num = pwm_average(&inv, i, vdc, m, phi);
            let model = inv.loss(i, vdc, m, phi.cos());
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(
                rel(model.switch_conduction_w, num[0]) < 0.01,
                "{model:?} vs {num:?}"
            );
            assert!(
                rel(model.diode_conduction_w, num[1]) < 0.01,
                "{model:?} vs {num:?}"
            );
            assert!(
                rel(model.switching_w, num[2]) < 0.01,
                "{model:?} vs {num:?}"
            );
            let total = 6.0 * (num[0] + num[1]) + num[2];
            assert!(rel(inv.loss_w(i, vdc), total) < 0.01);
        }
    }

    #[test]
    fn the_paper_model_is_the_simulators_old_formula() {
        let inv = InverterParams {
            model: InverterModel::Paper,
            ..InverterParams::for_rating(400.0, 240.0)
        };
        let want = 6.0 * (2.0 / core::f64::consts::PI) * 1.5 * 250.0 + 4e-3 * 8e3;
        assert!((inv.loss_w(250.0, 240.0) - want).abs() < 1e-9);
    }

    #[test]
    fn a_bad_value_is_named() {
        let inv = InverterParams {
            f_sw_hz: 0.0,
            ..InverterParams::for_rating(400.0, 240.0)
        };
        assert_eq!(inv.first_rejected(), Some((InverterParam::FSwHz, 0.0)));
        let bad = InverterParams {
            vce0_v: f64::NAN,
            ..inv
        };
        assert_eq!(
            bad.first_rejected().map(|r| r.0),
            Some(InverterParam::Vce0V)
        );
    }
}

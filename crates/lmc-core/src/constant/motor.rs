//! The validated motor (paper Tables 1 and 2) and its steady-state model of eqs. 3–4 and
//! 10; the parameters themselves are [`crate::params`].
use crate::constant::loss::LossCoefficients;
use crate::constant::machine::Machine;
use crate::drive::VoltageModel;
use crate::error::{ParamError, ParamProblem};
use crate::operating_point::LossBreakdown;
use crate::params::{MotorParams, Param};
use crate::rule::Rule;
use crate::temperature::{self, TemperatureError, Temperatures, Which};
#[allow(unused_imports)]
use num_traits::Float;

/// A validated motor: every parameter finite and physical, `Ld ≤ Lq`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    p: MotorParams,
}

/// Check `value` of `param` against its [`Rule`].
fn check(param: Param, value: f64) -> Result<(), ParamError> {
    let problem = match param.rule() {
        _ if !value.is_finite() => Some(ParamProblem::NotFinite),
        Rule::Positive if value <= 0.0 => Some(ParamProblem::NotPositive),
        Rule::NonNegative if value < 0.0 => Some(ParamProblem::Negative),
        Rule::EvenCount if value < 2.0 || value % 2.0 != 0.0 => {
            Some(ParamProblem::NotEvenPoleCount)
        }
        Rule::Range { min, max } if !(min..=max).contains(&value) => {
            Some(ParamProblem::OutOfRange { min, max })
        }
        Rule::HalfOpen { min, max } if !(min..max).contains(&value) => {
            Some(ParamProblem::OutOfHalfOpenRange { min, max })
        }
        _ => None,
    };
    match problem {
        Some(problem) => Err(ParamError {
            param,
            value,
            problem,
        }),
        None => Ok(()),
    }
}

impl Motor {
    /// Validate `params`: each parameter against its [`Param::rule`] (errors name the first
    /// bad one, in [`Param::ALL`] order), then `Ld ≤ Lq`.
    pub fn new(params: MotorParams) -> Result<Motor, ParamError> {
        match Motor::problems(&params).next() {
            Some(e) => Err(e),
            None => Ok(Motor { p: params }),
        }
    }

    /// Every rule `params` breaks, in [`Param::ALL`] order, then `Ld ≤ Lq` (what a motor file
    /// reports all at once; [`Motor::new`] stops at the first).
    pub fn problems(params: &MotorParams) -> impl Iterator<Item = ParamError> + '_ {
        let rules = Param::ALL
            .iter()
            .filter_map(|&param| check(param, params.get(param)).err());
        let saliency = (params.ld > params.lq).then_some(ParamError {
            param: Param::Ld,
            value: params.ld,
            problem: ParamProblem::LdGreaterThanLq { lq: params.lq },
        });
        rules.chain(saliency)
    }

    /// The paper's motor ([`MotorParams::PAPER`]).
    pub fn paper() -> Motor {
        Motor {
            p: MotorParams::PAPER,
        }
    }

    /// The validated parameters.
    pub fn params(&self) -> &MotorParams {
        &self.p
    }

    /// The same motor with another voltage model.
    pub fn with_voltage_model(mut self, model: VoltageModel) -> Motor {
        self.p.drive.voltage_model = model;
        self
    }

    /// The electrical constants (torque constant 3p/4, ψm, Ld, Lq, Imax) in f64.
    pub fn machine(&self) -> Machine<f64> {
        Machine {
            torque_const: crate::conventions::torque_const(self.p.drive.poles),
            psi_m: self.p.psi_m,
            ld: self.p.ld,
            lq: self.p.lq,
            i_max: self.p.drive.i_max,
        }
    }

    /// Electrical speed ω (rad/s) at `speed_rpm` (see [`crate::conventions`]).
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        self.p.drive.omega(speed_rpm)
    }

    /// Largest peak phase voltage `Vdc/√3` (V).
    pub fn vmax(&self, vdc: f64) -> f64 {
        self.p.drive.vmax(vdc)
    }

    /// Steady-state dq voltages (V) at currents `(id, iq)` (A) and electrical speed `omega`
    /// (rad/s): eqs. 3–4, plus `rs·i` with [`VoltageModel::WithOhmicDrop`].
    pub fn steady_state_voltage(&self, id: f64, iq: f64, omega: f64) -> (f64, f64) {
        let m = self.machine();
        self.p
            .drive
            .voltage_v((m.flux_d(id), m.flux_q(iq)), id, iq, omega)
    }

    /// `vd² + vq²` (V²), the left side of eq. 10.
    pub fn voltage_sq(&self, id: f64, iq: f64, omega: f64) -> f64 {
        let (vd, vq) = self.steady_state_voltage(id, iq, omega);
        vd * vd + vq * vq
    }

    /// Loss coefficients k1…k4 of eq. 9 at electrical speed `omega` (rad/s).
    pub fn loss_coefficients(&self, omega: f64) -> LossCoefficients<f64> {
        LossCoefficients::new(&self.p, omega)
    }

    /// Loss breakdown (W) at currents `(id, iq)` (A) and electrical speed `omega` (rad/s),
    /// eqs. 6–8.
    pub fn loss(&self, id: f64, iq: f64, omega: f64) -> LossBreakdown {
        LossBreakdown::new(&self.p, id, iq, omega)
    }
}

impl crate::model::AtTemperature for Motor {
    type Model = Motor;
    type Error = TemperatureError;

    fn magnet_range_c(&self) -> (f64, f64) {
        temperature::linear_range_c(self.p.psi_m_temp_coeff, self.p.drive.temp_ref_c)
    }

    /// `ψm(θm) = ψm·(1 + psi_m_temp_coeff·(θm − temp_ref_c))`, `rs(θw)` likewise
    /// ([`crate::temperature`]); everything else unchanged. At `temp_ref_c` the same motor.
    fn at_temperature(&self, t: Temperatures) -> Result<Motor, TemperatureError> {
        let p = &self.p;
        let magnet = temperature::check(Which::Magnet, t.magnet_c, self.magnet_range_c())?;
        let drive = temperature::drive_at_winding(&p.drive, t.winding_c)?;
        let psi_m =
            p.psi_m * temperature::linear_factor(p.psi_m_temp_coeff, magnet, p.drive.temp_ref_c);
        Ok(Motor {
            p: MotorParams { psi_m, drive, ..*p },
        })
    }
}

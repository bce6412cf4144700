//! Validated motor parameters (paper Tables 1 and 2) and the steady-state model of
//! eqs. 3–4 and 10 that depends on them.
use crate::conventions::{electrical_speed_rad_s, vmax_from_vdc};
use crate::error::{ParamError, ParamProblem};
use crate::loss::{LossBreakdown, LossCoefficients};
use crate::machine::Machine;
#[allow(unused_imports)]
use num_traits::Float;

/// Which steady-state voltage the voltage limit (eq. 10) uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VoltageModel {
    /// The paper's eqs. 3–4: `vd = −ω·Lq·iq`, `vq = ω·(Ld·id + ψm)`; the ohmic drop is
    /// neglected, so the limit is an ellipse in the current plane (eq. 11).
    #[default]
    NoOhmicDrop,
    /// `vd = rs·id − ω·Lq·iq`, `vq = rs·iq + ω·(Ld·id + ψm)`, as femagtools and
    /// MathWorks' tools use. Costs 1–2 % of torque in field weakening. Only the exact
    /// solver honours it; the per-tick run-time correction always uses the ellipse.
    WithOhmicDrop,
}

/// A motor parameter, named as in the TOML files and the Python keyword arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Param {
    /// d-axis inductance `ld` (H).
    Ld,
    /// q-axis inductance `lq` (H).
    Lq,
    /// Stator phase resistance `rs` (Ω).
    Rs,
    /// Permanent-magnet flux linkage `psi_m` (Wb, peak).
    PsiM,
    /// Number of poles `poles` (not pole pairs).
    Poles,
    /// Current limit `i_max` (A, peak).
    IMax,
    /// Largest DC-link voltage `vdc` (V) the tables are made for.
    Vdc,
    /// Iron-loss coefficient `c_fe` of eq. 7 (W/(Wb²·(rad/s)^γ)).
    CFe,
    /// Stray-loss coefficient `c_str` of eq. 8 (W/(A²·(rad/s)²)).
    CStr,
    /// Iron-loss speed exponent `gamma` of eq. 7.
    Gamma,
    /// Maximum mechanical speed `rpm_max` (rpm).
    RpmMax,
}

impl Param {
    /// The key used in motor TOML files and as Python keyword.
    pub const fn name(self) -> &'static str {
        match self {
            Param::Ld => "ld",
            Param::Lq => "lq",
            Param::Rs => "rs",
            Param::PsiM => "psi_m",
            Param::Poles => "poles",
            Param::IMax => "i_max",
            Param::Vdc => "vdc",
            Param::CFe => "c_fe",
            Param::CStr => "c_str",
            Param::Gamma => "gamma",
            Param::RpmMax => "rpm_max",
        }
    }

    /// The SI unit of the parameter, for messages.
    pub const fn unit(self) -> &'static str {
        match self {
            Param::Ld | Param::Lq => "H",
            Param::Rs => "ohm",
            Param::PsiM => "Wb",
            Param::Poles | Param::Gamma => "",
            Param::IMax => "A",
            Param::Vdc => "V",
            Param::CFe => "W/(Wb^2 (rad/s)^gamma)",
            Param::CStr => "W/(A^2 (rad/s)^2)",
            Param::RpmMax => "rpm",
        }
    }
}

/// Raw motor parameters, SI units (see [`crate::conventions`]). Validate them with
/// [`Motor::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorParams {
    /// d-axis inductance Ld (H).
    pub ld: f64,
    /// q-axis inductance Lq (H), `Lq ≥ Ld`.
    pub lq: f64,
    /// Stator phase resistance rs (Ω).
    pub rs: f64,
    /// Magnet flux linkage ψm (Wb).
    pub psi_m: f64,
    /// Number of poles p (even; 6 for the paper's motor).
    pub poles: u32,
    /// Peak current limit Imax (A).
    pub i_max: f64,
    /// Largest DC-link voltage (V); tables are made for it and corrected on line.
    pub vdc: f64,
    /// Iron-loss coefficient c_fe (eq. 7).
    pub c_fe: f64,
    /// Stray-loss coefficient c_str (eq. 8).
    pub c_str: f64,
    /// Iron-loss speed exponent γ (eq. 7; the paper gives 1.5–1.6).
    pub gamma: f64,
    /// Maximum mechanical speed (rpm).
    pub rpm_max: f64,
    /// Voltage model of the voltage limit.
    pub voltage_model: VoltageModel,
}

impl MotorParams {
    /// The paper's FCEV motor: Table 1 (240 V, 400 A, Ld 375 µH, Lq 835 µH, rs 9.5 mΩ,
    /// ψm 0.074 Wb, 6 poles, 11 000 rpm) and Table 2 (c_fe 2.1e-2, c_str 3.0e-8), with
    /// γ = 1.5 (the paper gives 1.5–1.6 and does not say which).
    pub const PAPER: MotorParams = MotorParams {
        ld: 375e-6,
        lq: 835e-6,
        rs: 9.5e-3,
        psi_m: 0.074,
        poles: 6,
        i_max: 400.0,
        vdc: 240.0,
        c_fe: 2.1e-2,
        c_str: 3.0e-8,
        gamma: 1.5,
        rpm_max: 11_000.0,
        voltage_model: VoltageModel::NoOhmicDrop,
    };

    /// The paper's motor with the iron loss the paper quotes from its reference \[10\] (c_fe = 1.5,
    /// γ = 1.6) instead of Table 2's tuned value: here the optimum moves visibly away
    /// from MTPA, as in the paper's Figs. 1 and 8.
    pub const STRONG_IRON_LOSS: MotorParams = MotorParams {
        c_fe: 1.5,
        gamma: 1.6,
        ..MotorParams::PAPER
    };
}

/// A validated motor: every parameter finite and physical, `Ld ≤ Lq`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    p: MotorParams,
}

fn positive(param: Param, v: f64) -> Result<(), ParamError> {
    if !v.is_finite() {
        Err(ParamError {
            param,
            value: v,
            problem: ParamProblem::NotFinite,
        })
    } else if v <= 0.0 {
        Err(ParamError {
            param,
            value: v,
            problem: ParamProblem::NotPositive,
        })
    } else {
        Ok(())
    }
}

fn non_negative(param: Param, v: f64) -> Result<(), ParamError> {
    if !v.is_finite() {
        Err(ParamError {
            param,
            value: v,
            problem: ParamProblem::NotFinite,
        })
    } else if v < 0.0 {
        Err(ParamError {
            param,
            value: v,
            problem: ParamProblem::Negative,
        })
    } else {
        Ok(())
    }
}

/// Accepted range of the iron-loss exponent γ (Steinmetz-type exponents lie in 1–2).
pub const GAMMA_RANGE: (f64, f64) = (0.5, 3.0);

impl Motor {
    /// Validate `params`. Errors name the first bad parameter: non-finite, non-positive
    /// (`ld`, `lq`, `rs`, `psi_m`, `i_max`, `vdc`, `rpm_max`), negative (`c_fe`, `c_str`),
    /// an odd or zero pole count, γ outside [`GAMMA_RANGE`], or `Ld > Lq`.
    pub fn new(params: MotorParams) -> Result<Motor, ParamError> {
        let p = params;
        positive(Param::Ld, p.ld)?;
        positive(Param::Lq, p.lq)?;
        positive(Param::Rs, p.rs)?;
        positive(Param::PsiM, p.psi_m)?;
        if p.poles < 2 || !p.poles.is_multiple_of(2) {
            return Err(ParamError {
                param: Param::Poles,
                value: f64::from(p.poles),
                problem: ParamProblem::NotEvenPoleCount,
            });
        }
        positive(Param::IMax, p.i_max)?;
        positive(Param::Vdc, p.vdc)?;
        non_negative(Param::CFe, p.c_fe)?;
        non_negative(Param::CStr, p.c_str)?;
        if !p.gamma.is_finite() {
            return Err(ParamError {
                param: Param::Gamma,
                value: p.gamma,
                problem: ParamProblem::NotFinite,
            });
        }
        if !(GAMMA_RANGE.0..=GAMMA_RANGE.1).contains(&p.gamma) {
            return Err(ParamError {
                param: Param::Gamma,
                value: p.gamma,
                problem: ParamProblem::OutOfRange {
                    min: GAMMA_RANGE.0,
                    max: GAMMA_RANGE.1,
                },
            });
        }
        positive(Param::RpmMax, p.rpm_max)?;
        if p.ld > p.lq {
            return Err(ParamError {
                param: Param::Ld,
                value: p.ld,
                problem: ParamProblem::LdGreaterThanLq { lq: p.lq },
            });
        }
        Ok(Motor { p })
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
        self.p.voltage_model = model;
        self
    }

    /// The electrical constants (torque constant 3p/4, ψm, Ld, Lq, Imax) in f64.
    pub fn machine(&self) -> Machine<f64> {
        Machine {
            torque_const: 0.75 * f64::from(self.p.poles),
            psi_m: self.p.psi_m,
            ld: self.p.ld,
            lq: self.p.lq,
            i_max: self.p.i_max,
        }
    }

    /// Electrical speed ω (rad/s) at `speed_rpm` (see [`crate::conventions`]).
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        electrical_speed_rad_s(speed_rpm, self.p.poles)
    }

    /// Largest peak phase voltage `Vdc/√3` (V).
    pub fn vmax(&self, vdc: f64) -> f64 {
        vmax_from_vdc(vdc)
    }

    /// Steady-state dq voltages (V) at currents `(id, iq)` (A) and electrical speed `omega`
    /// (rad/s): eqs. 3–4, plus `rs·i` with [`VoltageModel::WithOhmicDrop`].
    pub fn steady_state_voltage(&self, id: f64, iq: f64, omega: f64) -> (f64, f64) {
        let m = self.machine();
        let (mut vd, mut vq) = (-omega * m.flux_q(iq), omega * m.flux_d(id));
        if self.p.voltage_model == VoltageModel::WithOhmicDrop {
            vd += self.p.rs * id;
            vq += self.p.rs * iq;
        }
        (vd, vq)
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

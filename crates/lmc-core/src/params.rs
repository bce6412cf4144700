//! The motor's parameters — the one table of their names, units, meanings and rules —
//! and the raw [`MotorParams`] (validated into a [`crate::Motor`]). TOML files, error
//! messages, the Python constructor, getters and stubs all read this table.
use crate::drive::DriveParams;
use crate::vocabulary;

vocabulary! {
    /// A motor parameter, named as in the TOML files and the Python keyword arguments.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum Param("motor parameter") {
        /// d-axis inductance `ld` (H).
        Ld = "ld",
        /// q-axis inductance `lq` (H).
        Lq = "lq",
        /// Stator phase resistance `rs` (Ω).
        Rs = "rs",
        /// Permanent-magnet flux linkage `psi_m` (Wb, peak).
        PsiM = "psi_m",
        /// Number of poles `poles` (not pole pairs).
        Poles = "poles",
        /// Current limit `i_max` (A, peak).
        IMax = "i_max",
        /// Largest DC-link voltage `vdc` (V) the tables are made for.
        Vdc = "vdc",
        /// Iron-loss coefficient `c_fe` of eq. 7 (W/(Wb²·(rad/s)^γ)).
        CFe = "c_fe",
        /// Stray-loss coefficient `c_str` of eq. 8 (W/(A²·(rad/s)²)).
        CStr = "c_str",
        /// Iron-loss speed exponent `gamma` of eq. 7.
        Gamma = "gamma",
        /// Maximum mechanical speed `rpm_max` (rpm).
        RpmMax = "rpm_max",
        /// Modulation limit `modulation_limit`: Vmax = m·Vdc/√3 (optional, default 1).
        ModulationLimit = "modulation_limit",
        /// Voltage reserve `voltage_reserve` of the current controller (optional, default 0).
        VoltageReserve = "voltage_reserve",
        /// Temperature `temp_ref_c` (°C) that `psi_m` and `rs` are given at (optional, default 20).
        TempRefC = "temp_ref_c",
        /// Relative change of `psi_m` per kelvin of magnet temperature (1/K, optional, default 0).
        PsiMTempCoeff = "psi_m_temp_coeff",
        /// Relative change of `rs` per kelvin of winding temperature (1/K, optional, default copper's 0.00393).
        RsTempCoeff = "rs_temp_coeff",
    }
}

/// What values a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// An even whole number ≥ 2.
    EvenCount,
    /// Finite, within `[min, max]`.
    Range {
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// Finite, within `[min, max)`.
    HalfOpen {
        /// Smallest accepted value.
        min: f64,
        /// The bound it must stay below.
        max: f64,
    },
}

impl Rule {
    /// Whether `value` meets the rule.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Rule::Positive => value > 0.0,
                Rule::NonNegative => value >= 0.0,
                Rule::EvenCount => value >= 2.0 && value % 2.0 == 0.0,
                Rule::Range { min, max } => (min..=max).contains(&value),
                Rule::HalfOpen { min, max } => (min..max).contains(&value),
            }
    }
}

/// What `modulation_limit` accepts: `0.1 ..= 2√3/π` (six-step).
pub const MODULATION_RULE: Rule = Rule::Range {
    min: 0.1,
    max: crate::drive::SIX_STEP_MODULATION,
};

/// What `voltage_reserve` accepts: `0 ≤ r < 0.5`.
pub const RESERVE_RULE: Rule = Rule::HalfOpen { min: 0.0, max: 0.5 };

/// What `temp_ref_c` accepts (°C).
pub const TEMP_REF_RULE: Rule = Rule::Range {
    min: -60.0,
    max: 250.0,
};
/// What `psi_m_temp_coeff` accepts (1/K; NdFeB −0.0009 … −0.0012, ferrite about −0.002).
pub const PSI_M_COEFF_RULE: Rule = Rule::Range {
    min: -0.005,
    max: 0.005,
};
/// What `rs_temp_coeff` accepts (1/K; copper 0.00393, aluminium 0.0040).
pub const RS_COEFF_RULE: Rule = Rule::Range {
    min: 0.0,
    max: 0.01,
};

/// Accepted range of the iron-loss exponent γ (Steinmetz-type exponents lie in 1–2).
pub const GAMMA_RANGE: (f64, f64) = (0.5, 3.0);

impl Param {
    /// The SI unit, for messages and file comments (empty for pure numbers).
    pub const fn unit(self) -> &'static str {
        match self {
            Param::Ld | Param::Lq => "H",
            Param::Rs => "ohm",
            Param::PsiM => "Wb",
            Param::Poles | Param::Gamma | Param::ModulationLimit | Param::VoltageReserve => "",
            Param::TempRefC => "degC",
            Param::PsiMTempCoeff | Param::RsTempCoeff => "1/K",
            Param::IMax => "A",
            Param::Vdc => "V",
            Param::CFe => "W/(Wb^2 (rad/s)^gamma)",
            Param::CStr => "W/(A^2 (rad/s)^2)",
            Param::RpmMax => "rpm",
        }
    }

    /// One line on what the parameter is (ASCII, for file comments and Python docs).
    pub const fn doc(self) -> &'static str {
        match self {
            Param::Ld => "d-axis inductance",
            Param::Lq => "q-axis inductance",
            Param::Rs => "stator phase resistance",
            Param::PsiM => "magnet flux linkage (peak)",
            Param::Poles => "number of poles (not pole pairs)",
            Param::IMax => "peak current limit",
            Param::Vdc => "largest DC-link voltage the table is made for",
            Param::CFe => "iron-loss coefficient, P_fe = c_fe w^gamma (ld^2 + lq^2) (eq. 7)",
            Param::CStr => "stray-loss coefficient, P_str = c_str w^2 i^2 (eq. 8)",
            Param::Gamma => "iron-loss speed exponent (eq. 7)",
            Param::RpmMax => "maximum mechanical speed",
            Param::ModulationLimit => {
                "modulation limit, Vmax = modulation_limit Vdc/sqrt(3) (1 SVPWM, at most 2 sqrt(3)/pi)"
            }
            Param::VoltageReserve => {
                "fraction of Vmax left to the current controller, 0 <= r < 0.5"
            }
            Param::TempRefC => "temperature psi_m and rs are given at",
            Param::PsiMTempCoeff => {
                "psi_m(T) = psi_m (1 + psi_m_temp_coeff (T_magnet - temp_ref_c)); NdFeB about -0.001"
            }
            Param::RsTempCoeff => {
                "rs(T) = rs (1 + rs_temp_coeff (T_winding - temp_ref_c)); copper 0.00393"
            }
        }
    }

    /// What values it accepts.
    pub const fn rule(self) -> Rule {
        match self {
            Param::CFe | Param::CStr => Rule::NonNegative,
            Param::Poles => Rule::EvenCount,
            Param::Gamma => Rule::Range {
                min: GAMMA_RANGE.0,
                max: GAMMA_RANGE.1,
            },
            Param::ModulationLimit => MODULATION_RULE,
            Param::VoltageReserve => RESERVE_RULE,
            Param::TempRefC => TEMP_REF_RULE,
            Param::PsiMTempCoeff => PSI_M_COEFF_RULE,
            Param::RsTempCoeff => RS_COEFF_RULE,
            _ => Rule::Positive,
        }
    }

    /// The value taken when a file or a constructor leaves the parameter out (`None`:
    /// required).
    pub const fn default(self) -> Option<f64> {
        match self {
            Param::ModulationLimit => Some(1.0),
            Param::VoltageReserve => Some(0.0),
            Param::TempRefC => Some(crate::drive::DEFAULT_TEMP_REF_C),
            Param::PsiMTempCoeff => Some(0.0),
            Param::RsTempCoeff => Some(crate::drive::COPPER_RS_TEMP_COEFF),
            _ => None,
        }
    }

    /// Whether the value is a whole number (TOML integer, Python `int`).
    pub const fn is_count(self) -> bool {
        matches!(self.rule(), Rule::EvenCount)
    }
}

/// Raw motor parameters, SI units (see [`crate::conventions`]): the constant-parameter
/// model's own (`Ld`, `Lq`, `ψm`, eq. 7's `c_fe` and `γ`) and the drive's
/// ([`DriveParams`]). Validate them with [`crate::Motor::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorParams {
    /// d-axis inductance Ld (H).
    pub ld: f64,
    /// q-axis inductance Lq (H), `Lq ≥ Ld`.
    pub lq: f64,
    /// Magnet flux linkage ψm (Wb).
    pub psi_m: f64,
    /// Iron-loss coefficient c_fe (eq. 7).
    pub c_fe: f64,
    /// Iron-loss speed exponent γ (eq. 7; the paper gives 1.5–1.6).
    pub gamma: f64,
    /// Relative change of ψm per kelvin of magnet temperature (1/K; NdFeB about −0.001):
    /// `ψm(θm) = ψm·(1 + psi_m_temp_coeff·(θm − temp_ref_c))` ([`crate::temperature`]).
    pub psi_m_temp_coeff: f64,
    /// The drive's constants (poles, rs, i_max, vdc, rpm_max, c_str, voltage model).
    pub drive: DriveParams,
}

impl MotorParams {
    /// The paper's FCEV motor: Table 1 (240 V, 400 A, Ld 375 µH, Lq 835 µH, rs 9.5 mΩ,
    /// ψm 0.074 Wb, 6 poles, 11 000 rpm) and Table 2 (c_fe 2.1e-2, c_str 3.0e-8), with
    /// γ = 1.5 (the paper gives 1.5–1.6 and does not say which).
    pub const PAPER: MotorParams = MotorParams {
        ld: 375e-6,
        lq: 835e-6,
        psi_m: 0.074,
        c_fe: 2.1e-2,
        gamma: 1.5,
        psi_m_temp_coeff: 0.0,
        drive: DriveParams::PAPER,
    };

    /// The paper's motor with the iron loss the paper quotes from its reference \[10\] (c_fe = 1.5,
    /// γ = 1.6) instead of Table 2's tuned value: here the optimum moves visibly away
    /// from MTPA, as in the paper's Figs. 1 and 8.
    pub const STRONG_IRON_LOSS: MotorParams = MotorParams {
        c_fe: 1.5,
        gamma: 1.6,
        ..MotorParams::PAPER
    };

    /// The value of `param` (`poles` as a float).
    pub fn get(&self, param: Param) -> f64 {
        match param {
            Param::Ld => self.ld,
            Param::Lq => self.lq,
            Param::PsiM => self.psi_m,
            Param::CFe => self.c_fe,
            Param::Gamma => self.gamma,
            Param::Rs => self.drive.rs,
            Param::Poles => f64::from(self.drive.poles),
            Param::IMax => self.drive.i_max,
            Param::Vdc => self.drive.vdc,
            Param::CStr => self.drive.c_str,
            Param::RpmMax => self.drive.rpm_max,
            Param::ModulationLimit => self.drive.modulation_limit,
            Param::VoltageReserve => self.drive.voltage_reserve,
            Param::TempRefC => self.drive.temp_ref_c,
            Param::PsiMTempCoeff => self.psi_m_temp_coeff,
            Param::RsTempCoeff => self.drive.rs_temp_coeff,
        }
    }

    /// Set `param` to `value`. `poles` takes whole numbers in `0 ..= u32::MAX`; others are
    /// stored as given (validation is [`crate::Motor::new`]'s). Returns `false` (and
    /// changes nothing) for a `poles` value that is not such a whole number.
    pub fn set(&mut self, param: Param, value: f64) -> bool {
        let slot = match param {
            Param::Ld => &mut self.ld,
            Param::Lq => &mut self.lq,
            Param::Rs => &mut self.drive.rs,
            Param::PsiM => &mut self.psi_m,
            Param::Poles => {
                let whole = value >= 0.0 && value <= f64::from(u32::MAX) && value % 1.0 == 0.0;
                if whole {
                    self.drive.poles = value as u32;
                }
                return whole;
            }
            Param::IMax => &mut self.drive.i_max,
            Param::Vdc => &mut self.drive.vdc,
            Param::CFe => &mut self.c_fe,
            Param::CStr => &mut self.drive.c_str,
            Param::Gamma => &mut self.gamma,
            Param::RpmMax => &mut self.drive.rpm_max,
            Param::ModulationLimit => &mut self.drive.modulation_limit,
            Param::VoltageReserve => &mut self.drive.voltage_reserve,
            Param::TempRefC => &mut self.drive.temp_ref_c,
            Param::PsiMTempCoeff => &mut self.psi_m_temp_coeff,
            Param::RsTempCoeff => &mut self.drive.rs_temp_coeff,
        };
        *slot = value;
        true
    }
}

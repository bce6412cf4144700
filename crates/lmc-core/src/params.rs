//! The constant-parameter motor's parameters — the one table of their names, units, meanings
//! and rules: its own keys here, the keys both kinds share in [`crate::drive::DriveParam`] —
//! and the raw [`MotorParams`] (validated into a [`crate::Motor`]). TOML files, error
//! messages, the Python constructor, getters and stubs all read this table.
use crate::drive::{DriveParam, DriveParams};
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

pub use crate::rule::{
    GAMMA_RANGE, GAMMA_RULE, MODULATION_RULE, PSI_M_COEFF_RULE, RESERVE_RULE, RS_COEFF_RULE, Rule,
    TEMP_REF_RULE,
};

impl Param {
    /// The drive parameter this key is, if it is one of the keys both kinds share (its unit,
    /// doc, rule and default are then [`DriveParam`]'s).
    pub const fn drive(self) -> Option<DriveParam> {
        Some(match self {
            Param::Rs => DriveParam::Rs,
            Param::Poles => DriveParam::Poles,
            Param::IMax => DriveParam::IMax,
            Param::Vdc => DriveParam::Vdc,
            Param::CStr => DriveParam::CStr,
            Param::RpmMax => DriveParam::RpmMax,
            Param::ModulationLimit => DriveParam::ModulationLimit,
            Param::VoltageReserve => DriveParam::VoltageReserve,
            Param::TempRefC => DriveParam::TempRefC,
            Param::RsTempCoeff => DriveParam::RsTempCoeff,
            Param::Ld | Param::Lq | Param::PsiM | Param::CFe | Param::Gamma => return None,
            Param::PsiMTempCoeff => return None,
        })
    }

    /// The SI unit, for messages and file comments (empty for pure numbers).
    pub const fn unit(self) -> &'static str {
        match self.drive() {
            Some(d) => d.unit(),
            None => match self {
                Param::Ld | Param::Lq => "H",
                Param::PsiM => "Wb",
                Param::PsiMTempCoeff => "1/K",
                Param::CFe => "W/(Wb^2 (rad/s)^gamma)",
                _ => "",
            },
        }
    }

    /// One line on what the parameter is (ASCII, for file comments and Python docs).
    pub const fn doc(self) -> &'static str {
        match self.drive() {
            Some(d) => d.doc(),
            None => match self {
                Param::Ld => "d-axis inductance",
                Param::Lq => "q-axis inductance",
                Param::PsiM => "magnet flux linkage (peak)",
                Param::CFe => "iron-loss coefficient, P_fe = c_fe w^gamma (ld^2 + lq^2) (eq. 7)",
                Param::Gamma => "iron-loss speed exponent (eq. 7)",
                Param::PsiMTempCoeff => {
                    "psi_m(T) = psi_m (1 + psi_m_temp_coeff (T_magnet - temp_ref_c)); NdFeB about -0.001"
                }
                _ => "", // a drive key: answered above
            },
        }
    }

    /// What values it accepts.
    pub const fn rule(self) -> Rule {
        match self.drive() {
            Some(d) => d.rule(),
            None => match self {
                Param::CFe => Rule::NonNegative,
                Param::Gamma => GAMMA_RULE,
                Param::PsiMTempCoeff => PSI_M_COEFF_RULE,
                _ => Rule::Positive,
            },
        }
    }

    /// The value taken when a file or a constructor leaves the parameter out (`None`:
    /// required).
    pub const fn default(self) -> Option<f64> {
        match self.drive() {
            Some(d) => d.default(),
            None => match self {
                Param::PsiMTempCoeff => Some(0.0),
                _ => None,
            },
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
        match (param, param.drive()) {
            (_, Some(d)) => self.drive.get(d),
            (Param::Ld, _) => self.ld,
            (Param::Lq, _) => self.lq,
            (Param::PsiM, _) => self.psi_m,
            (Param::CFe, _) => self.c_fe,
            (Param::Gamma, _) => self.gamma,
            (Param::PsiMTempCoeff, _) => self.psi_m_temp_coeff,
            (_, None) => f64::NAN, // every other key is a drive key
        }
    }

    /// Set `param` to `value`. `poles` takes whole numbers in `0 ..= u32::MAX`; others are
    /// stored as given (validation is [`crate::Motor::new`]'s). Returns `false` (and
    /// changes nothing) for a `poles` value that is not such a whole number.
    pub fn set(&mut self, param: Param, value: f64) -> bool {
        let slot = match (param, param.drive()) {
            (_, Some(d)) => return self.drive.set(d, value),
            (Param::Ld, _) => &mut self.ld,
            (Param::Lq, _) => &mut self.lq,
            (Param::PsiM, _) => &mut self.psi_m,
            (Param::CFe, _) => &mut self.c_fe,
            (Param::Gamma, _) => &mut self.gamma,
            (Param::PsiMTempCoeff, _) => &mut self.psi_m_temp_coeff,
            (_, None) => return false, // every other key is a drive key
        };
        *slot = value;
        true
    }
}

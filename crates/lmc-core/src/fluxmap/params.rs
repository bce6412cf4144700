//! The flux-map motor's parameters — the one table of their names, units, defaults, rules and
//! meanings, as [`crate::params`] is for the constant-parameter motor: its own keys here, the
//! keys both kinds share in [`crate::drive::DriveParam`] — and how a set of
//! values becomes [`FluxMapParams`]. Motor files (read and written), the Python constructor
//! `Motor.from_flux_map(fm, **kw)` and the Python getters all read this table.
use crate::drive::{DriveParam, DriveParams, VoltageModel};
use crate::error::FluxMapError;
use crate::rule::Rule;
use crate::vocabulary;

/// How the iron loss scales with speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IronLoss {
    /// The map's loss columns, measured at `ref_rpm`, each scaled by `(n/ref_rpm)^exponent`.
    Maps {
        /// Speed of the loss columns (rpm).
        ref_rpm: f64,
        /// Exponents of hysteresis, eddy-current and magnet loss.
        exponents: [f64; 3],
    },
    /// Eq. 7 on the map's flux: `c_fe·|ω|^γ·|ψ|²`.
    Steinmetz {
        /// Coefficient (W/(Wb²·(rad/s)^γ)).
        c_fe: f64,
        /// Speed exponent γ.
        gamma: f64,
    },
}

/// The constants of a flux-map motor (SI, peak amplitudes; see [`crate::conventions`]): its
/// iron-loss model and the drive's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxMapParams {
    /// Iron-loss model.
    pub iron: IronLoss,
    /// The drive's constants (poles, rs, i_max, vdc, rpm_max, c_str, voltage model).
    pub drive: DriveParams,
}

vocabulary! {
    /// A flux-map motor parameter, named as in the TOML files and the Python keywords.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum FluxMapParam("flux-map motor parameter") {
        /// Number of poles `poles` (not pole pairs).
        Poles = "poles",
        /// Stator phase resistance `rs` (Ω).
        Rs = "rs",
        /// Current limit `i_max` (A, peak).
        IMax = "i_max",
        /// Largest DC-link voltage `vdc` (V) the tables are made for.
        Vdc = "vdc",
        /// Maximum mechanical speed `rpm_max` (rpm).
        RpmMax = "rpm_max",
        /// Stray-loss coefficient `c_str` of eq. 8.
        CStr = "c_str",
        /// Speed of the map's loss columns `loss_ref_rpm` (rpm).
        LossRefRpm = "loss_ref_rpm",
        /// Speed exponent of the hysteresis loss column.
        HystExponent = "hyst_exponent",
        /// Speed exponent of the eddy-current loss column.
        EddyExponent = "eddy_exponent",
        /// Speed exponent of the magnet loss column.
        MagnetExponent = "magnet_exponent",
        /// Iron-loss coefficient `c_fe` of eq. 7 on the map's flux (maps without loss columns).
        CFe = "c_fe",
        /// Iron-loss speed exponent `gamma` of eq. 7 (maps without loss columns).
        Gamma = "gamma",
        /// Modulation limit `modulation_limit`: Vmax = m·Vdc/√3 (default 1).
        ModulationLimit = "modulation_limit",
        /// Voltage reserve `voltage_reserve` of the current controller (default 0).
        VoltageReserve = "voltage_reserve",
        /// Winding temperature `temp_ref_c` (°C) that `rs` is given at (default 20).
        TempRefC = "temp_ref_c",
        /// Relative change of `rs` per kelvin of winding temperature (1/K, default 0.00393).
        RsTempCoeff = "rs_temp_coeff",
    }
}

/// Which maps a parameter belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Applies {
    /// Every flux-map motor.
    Always,
    /// Maps with loss columns.
    WithLossColumns,
    /// Maps without loss columns.
    WithoutLossColumns,
}

impl FluxMapParam {
    /// The drive parameter this key is, if it is one of the keys both kinds share (its unit,
    /// doc, rule and default are then [`DriveParam`]'s).
    pub const fn drive(self) -> Option<DriveParam> {
        Some(match self {
            FluxMapParam::Poles => DriveParam::Poles,
            FluxMapParam::Rs => DriveParam::Rs,
            FluxMapParam::IMax => DriveParam::IMax,
            FluxMapParam::Vdc => DriveParam::Vdc,
            FluxMapParam::RpmMax => DriveParam::RpmMax,
            FluxMapParam::CStr => DriveParam::CStr,
            FluxMapParam::ModulationLimit => DriveParam::ModulationLimit,
            FluxMapParam::VoltageReserve => DriveParam::VoltageReserve,
            FluxMapParam::TempRefC => DriveParam::TempRefC,
            FluxMapParam::RsTempCoeff => DriveParam::RsTempCoeff,
            FluxMapParam::LossRefRpm
            | FluxMapParam::HystExponent
            | FluxMapParam::EddyExponent
            | FluxMapParam::MagnetExponent
            | FluxMapParam::CFe
            | FluxMapParam::Gamma => return None,
        })
    }

    /// The key of this kind that is drive parameter `d`.
    pub fn of_drive(d: DriveParam) -> FluxMapParam {
        let mine = FluxMapParam::ALL.iter().find(|p| p.drive() == Some(d));
        mine.copied().unwrap_or(FluxMapParam::Poles) // every drive key is one (tested)
    }

    /// The SI unit (empty for pure numbers).
    pub const fn unit(self) -> &'static str {
        match self.drive() {
            Some(d) => d.unit(),
            None => match self {
                FluxMapParam::LossRefRpm => "rpm",
                FluxMapParam::CFe => "W/(Wb^2 (rad/s)^gamma)",
                _ => "",
            },
        }
    }

    /// One line on what it is (ASCII, for file comments and Python docs).
    pub const fn doc(self) -> &'static str {
        match self.drive() {
            Some(d) => d.doc(),
            None => match self {
                FluxMapParam::LossRefRpm => "speed of the map's loss columns",
                FluxMapParam::HystExponent => "p_hyst scales as (n/loss_ref_rpm)^hyst_exponent",
                FluxMapParam::EddyExponent => "p_eddy scales as (n/loss_ref_rpm)^eddy_exponent",
                FluxMapParam::MagnetExponent => {
                    "p_magnet scales as (n/loss_ref_rpm)^magnet_exponent"
                }
                FluxMapParam::CFe => "iron-loss coefficient, P_fe = c_fe |w|^gamma |psi|^2 (eq. 7)",
                FluxMapParam::Gamma => "iron-loss speed exponent (eq. 7)",
                _ => "", // a drive key: answered above
            },
        }
    }

    /// The value taken when the parameter is not given (`None`: required).
    pub const fn default(self) -> Option<f64> {
        match self.drive() {
            Some(d) => d.default(),
            None => match self {
                FluxMapParam::HystExponent => Some(1.0),
                FluxMapParam::EddyExponent | FluxMapParam::MagnetExponent => Some(2.0),
                _ => None,
            },
        }
    }

    /// What values it accepts (`gamma` as for the constant-parameter motor,
    /// [`crate::rule::GAMMA_RULE`]).
    pub const fn rule(self) -> Rule {
        match self.drive() {
            Some(d) => d.rule(),
            None => match self {
                FluxMapParam::CFe => Rule::NonNegative,
                FluxMapParam::Gamma => crate::rule::GAMMA_RULE,
                _ => Rule::Positive,
            },
        }
    }

    /// Which maps it belongs to.
    pub const fn applies(self) -> Applies {
        match self {
            FluxMapParam::LossRefRpm
            | FluxMapParam::HystExponent
            | FluxMapParam::EddyExponent
            | FluxMapParam::MagnetExponent => Applies::WithLossColumns,
            FluxMapParam::CFe | FluxMapParam::Gamma => Applies::WithoutLossColumns,
            _ => Applies::Always,
        }
    }

    /// Whether it belongs to a map with (`true`) or without loss columns.
    pub fn applies_to(self, has_losses: bool) -> bool {
        match self.applies() {
            Applies::Always => true,
            Applies::WithLossColumns => has_losses,
            Applies::WithoutLossColumns => !has_losses,
        }
    }

    /// Whether the value is a whole number (TOML integer, Python `int`).
    pub const fn is_count(self) -> bool {
        matches!(self.rule(), Rule::EvenCount)
    }
}

impl FluxMapParams {
    /// The value of `param`, `None` where it does not apply to this motor's iron-loss model.
    pub fn get(&self, param: FluxMapParam) -> Option<f64> {
        let d = &self.drive;
        let maps = match self.iron {
            IronLoss::Maps { ref_rpm, exponents } => Some((ref_rpm, exponents)),
            IronLoss::Steinmetz { .. } => None,
        };
        let steinmetz = match self.iron {
            IronLoss::Steinmetz { c_fe, gamma } => Some((c_fe, gamma)),
            IronLoss::Maps { .. } => None,
        };
        if let Some(drive) = param.drive() {
            return Some(d.get(drive));
        }
        match param {
            FluxMapParam::LossRefRpm => maps.map(|m| m.0),
            FluxMapParam::HystExponent => maps.map(|m| m.1[0]),
            FluxMapParam::EddyExponent => maps.map(|m| m.1[1]),
            FluxMapParam::MagnetExponent => maps.map(|m| m.1[2]),
            FluxMapParam::CFe => steinmetz.map(|s| s.0),
            FluxMapParam::Gamma => steinmetz.map(|s| s.1),
            _ => None, // a drive key: answered above
        }
    }

    /// The parameters from the values `value(param)` gives (`None`: not given) for a map with
    /// or without loss columns: defaults filled in, a missing required one, or a required one
    /// of the other iron-loss model (`loss_ref_rpm` without loss columns, `c_fe`, `gamma`
    /// with them), an error naming it. Rules are checked by
    /// [`crate::fluxmap::motor::FluxMapMotor::new`].
    pub fn from_values(
        value: impl Fn(FluxMapParam) -> Option<f64>,
        voltage_model: VoltageModel,
        has_losses: bool,
    ) -> Result<FluxMapParams, FluxMapError> {
        // A parameter of the other iron-loss model is an error, unless it has a default (the
        // loss-column exponents): then it is ignored, as before.
        for &p in FluxMapParam::ALL {
            if value(p).is_some() && !p.applies_to(has_losses) && p.default().is_none() {
                return Err(FluxMapError::ParameterNotForThisMap {
                    name: p.name(),
                    has_losses,
                });
            }
        }
        let get = |p: FluxMapParam| -> Result<f64, FluxMapError> {
            value(p)
                .or(p.default())
                .ok_or(FluxMapError::MissingParameter {
                    name: p.name(),
                    has_losses,
                })
        };
        let poles = get(FluxMapParam::Poles)?;
        if !(poles >= 2.0 && poles <= f64::from(u32::MAX) && poles % 2.0 == 0.0) {
            return Err(FluxMapError::BadParameter {
                name: "poles",
                value: poles,
                rule: Rule::EvenCount,
            });
        }
        let iron = if has_losses {
            IronLoss::Maps {
                ref_rpm: get(FluxMapParam::LossRefRpm)?,
                exponents: [
                    get(FluxMapParam::HystExponent)?,
                    get(FluxMapParam::EddyExponent)?,
                    get(FluxMapParam::MagnetExponent)?,
                ],
            }
        } else {
            IronLoss::Steinmetz {
                c_fe: get(FluxMapParam::CFe)?,
                gamma: get(FluxMapParam::Gamma)?,
            }
        };
        let mut drive = DriveParams {
            voltage_model,
            ..DriveParams::PAPER
        };
        for &d in DriveParam::ALL {
            drive.set(d, get(FluxMapParam::of_drive(d))?); // poles checked above
        }
        drive.inverter = crate::inverter::InverterParams::for_rating(drive.i_max, drive.vdc);
        Ok(FluxMapParams { iron, drive })
    }
}

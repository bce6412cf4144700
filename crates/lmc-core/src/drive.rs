//! The drive constants every machine kind shares: poles, winding resistance, current and
//! voltage limits, speed range, stray loss and the voltage model — one struct embedded in the
//! parameters of each kind ([`crate::MotorParams::drive`],
//! [`crate::fluxmap::params::FluxMapParams::drive`]), so that a constant of the drive is added,
//! read and validated once — and [`DriveParam`], the one parameter table (name, unit, doc,
//! default, rule) of their keys. Each kind's own table ([`crate::Param`],
//! [`crate::fluxmap::params::FluxMapParam`]) holds only the kind's keys and defers the shared
//! ones here.
use crate::conventions::{electrical_speed_rad_s, vmax_from_vdc};
use crate::inverter::InverterParams;
use crate::rule::{self, Rule};
use crate::vocabulary;

vocabulary! {
    /// A drive parameter: a key every machine kind shares, named as in the TOML files and the
    /// Python keyword arguments.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum DriveParam("drive parameter") {
        /// Number of poles `poles` (not pole pairs).
        Poles = "poles",
        /// Stator phase resistance `rs` (Ω) at `temp_ref_c`.
        Rs = "rs",
        /// Current limit `i_max` (A, peak).
        IMax = "i_max",
        /// Largest DC-link voltage `vdc` (V) the tables are made for.
        Vdc = "vdc",
        /// Maximum mechanical speed `rpm_max` (rpm).
        RpmMax = "rpm_max",
        /// Stray-loss coefficient `c_str` of eq. 8 (W/(A²·(rad/s)²), default 0).
        CStr = "c_str",
        /// Modulation limit `modulation_limit`: Vmax = m·Vdc/√3 (default 1).
        ModulationLimit = "modulation_limit",
        /// Voltage reserve `voltage_reserve` of the current controller (default 0).
        VoltageReserve = "voltage_reserve",
        /// Temperature `temp_ref_c` (°C) that `rs` (and a constant motor's `psi_m`) is given at
        /// (default 20).
        TempRefC = "temp_ref_c",
        /// Relative change of `rs` per kelvin of winding temperature (1/K, default copper's 0.00393).
        RsTempCoeff = "rs_temp_coeff",
    }
}

impl DriveParam {
    /// The SI unit, for messages and file comments (empty for pure numbers).
    pub const fn unit(self) -> &'static str {
        match self {
            DriveParam::Poles | DriveParam::ModulationLimit | DriveParam::VoltageReserve => "",
            DriveParam::Rs => "ohm",
            DriveParam::IMax => "A",
            DriveParam::Vdc => "V",
            DriveParam::RpmMax => "rpm",
            DriveParam::CStr => "W/(A^2 (rad/s)^2)",
            DriveParam::TempRefC => "degC",
            DriveParam::RsTempCoeff => "1/K",
        }
    }

    /// One line on what the parameter is (ASCII, for file comments and Python docs).
    pub const fn doc(self) -> &'static str {
        match self {
            DriveParam::Poles => "number of poles (not pole pairs)",
            DriveParam::Rs => "stator phase resistance",
            DriveParam::IMax => "peak current limit",
            DriveParam::Vdc => "largest DC-link voltage the table is made for",
            DriveParam::RpmMax => "maximum mechanical speed",
            DriveParam::CStr => "stray-loss coefficient, P_str = c_str w^2 i^2 (eq. 8)",
            DriveParam::ModulationLimit => {
                "modulation limit, Vmax = modulation_limit Vdc/sqrt(3) (1 SVPWM, at most 2 sqrt(3)/pi)"
            }
            DriveParam::VoltageReserve => {
                "fraction of Vmax left to the current controller, 0 <= r < 0.5"
            }
            DriveParam::TempRefC => "temperature rs (and a constant motor's psi_m) is given at",
            DriveParam::RsTempCoeff => {
                "rs(T) = rs (1 + rs_temp_coeff (T_winding - temp_ref_c)); copper 0.00393"
            }
        }
    }

    /// What values it accepts.
    pub const fn rule(self) -> Rule {
        match self {
            DriveParam::Poles => Rule::EvenCount,
            DriveParam::CStr => Rule::NonNegative,
            DriveParam::ModulationLimit => rule::MODULATION_RULE,
            DriveParam::VoltageReserve => rule::RESERVE_RULE,
            DriveParam::TempRefC => rule::TEMP_REF_RULE,
            DriveParam::RsTempCoeff => rule::RS_COEFF_RULE,
            DriveParam::Rs | DriveParam::IMax | DriveParam::Vdc | DriveParam::RpmMax => {
                Rule::Positive
            }
        }
    }

    /// The value taken when a file or a constructor leaves it out (`None`: required).
    ///
    /// `c_str` defaults to 0 for both kinds: the stray loss of eq. 8 is a refinement few
    /// data sheets give, and a missing term is "not modelled", not an error.
    pub const fn default(self) -> Option<f64> {
        match self {
            DriveParam::CStr => Some(0.0),
            DriveParam::ModulationLimit => Some(1.0),
            DriveParam::VoltageReserve => Some(0.0),
            DriveParam::TempRefC => Some(DEFAULT_TEMP_REF_C),
            DriveParam::RsTempCoeff => Some(COPPER_RS_TEMP_COEFF),
            DriveParam::Poles
            | DriveParam::Rs
            | DriveParam::IMax
            | DriveParam::Vdc
            | DriveParam::RpmMax => None,
        }
    }
}

vocabulary! {
    /// Which steady-state voltage the voltage limit (eq. 10) uses.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub enum VoltageModel("voltage model") {
        /// The paper's eqs. 3–4: `vd = −ω·Lq·iq`, `vq = ω·(Ld·id + ψm)`; the ohmic drop is
        /// neglected, so the limit is an ellipse in the current plane (eq. 11).
        #[default]
        NoOhmicDrop = "no-ohmic-drop",
        /// `vd = rs·id − ω·Lq·iq`, `vq = rs·iq + ω·(Ld·id + ψm)`, as femagtools and
        /// MathWorks' tools use. Costs 1–2 % of torque in field weakening. Only the exact
        /// solver honours it; the per-tick run-time correction always uses the ellipse.
        WithOhmicDrop = "with-ohmic-drop",
    }
}

vocabulary! {
    /// What the loss-minimizing currents minimize.
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
    pub enum Objective("objective") {
        /// Motor + inverter loss ([`crate::inverter`]): what the DC link pays. The default.
        #[default]
        Drive = "drive",
        /// The motor's loss alone (copper + iron + stray, eq. 9): the paper's objective.
        Motor = "motor",
    }
}

/// The drive's constants (SI, peak amplitudes; see [`crate::conventions`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveParams {
    /// Number of poles p (even; 6 for the paper's motor), not pole pairs.
    pub poles: u32,
    /// Stator phase resistance rs (Ω).
    pub rs: f64,
    /// Peak current limit Imax (A).
    pub i_max: f64,
    /// Largest DC-link voltage (V); tables are made for it and corrected on line.
    pub vdc: f64,
    /// Maximum mechanical speed (rpm).
    pub rpm_max: f64,
    /// Stray-loss coefficient c_str (eq. 8, W/(A²·(rad/s)²)).
    pub c_str: f64,
    /// Voltage model of the voltage limit.
    pub voltage_model: VoltageModel,
    /// Modulation limit m: the inverter makes at most `m·Vdc/√3` (1 linear SVPWM, up to
    /// [`SIX_STEP_MODULATION`] with overmodulation to six-step).
    pub modulation_limit: f64,
    /// Fraction r of that voltage left to the current controller (`0 ≤ r < 0.5`): the
    /// optimum may use `(1 − r)·m·Vdc/√3`.
    pub voltage_reserve: f64,
    /// Temperature (°C) the resistance `rs` (and a constant motor's ψm) is given at.
    pub temp_ref_c: f64,
    /// Relative change of `rs` per kelvin of winding temperature (1/K; copper 0.00393):
    /// `rs(θw) = rs·(1 + rs_temp_coeff·(θw − temp_ref_c))` ([`crate::temperature`]).
    pub rs_temp_coeff: f64,
    /// The inverter (its loss; the modulation limit is [`Self::modulation_limit`]).
    pub inverter: InverterParams,
    /// What the solvers and tables minimize.
    pub objective: Objective,
}

/// Default reference temperature (°C) of `rs` and ψm ([`crate::temperature`]).
pub const DEFAULT_TEMP_REF_C: f64 = 20.0;
/// Copper's temperature coefficient of resistance near 20 °C (1/K).
pub const COPPER_RS_TEMP_COEFF: f64 = 0.00393;

pub use crate::conventions::SIX_STEP_MODULATION;

impl DriveParams {
    /// The paper's drive (Table 1: 6 poles, 9.5 mΩ, 400 A, 240 V, 11 000 rpm; Table 2's
    /// c_str 3.0e-8; ohmic drop neglected).
    pub const PAPER: DriveParams = DriveParams {
        poles: 6,
        rs: 9.5e-3,
        i_max: 400.0,
        vdc: 240.0,
        rpm_max: 11_000.0,
        c_str: 3.0e-8,
        voltage_model: VoltageModel::NoOhmicDrop,
        modulation_limit: 1.0,
        voltage_reserve: 0.0,
        temp_ref_c: DEFAULT_TEMP_REF_C,
        rs_temp_coeff: COPPER_RS_TEMP_COEFF,
        inverter: InverterParams::for_rating(400.0, 240.0),
        objective: Objective::Drive,
    };

    /// The value of `param` (`poles` as a float).
    pub fn get(&self, param: DriveParam) -> f64 {
        match param {
            DriveParam::Poles => f64::from(self.poles),
            DriveParam::Rs => self.rs,
            DriveParam::IMax => self.i_max,
            DriveParam::Vdc => self.vdc,
            DriveParam::RpmMax => self.rpm_max,
            DriveParam::CStr => self.c_str,
            DriveParam::ModulationLimit => self.modulation_limit,
            DriveParam::VoltageReserve => self.voltage_reserve,
            DriveParam::TempRefC => self.temp_ref_c,
            DriveParam::RsTempCoeff => self.rs_temp_coeff,
        }
    }

    /// Set `param` to `value`, stored as given (validation is each kind's constructor's);
    /// `poles` takes whole numbers in `0 ..= u32::MAX`. Returns `false` (and changes nothing)
    /// for a `poles` value that is not such a whole number.
    pub fn set(&mut self, param: DriveParam, value: f64) -> bool {
        let slot = match param {
            DriveParam::Poles => {
                let whole = value >= 0.0 && value <= f64::from(u32::MAX) && value % 1.0 == 0.0;
                if whole {
                    self.poles = value as u32;
                }
                return whole;
            }
            DriveParam::Rs => &mut self.rs,
            DriveParam::IMax => &mut self.i_max,
            DriveParam::Vdc => &mut self.vdc,
            DriveParam::RpmMax => &mut self.rpm_max,
            DriveParam::CStr => &mut self.c_str,
            DriveParam::ModulationLimit => &mut self.modulation_limit,
            DriveParam::VoltageReserve => &mut self.voltage_reserve,
            DriveParam::TempRefC => &mut self.temp_ref_c,
            DriveParam::RsTempCoeff => &mut self.rs_temp_coeff,
        };
        *slot = value;
        true
    }

    /// Electrical speed ω (rad/s) at `speed_rpm` (see [`crate::conventions`]).
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        electrical_speed_rad_s(speed_rpm, self.poles)
    }

    /// The voltage the loss-minimizing optimum may use (V, peak phase) at DC-link voltage
    /// `vdc`: `(1 − r)·m·Vdc/√3` ([`Self::voltage_factor`] of [`vmax_from_vdc`]); every
    /// solver, envelope, check and table reads the voltage limit here.
    pub fn vmax(&self, vdc: f64) -> f64 {
        vmax_from_vdc(vdc) * self.voltage_factor()
    }

    /// `(1 − voltage_reserve)·modulation_limit`: the share of `Vdc/√3` the optimum may use.
    pub fn voltage_factor(&self) -> f64 {
        (1.0 - self.voltage_reserve) * self.modulation_limit
    }

    /// The inverter's voltage limit (V, peak phase) at `vdc`: `m·Vdc/√3` (the plant's side;
    /// the reserve is the controller's).
    pub fn inverter_vmax(&self, vdc: f64) -> f64 {
        vmax_from_vdc(vdc) * self.modulation_limit
    }

    /// Steady-state dq voltages (V) from the flux linkages `(ψd, ψq)` (Wb) at currents
    /// `(id, iq)` (A) and electrical speed `omega` (rad/s): `vd = −ω·ψq`, `vq = ω·ψd` (eqs.
    /// 3–4 in flux form), plus `rs·i` with [`VoltageModel::WithOhmicDrop`].
    pub fn voltage_v(&self, flux_wb: (f64, f64), id: f64, iq: f64, omega: f64) -> (f64, f64) {
        let (mut vd, mut vq) = (-omega * flux_wb.1, omega * flux_wb.0);
        if self.voltage_model == VoltageModel::WithOhmicDrop {
            vd += self.rs * id;
            vq += self.rs * iq;
        }
        (vd, vq)
    }

    /// The inverter's loss (W) at currents `(id, iq)` (A, peak) and DC link `vdc` (V).
    pub fn inverter_w(&self, id: f64, iq: f64, vdc: f64) -> f64 {
        self.inverter.loss_w(num_traits::Float::hypot(id, iq), vdc)
    }

    /// `(a, b)` of the objective's inverter term `a·|i| + b·|i|²` at DC link `vdc` (V): the
    /// inverter's ([`InverterParams::coefficients`], its constant dropped) for
    /// [`Objective::Drive`], zero for [`Objective::Motor`].
    pub fn objective_inverter_terms(&self, vdc: f64) -> (f64, f64) {
        match self.objective {
            Objective::Drive => {
                let (a, b, _) = self.inverter.coefficients(vdc);
                (a, b)
            }
            Objective::Motor => (0.0, 0.0),
        }
    }

    /// The objective (W) at `(id, iq)` for motor loss `motor_w` and DC link `vdc`: the motor's
    /// loss, plus the inverter's for [`Objective::Drive`].
    pub fn objective_w(&self, motor_w: f64, id: f64, iq: f64, vdc: f64) -> f64 {
        match self.objective {
            Objective::Drive => motor_w + self.inverter_w(id, iq, vdc),
            Objective::Motor => motor_w,
        }
    }

    /// Copper loss `1.5·rs·|i|²` (eq. 6) and stray loss `c_str·ω²·|i|²` (eq. 8) (W).
    pub fn copper_and_stray_w(&self, id: f64, iq: f64, omega: f64) -> (f64, f64) {
        let i2 = id * id + iq * iq;
        (1.5 * self.rs * i2, self.c_str * omega * omega * i2)
    }
}

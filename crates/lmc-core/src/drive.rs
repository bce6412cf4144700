//! The drive constants every machine kind shares: poles, winding resistance, current and
//! voltage limits, speed range, stray loss and the voltage model — one struct embedded in the
//! parameters of each kind ([`crate::MotorParams::drive`],
//! [`crate::fluxmap::params::FluxMapParams::drive`]), so that a constant of the drive is added,
//! read and validated once.
use crate::conventions::{electrical_speed_rad_s, vmax_from_vdc};
use crate::vocabulary;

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
}

/// Default reference temperature (°C) of `rs` and ψm ([`crate::temperature`]).
pub const DEFAULT_TEMP_REF_C: f64 = 20.0;
/// Copper's temperature coefficient of resistance near 20 °C (1/K).
pub const COPPER_RS_TEMP_COEFF: f64 = 0.00393;

/// Six-step operation's modulation limit `2√3/π`: a peak phase voltage of `(2/π)·Vdc`.
pub const SIX_STEP_MODULATION: f64 = 1.102_657_790_843_584_2;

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
    };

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

    /// Copper loss `1.5·rs·|i|²` (eq. 6) and stray loss `c_str·ω²·|i|²` (eq. 8) (W).
    pub fn copper_and_stray_w(&self, id: f64, iq: f64, omega: f64) -> (f64, f64) {
        let i2 = id * id + iq * iq;
        (1.5 * self.rs * i2, self.c_str * omega * omega * i2)
    }
}

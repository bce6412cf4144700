//! The loss split a motor designer reads first: copper, iron, stray and inverter loss at the
//! corner (peak torque at the base speed, the rated point of a traction drive) and at top
//! speed (its peak torque at `rpm_max`), at the loss-minimizing current and the motor's `vdc`;
//! and the sanity rules that flag a loss model copied from another machine.
//!
//! The rule (a warning, never an error: a measured machine may break it): a fitted term —
//! iron loss (eq. 7, `c_fe`, `gamma`) or stray loss (eq. 8, `c_str`) — larger than a share of
//! the shaft power that no traction motor has:
//! - at the corner, the rated point the coefficients are usually fitted at, more than
//!   [`CORNER_SHARE_MAX`] (8 %): traction motors lose 3–10 % there, all terms together;
//! - at top speed, where eqs. 7–8 extrapolate as ω^γ and ω², more than [`TOP_SHARE_MAX`]
//!   (50 %): a term of half the output power.
//!
//! Calibrated on the documented family of plausible motors ([`crate::family`], 300 seeded
//! motors: at most 2.9 % at the corner, 44 % at top speed, so never warned about) and on the
//! issue's motor that copied the paper's coefficients to 8 poles and 12 000 rpm (stray loss
//! 10.6 % at the corner, 113 % at top speed). The paper's own motor is not warned about,
//! though eq. 8 with Table 2's `c_str` (tuned on measurements up to 6000 rpm) gives 44 % at
//! its 11 000 rpm top speed: the split shows it.
use lmc_core::conventions::RPM_TO_RAD_S;
use lmc_core::{MachineModel, SolveError};

/// The largest share of the shaft power one fitted term (iron, stray) may take at the corner.
pub const CORNER_SHARE_MAX: f64 = 0.08;
/// The largest share of the shaft power one fitted term may take at top speed.
pub const TOP_SHARE_MAX: f64 = 0.5;

/// The loss split at one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LossSplit {
    /// `"corner"` or `"top speed"`.
    pub point: &'static str,
    /// Speed (rpm).
    pub speed_rpm: f64,
    /// Torque (N·m): the envelope's at that speed.
    pub torque_nm: f64,
    /// Shaft power `T·ω_mech` (W).
    pub shaft_w: f64,
    /// Copper loss (W, eq. 6).
    pub copper_w: f64,
    /// Iron loss (W, eq. 7).
    pub iron_w: f64,
    /// Stray loss (W, eq. 8).
    pub stray_w: f64,
    /// Inverter loss (W, the `[inverter]` model).
    pub inverter_w: f64,
}

impl LossSplit {
    /// Drive efficiency `P/(P + motor + inverter loss)`.
    pub fn drive_efficiency(&self) -> f64 {
        let loss = self.copper_w + self.iron_w + self.stray_w + self.inverter_w;
        self.shaft_w / (self.shaft_w + loss)
    }

    /// The largest share of the shaft power a fitted term may take at this point.
    pub fn share_max(&self) -> f64 {
        if self.point == CORNER {
            CORNER_SHARE_MAX
        } else {
            TOP_SHARE_MAX
        }
    }

    /// The rule this point breaks, a sentence per term naming it, its size and the rule.
    pub fn warnings(&self) -> Vec<String> {
        let max = self.share_max();
        [
            ("iron", self.iron_w, "c_fe, gamma (eq. 7)"),
            ("stray", self.stray_w, "c_str (eq. 8)"),
        ]
        .into_iter()
        .filter(|(_, w, _)| *w > max * self.shaft_w)
        .map(|(term, w, keys)| {
            format!(
                "{term} loss {w:.0} W is {:.0} % of the shaft power at the {} ({:.0} rpm, {:.1} N·m, {:.1} kW); no traction motor loses more than {:.0} % there in one term: {keys} belong to another machine or speed range (the guide to the loss coefficients is in docs/file-formats.md; fit them to measurements with tablegen fit)",
                100.0 * w / self.shaft_w,
                self.point,
                self.speed_rpm,
                self.torque_nm,
                self.shaft_w / 1e3,
                100.0 * max
            )
        })
        .collect()
    }
}

/// The corner point's name.
const CORNER: &str = "corner";

/// The split at `speed_rpm` and the envelope's torque there, at the motor's `vdc`.
fn split_at<M: MachineModel>(
    m: &M,
    point: &'static str,
    speed_rpm: f64,
) -> Result<LossSplit, SolveError> {
    let vdc = m.drive().vdc;
    let torque_nm = m.max_torque(speed_rpm, vdc)?.torque_nm;
    let op = m.optimal_current(torque_nm, speed_rpm, vdc)?;
    Ok(LossSplit {
        point,
        speed_rpm,
        torque_nm: op.torque_nm,
        shaft_w: op.torque_nm * speed_rpm * RPM_TO_RAD_S,
        copper_w: op.loss.copper_w,
        iron_w: op.loss.iron_w,
        stray_w: op.loss.stray_w,
        inverter_w: op.inverter_w,
    })
}

/// The base speed (rpm) at the motor's `vdc` ([`lmc_core::rating::base_speed_rpm`]).
pub fn corner_rpm<M: MachineModel>(m: &M) -> Result<f64, SolveError> {
    lmc_core::rating::base_speed_rpm(m, m.drive().vdc)
}

/// The split at the corner and at top speed.
pub fn loss_split<M: MachineModel>(m: &M) -> Result<[LossSplit; 2], SolveError> {
    Ok([
        split_at(m, CORNER, corner_rpm(m)?)?,
        split_at(m, "top speed", m.drive().rpm_max)?,
    ])
}

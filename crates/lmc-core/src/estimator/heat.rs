//! The heat of a slow period: the machine's loss at the period's mean operating point
//! ([`PeriodMeans`]), split onto the thermal network's nodes ([`Heat`]) — what the fusion's
//! process model is heated by.
//!
//! [`PeriodHeat`] is the seam; [`ConstantLoss`] is the constant-parameter machine's loss
//! (paper eqs. 6–8) in f32, the firmware's: copper `1.5·rs(θw)·⟨i²⟩` at the winding estimate,
//! iron `c_fe·|ω̄|^γ·(ψd² + ψq²)` and stray `c_str·ω̄²·⟨i²⟩` at the mean current and speed.
//! Its power is `libm::powf`, the same on host and target, so the firmware's estimate is the
//! host's bit for bit. A flux-map motor's heat comes from its map's loss model on the host
//! (`lmc_io::estimator`).
use super::flux_model::Winding;
use super::observer::PeriodMeans;
use crate::thermal::Heat;

/// The heat of a period at the winding estimate `winding_c` (°C).
pub trait PeriodHeat {
    /// Heat into each node (W); finite for finite means.
    fn heat(&self, m: &PeriodMeans, winding_c: f32) -> Heat<f32>;
}

/// The share of iron + stray loss that heats the magnet ([`crate::thermal::ROTOR_LOSS_SHARE`]).
const ROTOR_SHARE: f32 = crate::thermal::ROTOR_LOSS_SHARE as f32;

/// The constant-parameter loss model in f32 (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantLoss {
    /// d inductance (H).
    pub ld_h: f32,
    /// q inductance (H).
    pub lq_h: f32,
    /// Magnet flux at the reference temperature (Wb).
    pub psi_m_wb: f32,
    /// Iron-loss coefficient (eq. 7).
    pub c_fe: f32,
    /// Iron-loss speed exponent γ.
    pub gamma: f32,
    /// Stray-loss coefficient (eq. 8).
    pub c_str: f32,
    /// The winding.
    pub winding: Winding,
}

impl ConstantLoss {
    /// The constant-parameter motor's loss model in f32.
    pub fn of(p: &crate::MotorParams) -> Self {
        ConstantLoss {
            ld_h: p.ld as f32,
            lq_h: p.lq as f32,
            psi_m_wb: p.psi_m as f32,
            c_fe: p.c_fe as f32,
            gamma: p.gamma as f32,
            c_str: p.drive.c_str as f32,
            winding: Winding::of(&p.drive),
        }
    }
}

impl PeriodHeat for ConstantLoss {
    fn heat(&self, m: &PeriodMeans, winding_c: f32) -> Heat<f32> {
        let w = m.omega_rad_s;
        let rs = self.winding.rs_ohm(winding_c);
        let copper = 1.5 * rs * m.i2_a2;
        let (psi_d, psi_q) = (self.ld_h * m.id_a + self.psi_m_wb, self.lq_h * m.iq_a);
        let iron = self.c_fe * libm::powf(w.abs(), self.gamma) * (psi_d * psi_d + psi_q * psi_q);
        let core = iron + self.c_str * w * w * m.i2_a2;
        Heat {
            winding_w: copper,
            magnet_w: ROTOR_SHARE * core,
            housing_w: (1.0 - ROTOR_SHARE) * core,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LossBreakdown;
    use crate::params::MotorParams;

    #[test]
    fn the_f32_loss_is_the_papers_f64_model() {
        let p = MotorParams::STRONG_IRON_LOSS;
        let l = ConstantLoss::of(&p);
        let (id, iq, w) = (-120.0, 200.0, 1500.0);
        let m = PeriodMeans {
            id_a: id as f32,
            iq_a: iq as f32,
            i2_a2: (id * id + iq * iq) as f32,
            omega_rad_s: w as f32,
            ticks: 1,
        };
        let h = l.heat(&m, p.drive.temp_ref_c as f32);
        let want = LossBreakdown::new(&p, id, iq, w);
        let rel = |a: f32, b: f64| (f64::from(a) - b).abs() / b;
        assert!(rel(h.winding_w, want.copper_w) < 1e-5);
        assert!(rel(h.magnet_w + h.housing_w, want.iron_w + want.stray_w) < 1e-5);
    }
}

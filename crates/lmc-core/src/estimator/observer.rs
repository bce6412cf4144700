//! The flux observer: the magnet temperature the measured voltages imply.
//!
//! The q-axis voltage equation (paper eq. 1) integrated over a slow period T gives the d-axis
//! flux linkage from what a drive knows — measured currents, the voltage it believes reaches
//! the motor (its command less its own dead-time compensation), the electrical speed ω and
//! the winding resistance at the estimated winding temperature:
//!
//! ```text
//!   uq = rs(θw)·iq + ω·ψd + dψq/dt
//!   ⇒ ψd,obs = (Σuq − rs·Σiq)/Σω             (Σ over the period's ticks; Σ dψq/dt·dt = Δψq)
//!   θm,obs = θ̂ + (ψd,obs − ψd(īd, īq, θ̂))/(∂ψd/∂θm)          (one Newton step at θ̂)
//! ```
//!
//! Per tick the observer only sums (bounded, a handful of additions); the slow task turns
//! the sums into an observation. Its variance, from what the drive cannot know exactly:
//!
//! ```text
//!   σu² = σ_noise² + (ε_r·rs·īq)²
//!   σψ² = σu²/ω̄² + (Lq·Δiq/(ω̄·T))²,                        σθ² = σψ²/(∂ψd/∂θm)²
//!   h_U = min(1, i_rms/i_knee)·(īq/i_rms)/(ω̄·∂ψd/∂θm),       σθ,inv = h_U·ΔU
//!   h_L = Ld·īd/(∂ψd/∂θm),                                    σθ,L = h_L·ε_L
//! ```
//!
//! `ΔU` is the inverter's voltage error left after compensation (dead time, device drop):
//! it lies along the current vector (it follows the sign of the phase currents) and fades
//! below the ripple current `i_knee`, so it moves the observation by `h_U` per volt —
//! kept apart ([`Observation::k_per_v`]) for the fusion to estimate; `ε_L` the error of the
//! current's flux (inductance, current-sensor gain), kept apart the same way
//! ([`Observation::k_per_l`]); `ε_r` the resistance error a wrong winding temperature
//! leaves; the `Δiq` term the transient the period's
//! current change `Δiq` leaves in the sum. So the observer is blind where the analysis says
//! it must be: at low speed (σu/ω grows), where |id| is large next to `|∂ψd/∂θm|` (the
//! model error of the current's flux swamps the magnet's), and across a fast current change.
//! A period whose σθ (without the inverter's part) exceeds [`ObserverConfig::blind_sigma_k`],
//! whose mean speed is below [`MIN_OMEGA`], or whose speed changed sign, is blind and observes
//! nothing.
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use crate::sqrt::Sqrt as _;

use super::flux_model::MagnetFlux;

/// What a drive measures and commands at one tick (SI, peak dq, d on the magnet).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Measured d current (A).
    pub id_a: f32,
    /// Measured q current (A).
    pub iq_a: f32,
    /// d voltage applied over the period the currents were sampled in (V): the command of
    /// one tick before, after the drive's dead-time compensation.
    pub ud_v: f32,
    /// q voltage, likewise (V).
    pub uq_v: f32,
    /// Electrical speed ω (rad/s).
    pub omega_rad_s: f32,
}

impl Sample {
    /// One test for all five: a NaN or ±∞ anywhere makes the sum non-finite (so does a sum
    /// beyond f32's range, which no drive's sample reaches; it is skipped too).
    fn is_finite(&self) -> bool {
        (self.id_a + self.iq_a + self.ud_v + self.uq_v + self.omega_rad_s).is_finite()
    }
}

/// How much the observer trusts what it sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverConfig {
    /// ΔU: the inverter's voltage error left after compensation at full current (V, peak
    /// dq) — e.g. `(4/π)·(share·Vdc·t_dead·f_sw + device spread)`.
    pub voltage_error_v: f32,
    /// i_knee: below this current (A) the ripple crosses zero and ΔU fades linearly.
    pub voltage_error_knee_a: f32,
    /// σ_noise: voltage noise and quantisation (V).
    pub voltage_noise_v: f32,
    /// ε_r: relative error of rs (a winding estimate some kelvin off).
    pub resistance_error: f32,
    /// ε_L: relative error of the current's part of ψd.
    pub inductance_error: f32,
    /// A tick with σθ above this (K) is blind.
    pub blind_sigma_k: f32,
}

/// A tick's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seen {
    /// Summed into the period.
    Used,
    /// A NaN or ∞ input: skipped, counted in nothing.
    Skipped,
}

/// The pooled observation of one slow period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// The magnet temperature the voltages imply (°C), taking the inverter's residual as 0.
    pub magnet_c: f32,
    /// Its variance from everything but the inverter's residual (K²).
    pub variance_k2: f32,
    /// h_U = k·(īq/i_rms)/(ω̄·∂ψd/∂θm): how far the observation moves per volt of residual
    /// along the current (K/V; `k` the fade below the ripple current).
    pub k_per_v: f32,
    /// The residual's own variance in it, `(h_U·ΔU)²` (K²).
    pub inverter_variance_k2: f32,
    /// h_L = Ld·īd/(∂ψd/∂θm): how far it moves per unit of relative error of the current's
    /// flux (K).
    pub k_per_l: f32,
    /// The inductance error's own variance in it, `(h_L·ε_L)²` (K²).
    pub inductance_variance_k2: f32,
}

impl Observation {
    /// Everything: the residual and the inductance error unknown (the observer alone).
    pub fn total_variance_k2(&self) -> f32 {
        self.variance_k2 + self.inverter_variance_k2 + self.inductance_variance_k2
    }
}

/// The period's mean operating point, for the loss that heats the thermal network.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PeriodMeans {
    /// Mean d current (A).
    pub id_a: f32,
    /// Mean q current (A).
    pub iq_a: f32,
    /// Mean `id² + iq²` (A²): the copper loss is `1.5·rs·⟨i²⟩`.
    pub i2_a2: f32,
    /// Mean electrical speed (rad/s).
    pub omega_rad_s: f32,
    /// Finite ticks in the period.
    pub ticks: u32,
}

/// The observer's sums over the current slow period.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluxObserver {
    /// Σ id, Σ iq, Σ i², Σ ω, Σ uq, Σ |ω|.
    sums: [f32; 6],
    /// The period's first and last iq (A).
    iq_ends: (f32, f32),
    ticks: u32,
}

/// Below this mean |ω| (rad/s) over a period no voltage tells anything about the flux.
pub const MIN_OMEGA: f32 = 1.0;

impl FluxObserver {
    /// One tick: sums only (bounded work); a non-finite input is skipped.
    pub fn tick(&mut self, s: &Sample) -> Seen {
        if !s.is_finite() {
            return Seen::Skipped;
        }
        if self.ticks == 0 {
            self.iq_ends.0 = s.iq_a;
        }
        let sums = &mut self.sums;
        sums[0] += s.id_a;
        sums[1] += s.iq_a;
        sums[2] += s.id_a * s.id_a + s.iq_a * s.iq_a;
        sums[3] += s.omega_rad_s;
        sums[4] += s.uq_v;
        sums[5] += s.omega_rad_s.abs();
        self.iq_ends.1 = s.iq_a;
        self.ticks += 1;
        Seen::Used
    }

    /// The period's mean operating point so far.
    pub fn means(&self) -> PeriodMeans {
        let n = self.ticks.max(1) as f32;
        PeriodMeans {
            id_a: self.sums[0] / n,
            iq_a: self.sums[1] / n,
            i2_a2: self.sums[2] / n,
            omega_rad_s: self.sums[3] / n,
            ticks: self.ticks,
        }
    }

    /// The period of `period_s` ends: its observation on `model`, linearised at the
    /// estimate `magnet_c` with rs at `winding_c` (`None`: blind, module docs), and its mean
    /// operating point; the sums start again.
    pub fn take<M: MagnetFlux + ?Sized>(
        &mut self,
        model: &M,
        cfg: &ObserverConfig,
        period_s: f32,
        (magnet_c, winding_c): (f32, f32),
    ) -> (Option<Observation>, PeriodMeans) {
        let means = self.means();
        // One sign throughout: then Σ|ω| = |Σω| exactly (the same magnitudes, summed alike).
        let one_sign = self.sums[5] == self.sums[3].abs();
        let turning = one_sign && means.omega_rad_s.abs() >= MIN_OMEGA;
        let at_ok = magnet_c.is_finite() && winding_c.is_finite() && period_s > 0.0;
        let obs = if self.ticks > 0 && turning && at_ok {
            self.observe(model, cfg, &means, period_s, (magnet_c, winding_c))
        } else {
            None
        };
        *self = FluxObserver::default();
        (obs, means)
    }

    fn observe<M: MagnetFlux + ?Sized>(
        &self,
        model: &M,
        cfg: &ObserverConfig,
        m: &PeriodMeans,
        period_s: f32,
        (magnet_c, winding_c): (f32, f32),
    ) -> Option<Observation> {
        let rs = model.rs_ohm(winding_c);
        let sense = model.sense(m.id_a, m.iq_a, magnet_c);
        let slope = sense.dpsi_dtheta_wb_per_k;
        let omega = m.omega_rad_s;
        let i_rms = m.i2_a2.max(0.0).square_root();
        let knee = (i_rms / cfg.voltage_error_knee_a.max(1e-3)).min(1.0);
        let k_per_v = knee * (m.iq_a / i_rms.max(1e-6)) / (omega * slope);
        let dr = cfg.resistance_error * rs * m.iq_a;
        let var_u = cfg.voltage_noise_v * cfg.voltage_noise_v + dr * dr;
        let k_per_l = sense.current_flux_wb / slope;
        let dq = model.lq_h() * (self.iq_ends.1 - self.iq_ends.0) / (omega * period_s);
        let var = (var_u / (omega * omega) + dq * dq) / (slope * slope);
        let du = k_per_v * cfg.voltage_error_v;
        let dl = k_per_l * cfg.inductance_error;
        let blind = cfg.blind_sigma_k * cfg.blind_sigma_k;
        if !(var.is_finite() && var > 0.0 && var <= blind && k_per_v.is_finite()) {
            return None;
        }
        let psi_obs = (self.sums[4] - rs * self.sums[1]) / self.sums[3];
        let (lo, hi) = model.range_c();
        let theta = (magnet_c + (psi_obs - sense.psi_d_wb) / slope).clamp(lo, hi);
        theta.is_finite().then_some(Observation {
            magnet_c: theta,
            variance_k2: var,
            k_per_v,
            inverter_variance_k2: du * du,
            k_per_l,
            inductance_variance_k2: dl * dl,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::flux_model::{LinearFlux, Winding};
    use super::*;

    const M: LinearFlux = LinearFlux {
        ld_h: 375e-6,
        lq_h: 835e-6,
        psi_m_wb: 0.074,
        psi_m_temp_coeff: -0.0011,
        winding: Winding {
            rs_ohm: 9.5e-3,
            rs_temp_coeff: 0.00393,
            temp_ref_c: 20.0,
        },
        range_c: (-60.0, 250.0),
    };
    const CFG: ObserverConfig = ObserverConfig {
        voltage_error_v: 1.0,
        voltage_error_knee_a: 10.0,
        voltage_noise_v: 0.05,
        resistance_error: 0.05,
        inductance_error: 0.02,
        blind_sigma_k: 30.0,
    };

    /// The plant's steady-state voltages at magnet temperature `theta`, winding at 60 °C
    /// (independent of the observer: the voltage equation written out).
    fn sample(id: f32, iq: f32, omega: f32, theta: f32) -> Sample {
        let psi_m = 0.074 * (1.0 - 0.0011 * (theta - 20.0));
        let rs = 9.5e-3 * (1.0 + 0.00393 * 40.0);
        Sample {
            id_a: id,
            iq_a: iq,
            ud_v: rs * id - omega * 835e-6 * iq,
            uq_v: rs * iq + omega * (375e-6 * id + psi_m),
            omega_rad_s: omega,
        }
    }

    fn observe(o: &mut FluxObserver, at: (f32, f32)) -> Option<Observation> {
        o.take(&M, &CFG, 0.1, at).0
    }

    #[test]
    fn exact_voltages_give_the_plants_temperature_from_any_starting_guess() {
        for (guess, truth) in [(20.0, 95.0), (150.0, 40.0), (65.0, 65.0)] {
            let mut o = FluxObserver::default();
            for _ in 0..800 {
                assert_eq!(o.tick(&sample(-50.0, 120.0, 1500.0, truth)), Seen::Used);
            }
            assert_eq!(o.means().ticks, 800);
            let obs = observe(&mut o, (guess, 60.0)).unwrap();
            assert!((obs.magnet_c - truth).abs() < 0.5, "{obs:?} vs {truth}");
        }
    }

    #[test]
    fn blind_at_standstill_and_low_speed_skips_non_finite_samples() {
        let mut o = FluxObserver::default();
        o.tick(&sample(-10.0, 200.0, 0.0, 80.0));
        assert!(observe(&mut o, (20.0, 20.0)).is_none(), "standstill");
        o.tick(&sample(-10.0, 200.0, 20.0, 80.0));
        assert!(observe(&mut o, (20.0, 20.0)).is_none(), "low speed");
        let bad = Sample {
            uq_v: f32::NAN,
            ..sample(-10.0, 200.0, 1000.0, 80.0)
        };
        assert_eq!(o.tick(&bad), Seen::Skipped);
        assert_eq!(o.means().ticks, 0);
        assert!(observe(&mut o, (20.0, 20.0)).is_none());
    }

    #[test]
    fn the_variance_grows_with_id_and_a_current_step_and_falls_with_speed() {
        let var = |id: f32, omega: f32, step: f32| {
            let mut o = FluxObserver::default();
            for k in 0..800 {
                let iq = if k < 400 { 100.0 } else { 100.0 + step };
                o.tick(&sample(id, iq, omega, 80.0));
            }
            observe(&mut o, (80.0, 60.0)).map_or(f32::INFINITY, |x| x.total_variance_k2())
        };
        assert!(var(-50.0, 2000.0, 0.0) < var(-300.0, 2000.0, 0.0));
        assert!(var(-50.0, 3000.0, 0.0) < var(-50.0, 1000.0, 0.0));
        assert!(var(-50.0, 2000.0, 0.0) < var(-50.0, 2000.0, 100.0));
        assert!(
            var(-390.0, 3000.0, 0.0) > 30.0 * 30.0,
            "deep field weakening is blind"
        );
    }

    #[test]
    fn a_current_step_inside_the_period_cancels_in_the_sums() {
        // The plant's q voltage carries Lq·diq/dt over the one tick of the step.
        let mut o = FluxObserver::default();
        for k in 0..800 {
            let mut s = sample(-50.0, if k < 400 { 100.0 } else { 110.0 }, 1500.0, 80.0);
            if k == 400 {
                s.uq_v += 835e-6 * 10.0 / 125e-6;
            }
            o.tick(&s);
        }
        let obs = observe(&mut o, (70.0, 60.0)).unwrap();
        assert!((obs.magnet_c - 80.0).abs() < 1.0, "{obs:?}");
    }
}

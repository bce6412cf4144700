//! Thermal derating of the torque command, in the slow task: as the estimated winding or
//! magnet temperature nears its limit, the torque the drive may command falls linearly
//! over the last `band_k` kelvin, to zero at the limit,
//!
//! ```text
//!   k(θ) = clamp((θ_max − θ)/band, 0, 1)   for the winding and the magnet
//!   |T_cmd| ≤ min(k_w, k_m) · T_env(n, Vdc)
//! ```
//!
//! so the drive settles inside the band where the torque it allows balances the heat it
//! sheds, and never commands more than the electrical envelope. Below `θ_max − band` it
//! changes nothing (a cold motor is never derated). A temperature that is not finite (a
//! failed estimate) derates to zero, flagged: the safe side. Generic over the float (f32 in
//! firmware, f64 in the simulator); no heap, no panic, bounded work.
use num_traits::Float;

use crate::rating::{RatingError, ThermalLimits};

/// The band (K) below each limit over which the torque falls to zero, when none is given.
pub const DEFAULT_BAND_K: f64 = 10.0;

/// The derating curve: the two limits and the band below them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalDerating<F> {
    /// Hottest allowed winding (°C).
    pub winding_max_c: F,
    /// Hottest allowed magnet (°C).
    pub magnet_max_c: F,
    /// The band (K) over which the torque falls to zero.
    pub band_k: F,
}

/// A torque command after derating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derated<F> {
    /// The command (N·m), of the request's sign, at most the allowed share of the envelope.
    pub torque_nm: F,
    /// The share of the envelope allowed, `k` above, in `[0, 1]`.
    pub allowed: F,
    /// The command was reduced.
    pub derated: bool,
}

impl ThermalDerating<f64> {
    /// The curve of `limits` over `band_k` (finite and > 0; an error names it).
    pub fn new(limits: ThermalLimits, band_k: f64) -> Result<Self, RatingError> {
        if !(band_k.is_finite() && band_k > 0.0) {
            return Err(RatingError::Band(band_k));
        }
        Ok(ThermalDerating {
            winding_max_c: limits.winding_max_c,
            magnet_max_c: limits.magnet_max_c,
            band_k,
        })
    }

    /// The same in f32 (firmware).
    pub fn to_f32(&self) -> ThermalDerating<f32> {
        ThermalDerating {
            winding_max_c: self.winding_max_c as f32,
            magnet_max_c: self.magnet_max_c as f32,
            band_k: self.band_k as f32,
        }
    }
}

impl<F: Float> ThermalDerating<F> {
    /// The share of the envelope allowed at the (estimated) winding and magnet temperatures
    /// (°C): `min(k_w, k_m)`, 0 for a temperature that is not finite.
    pub fn allowed(&self, winding_c: F, magnet_c: F) -> F {
        let k = |max_c: F, t: F| {
            let k = (max_c - t) / self.band_k;
            if k.is_nan() {
                F::zero()
            } else {
                k.max(F::zero()).min(F::one())
            }
        };
        k(self.winding_max_c, winding_c).min(k(self.magnet_max_c, magnet_c))
    }

    /// `torque_nm` (either sign) limited to `allowed` (from [`Self::allowed`]) of the
    /// electrical envelope `envelope_nm` (N·m, ≥ 0) at the present speed and DC link. A
    /// non-finite request or envelope gives zero torque, flagged.
    pub fn limit(&self, torque_nm: F, envelope_nm: F, allowed: F) -> Derated<F> {
        let cap = allowed * envelope_nm.max(F::zero());
        if !(torque_nm.is_finite() && cap.is_finite()) {
            return Derated {
                torque_nm: F::zero(),
                allowed: F::zero(),
                derated: true,
            };
        }
        let derated = torque_nm.abs() > cap;
        let magnitude = torque_nm.abs().min(cap);
        Derated {
            torque_nm: if torque_nm < F::zero() {
                -magnitude
            } else {
                magnitude
            },
            allowed,
            derated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_is_linear_over_the_band_and_zero_at_the_limit() {
        let d = ThermalDerating::new(ThermalLimits::DEFAULT, 10.0).unwrap();
        assert_eq!(d.allowed(120.0, 100.0), 1.0);
        assert_eq!(d.allowed(170.0, 100.0), 1.0);
        assert!((d.allowed(175.0, 100.0) - 0.5).abs() < 1e-12);
        assert!((d.allowed(100.0, 147.0) - 0.3).abs() < 1e-12);
        assert_eq!(d.allowed(190.0, 100.0), 0.0);
        assert_eq!(d.allowed(f64::NAN, 100.0), 0.0);
        let l = d.limit(-200.0, 150.0, 0.5);
        assert_eq!((l.torque_nm, l.derated), (-75.0, true));
        let l = d.limit(60.0, 150.0, 0.5);
        assert_eq!((l.torque_nm, l.derated), (60.0, false));
        assert_eq!(d.limit(f64::NAN, 150.0, 1.0).torque_nm, 0.0);
        assert!(ThermalDerating::new(ThermalLimits::DEFAULT, 0.0).is_err());
    }
}

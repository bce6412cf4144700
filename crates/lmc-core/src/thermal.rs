//! A lumped thermal network of the motor — winding, magnet (rotor) and housing nodes, the
//! housing cooled by a coolant at a given temperature — heated by the loss breakdown:
//!
//! ```text
//!   P_cu ─► [winding Cw] ──R_wh──┐
//!                                ├──► [housing Ch] ──R_hc──► coolant T_c
//!   P_rotor ─► [magnet Cm] ─R_mh─┘        ▲
//!                                      P_stator
//! ```
//!
//! Copper loss heats the winding; of the iron and stray loss a share
//! [`ROTOR_LOSS_SHARE`] arises in the rotor and heats the magnet node, the rest the stator
//! core (housing node). `C·dT/dt = P − Σ (T − T_neighbour)/R`. Stepped
//! by backward Euler in closed form (the winding and magnet nodes couple only to the housing),
//! stable at any step: firmware steps it at a slow rate (e.g. 10 Hz) as its magnet-temperature
//! estimate; the simulator steps the same model as the plant's temperature. Generic over the
//! float (f32 on the MCU, f64 in the simulator), allocation-free, never panics.
use core::fmt;

use num_traits::Float;

use crate::operating_point::LossBreakdown;

/// Capacitances (J/K) and resistances (K/W) of the network.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalParams<F> {
    /// Winding heat capacity (J/K).
    pub c_winding_j_per_k: F,
    /// Magnet (rotor) heat capacity (J/K).
    pub c_magnet_j_per_k: F,
    /// Housing and stator core heat capacity (J/K).
    pub c_housing_j_per_k: F,
    /// Winding to housing thermal resistance (K/W).
    pub r_winding_housing_k_per_w: F,
    /// Magnet to housing (across the air gap) thermal resistance (K/W).
    pub r_magnet_housing_k_per_w: F,
    /// Housing to coolant thermal resistance (K/W).
    pub r_housing_coolant_k_per_w: F,
}

/// The parameter names, as in a motor file's `[thermal]` table.
pub const THERMAL_KEYS: [&str; 6] = [
    "c_winding_j_per_k",
    "c_magnet_j_per_k",
    "c_housing_j_per_k",
    "r_winding_housing_k_per_w",
    "r_magnet_housing_k_per_w",
    "r_housing_coolant_k_per_w",
];

impl ThermalParams<f64> {
    /// A plausible ~80 kW water-cooled traction motor (winding time constant ~10 min,
    /// magnets slower): what the simulator uses when a motor file has no `[thermal]` table.
    pub const TRACTION_DEFAULT: ThermalParams<f64> = ThermalParams {
        c_winding_j_per_k: 4000.0,
        c_magnet_j_per_k: 6000.0,
        c_housing_j_per_k: 20_000.0,
        r_winding_housing_k_per_w: 0.03,
        r_magnet_housing_k_per_w: 0.12,
        r_housing_coolant_k_per_w: 0.01,
    };

    /// The values in the order of [`THERMAL_KEYS`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.c_winding_j_per_k,
            self.c_magnet_j_per_k,
            self.c_housing_j_per_k,
            self.r_winding_housing_k_per_w,
            self.r_magnet_housing_k_per_w,
            self.r_housing_coolant_k_per_w,
        ]
    }

    /// From values in the order of [`THERMAL_KEYS`], each finite and > 0.
    pub fn from_values(v: [f64; 6]) -> Result<Self, ThermalError> {
        if let Some(k) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(ThermalError {
                key: THERMAL_KEYS[k],
                value: v[k],
            });
        }
        Ok(ThermalParams {
            c_winding_j_per_k: v[0],
            c_magnet_j_per_k: v[1],
            c_housing_j_per_k: v[2],
            r_winding_housing_k_per_w: v[3],
            r_magnet_housing_k_per_w: v[4],
            r_housing_coolant_k_per_w: v[5],
        })
    }

    /// The same in f32 (firmware).
    pub fn to_f32(&self) -> ThermalParams<f32> {
        ThermalParams {
            c_winding_j_per_k: self.c_winding_j_per_k as f32,
            c_magnet_j_per_k: self.c_magnet_j_per_k as f32,
            c_housing_j_per_k: self.c_housing_j_per_k as f32,
            r_winding_housing_k_per_w: self.r_winding_housing_k_per_w as f32,
            r_magnet_housing_k_per_w: self.r_magnet_housing_k_per_w as f32,
            r_housing_coolant_k_per_w: self.r_housing_coolant_k_per_w as f32,
        }
    }
}

/// A thermal parameter that is not finite and positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalError {
    /// Its key.
    pub key: &'static str,
    /// Its value.
    pub value: f64,
}

impl fmt::Display for ThermalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`[thermal] {}` = {} must be finite and > 0",
            self.key, self.value
        )
    }
}

impl core::error::Error for ThermalError {}

/// The node temperatures (°C).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeTemps<F> {
    /// Winding (°C).
    pub winding_c: F,
    /// Magnet (°C).
    pub magnet_c: F,
    /// Housing (°C).
    pub housing_c: F,
}

/// Heat into each node (W).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heat<F> {
    /// Into the winding (W): copper loss.
    pub winding_w: F,
    /// Into the magnet (W): stray (rotor) loss.
    pub magnet_w: F,
    /// Into the housing (W): iron loss.
    pub housing_w: F,
}

/// The share of the iron and stray loss that arises in the rotor (its core and magnets) and
/// heats the magnet node; the rest heats the stator core (housing node).
pub const ROTOR_LOSS_SHARE: f64 = 0.2;

impl Heat<f64> {
    /// The heat of a loss breakdown: copper → winding; iron + stray: [`ROTOR_LOSS_SHARE`] →
    /// magnet, the rest → housing.
    pub fn of(loss: &LossBreakdown) -> Heat<f64> {
        let core = loss.iron_w + loss.stray_w;
        Heat {
            winding_w: loss.copper_w,
            magnet_w: ROTOR_LOSS_SHARE * core,
            housing_w: (1.0 - ROTOR_LOSS_SHARE) * core,
        }
    }
}

/// The network and its state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalNetwork<F> {
    p: ThermalParams<F>,
    /// The node temperatures now (°C).
    pub temps: NodeTemps<F>,
}

impl<F: Float> ThermalNetwork<F> {
    /// The network with every node at `initial_c` (°C).
    pub fn new(p: ThermalParams<F>, initial_c: F) -> Self {
        let t = NodeTemps {
            winding_c: initial_c,
            magnet_c: initial_c,
            housing_c: initial_c,
        };
        ThermalNetwork { p, temps: t }
    }

    /// The parameters.
    pub fn params(&self) -> &ThermalParams<F> {
        &self.p
    }

    /// Advance by `dt_s` with heat `q` and the coolant at `coolant_c`: backward Euler,
    /// `(C/dt + G)·T' = C/dt·T + q + g_c·T_c`, solved in closed form. Non-finite or
    /// non-positive `dt_s` leaves the state unchanged; non-finite heat counts as none.
    pub fn step(&mut self, q: Heat<F>, coolant_c: F, dt_s: F) -> NodeTemps<F> {
        let finite = |x: F| if x.is_finite() { x } else { F::zero() };
        if !(dt_s.is_finite() && dt_s > F::zero() && coolant_c.is_finite()) {
            return self.temps;
        }
        let p = &self.p;
        let t = self.temps;
        let (gw, gm, gc) = (
            F::one() / p.r_winding_housing_k_per_w,
            F::one() / p.r_magnet_housing_k_per_w,
            F::one() / p.r_housing_coolant_k_per_w,
        );
        let (cw, cm, ch) = (
            p.c_winding_j_per_k / dt_s,
            p.c_magnet_j_per_k / dt_s,
            p.c_housing_j_per_k / dt_s,
        );
        let (aw, am) = (cw + gw, cm + gm);
        let (bw, bm) = (
            cw * t.winding_c + finite(q.winding_w),
            cm * t.magnet_c + finite(q.magnet_w),
        );
        let ah = ch + gw + gm + gc - gw * gw / aw - gm * gm / am;
        let bh =
            ch * t.housing_c + finite(q.housing_w) + gc * coolant_c + gw * bw / aw + gm * bm / am;
        let housing = bh / ah;
        self.temps = NodeTemps {
            winding_c: (bw + gw * housing) / aw,
            magnet_c: (bm + gm * housing) / am,
            housing_c: housing,
        };
        self.temps
    }

    /// The steady state under constant heat `q` and coolant `coolant_c`:
    /// `T_h = T_c + R_hc·ΣP`, `T_w = T_h + R_wh·P_w`, `T_m = T_h + R_mh·P_m`.
    pub fn steady_state(&self, q: Heat<F>, coolant_c: F) -> NodeTemps<F> {
        let p = &self.p;
        let housing =
            coolant_c + p.r_housing_coolant_k_per_w * (q.winding_w + q.magnet_w + q.housing_w);
        NodeTemps {
            winding_c: housing + p.r_winding_housing_k_per_w * q.winding_w,
            magnet_c: housing + p.r_magnet_housing_k_per_w * q.magnet_w,
            housing_c: housing,
        }
    }

    /// Heat stored above `reference_c` (J): `Σ C·(T − T_ref)`.
    pub fn stored_j(&self, reference_c: F) -> F {
        let (p, t) = (&self.p, &self.temps);
        p.c_winding_j_per_k * (t.winding_c - reference_c)
            + p.c_magnet_j_per_k * (t.magnet_c - reference_c)
            + p.c_housing_j_per_k * (t.housing_c - reference_c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q: Heat<f64> = Heat {
        winding_w: 1500.0,
        magnet_w: 150.0,
        housing_w: 800.0,
    };

    #[test]
    fn long_steps_reach_the_analytic_steady_state() {
        let mut n = ThermalNetwork::new(ThermalParams::TRACTION_DEFAULT, 25.0);
        for _ in 0..2000 {
            n.step(Q, 65.0, 10.0);
        }
        let s = n.steady_state(Q, 65.0);
        assert!(
            (n.temps.winding_c - s.winding_c).abs() < 1e-6,
            "{:?} {:?}",
            n.temps,
            s
        );
        assert!((n.temps.magnet_c - s.magnet_c).abs() < 1e-6);
        assert!((s.housing_c - (65.0 + 0.01 * 2450.0)).abs() < 1e-12);
    }

    #[test]
    fn every_step_balances_heat_in_stored_and_out() {
        let mut n = ThermalNetwork::new(ThermalParams::TRACTION_DEFAULT, 25.0);
        let (mut heat_in, mut heat_out) = (0.0, 0.0);
        for k in 0..500 {
            let dt = 0.1 + 0.01 * f64::from(k % 7);
            n.step(Q, 65.0, dt);
            heat_in += dt * (Q.winding_w + Q.magnet_w + Q.housing_w);
            heat_out += dt * (n.temps.housing_c - 65.0) / 0.01;
        }
        let stored = n.stored_j(25.0);
        assert!(
            (heat_in - heat_out - stored).abs() < 1e-6 * heat_in,
            "{heat_in} {heat_out} {stored}"
        );
    }

    #[test]
    fn f32_firmware_steps_follow_the_f64_model_and_bad_inputs_change_nothing() {
        let mut a = ThermalNetwork::new(ThermalParams::TRACTION_DEFAULT, 25.0);
        let mut b = ThermalNetwork::new(ThermalParams::TRACTION_DEFAULT.to_f32(), 25.0f32);
        let qf = Heat {
            winding_w: 1500.0f32,
            magnet_w: 150.0,
            housing_w: 800.0,
        };
        for _ in 0..600 {
            a.step(Q, 65.0, 1.0);
            b.step(qf, 65.0, 1.0);
        }
        assert!((f64::from(b.temps.magnet_c) - a.temps.magnet_c).abs() < 0.01);
        let before = b.temps;
        b.step(qf, 65.0, f32::NAN);
        b.step(qf, f32::INFINITY, 1.0);
        assert_eq!(b.temps, before);
        b.step(
            Heat {
                winding_w: f32::NAN,
                ..qf
            },
            65.0,
            1.0,
        );
        assert!(b.temps.winding_c.is_finite());
        assert!(ThermalParams::from_values([1.0, 1.0, 1.0, 1.0, -1.0, 1.0]).is_err());
    }
}

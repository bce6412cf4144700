//! The slow task: a Kalman filter with the thermal network ([`crate::thermal`]) as its
//! process model and the flux observer's pooled observation as its measurement of the
//! magnet node — and of the inverter's voltage error the drive's compensation left.
//!
//! State `x = (θw, θm, θh, ΔU, δL)`: the three nodes, `ΔU` (V), the residual voltage error
//! along the current vector (a dead time that is not the one compensated, a device drop off
//! its datasheet), and `δL`, the relative error of the current's part of ψd (an inductance
//! off its map). Both are constant, and they bias every observation at load by
//! `h_U·ΔU + h_L·δL` with `h_U = k·îq/(ω̄·∂ψd/∂θm)` (`îq = īq/i_rms`, `k` the fade below the
//! ripple current) and `h_L = Ld·īd/(∂ψd/∂θm)`: observations at light load (`h ≈ 0`) pin θm,
//! those at load — at different speeds and d currents — then measure ΔU and δL.
//!
//! Predict with the network's backward-Euler step heated by the machine's loss at the
//! period's operating point, `x⁺ = A·x + b(q, θc)` (ΔU, δL carried over), and
//! `P⁺ = A·P·Aᵀ + Q`, with `A` the step's transition (its columns: unit states stepped
//! without heat or coolant; kept while `dt` stays the same) and
//!
//! ```text
//!   Q_ii = σ_i²·dt + (ε_q·q_i·dt/C_i)²
//! ```
//!
//! — a random walk for what the network leaves out (its resistances are never right:
//! coolant flow, the air gap's convection that changes with speed) and the loss model's
//! relative error ε_q. Update with the observation `z`, variance `r` (times
//! `max(1, τc/dt)`, [`FusionConfig::correlation_s`]) and `H = (0, 1, 0, h_U, h_L)`:
//! `S = H·P·Hᵀ + r`, `K = P·Hᵀ/S`, `x += K·(z − H·x)`, `P −= K·H·P`. An innovation beyond
//! [`FusionConfig::gate_sigma`] standard deviations is refused. The covariance between nodes
//! carries a magnet correction into the housing and the winding. Bounded work, f32, never
//! NaN: a non-finite input leaves the state as it was.
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use crate::sqrt::Sqrt as _;

use crate::thermal::{Heat, NodeTemps, ThermalNetwork, ThermalParams};

/// The filter's trust in its network.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FusionConfig {
    /// σ of the random walk of each node, winding, magnet, housing (K/√s).
    pub walk_k_per_sqrt_s: [f32; 3],
    /// ε_q: relative error of the heat the loss model gives.
    pub heat_error: f32,
    /// σ of every node at the start (K).
    pub initial_sigma_k: f32,
    /// σ of the inverter's residual ΔU at the start (V).
    pub inverter_sigma_v: f32,
    /// σ of the inductance error δL at the start (relative).
    pub inductance_sigma: f32,
    /// Innovations beyond this many standard deviations are refused.
    pub gate_sigma: f32,
    /// τc: how long an observation's error persists (s). The observer's errors (the
    /// model's) follow the operating point, so successive periods share them; the filter
    /// counts one independent observation per τc by taking each period's variance
    /// `max(1, τc/dt)` times.
    pub correlation_s: f32,
}

/// A measurement of the magnet node, biased by the inverter's residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MagnetMeasurement {
    /// The magnet temperature observed (°C).
    pub magnet_c: f32,
    /// Its variance (K², before the correlation factor).
    pub variance_k2: f32,
    /// h_U: how far the observation moves per volt of inverter residual (K/V).
    pub k_per_v: f32,
    /// h_L: how far it moves per unit of relative inductance error (K).
    pub k_per_l: f32,
}

const N: usize = 5;
const MAGNET: usize = 1;
const RESIDUAL: usize = 3;
const INDUCTANCE: usize = 4;

/// The thermal network, the inverter's residual, and their covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalKalman {
    net: ThermalNetwork<f32>,
    /// ΔU (V) and δL.
    biases: [f32; 2],
    p: [[f32; N]; N],
    cfg: FusionConfig,
    /// The nodes' transition of the last step and its `dt` (the slow task's period rarely
    /// changes).
    transition: ([[f32; 3]; 3], f32),
}

fn nodes(t: &NodeTemps<f32>) -> [f32; 3] {
    [t.winding_c, t.magnet_c, t.housing_c]
}

fn from_nodes(x: [f32; 3]) -> NodeTemps<f32> {
    NodeTemps {
        winding_c: x[0],
        magnet_c: x[1],
        housing_c: x[2],
    }
}

impl ThermalKalman {
    /// Every node at `initial_c` (°C), σ = `cfg.initial_sigma_k`; no residual, σ =
    /// `cfg.inverter_sigma_v`.
    pub fn new(params: ThermalParams<f32>, cfg: FusionConfig, initial_c: f32) -> Self {
        let mut p = [[0.0; N]; N];
        for (k, row) in p.iter_mut().enumerate() {
            let s = match k {
                RESIDUAL => cfg.inverter_sigma_v,
                INDUCTANCE => cfg.inductance_sigma,
                _ => cfg.initial_sigma_k,
            };
            row[k] = s * s;
        }
        ThermalKalman {
            net: ThermalNetwork::new(params, initial_c),
            biases: [0.0; 2],
            p,
            cfg,
            transition: ([[0.0; 3]; 3], f32::NAN),
        }
    }

    /// The node estimate (°C).
    pub fn temps(&self) -> NodeTemps<f32> {
        self.net.temps
    }

    /// The estimated inverter residual ΔU (V).
    pub fn residual_v(&self) -> f32 {
        self.biases[0]
    }

    /// The estimated relative inductance error δL.
    pub fn inductance_error(&self) -> f32 {
        self.biases[1]
    }

    /// The magnet node's σ (K).
    pub fn magnet_sigma_k(&self) -> f32 {
        self.p[MAGNET][MAGNET].max(0.0).square_root()
    }

    /// The nodes' block of the step's transition `A` at `dt_s`, `a[j]` its column j (ΔU and
    /// δL carry over: identity).
    fn transition(&self, dt_s: f32) -> [[f32; 3]; 3] {
        let zero = Heat {
            winding_w: 0.0,
            magnet_w: 0.0,
            housing_w: 0.0,
        };
        let mut a = [[0.0; 3]; 3];
        for (j, col) in a.iter_mut().enumerate() {
            let mut unit = [0.0; 3];
            unit[j] = 1.0;
            let mut n = self.net;
            n.temps = from_nodes(unit);
            *col = nodes(&n.step(zero, 0.0, dt_s));
        }
        a
    }

    /// `P ← A·P·Aᵀ` for `A = diag(A₃, I₂)`: the nodes' block and its rows of the cross block
    /// change, the biases' block does not.
    #[allow(clippy::needless_range_loop)] // matrix algebra reads best with indices
    fn propagate(&mut self, a: &[[f32; 3]; 3]) {
        let p = &mut self.p;
        // (A₃·P)[i][j] for the node rows, every column; A₃[i][k] = a[k][i].
        let mut ap = [[0.0f32; N]; 3];
        for i in 0..3 {
            for j in 0..N {
                ap[i][j] = (0..3).map(|k| a[k][i] * p[k][j]).sum();
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                p[i][j] = (0..3).map(|k| ap[i][k] * a[k][j]).sum();
            }
            for j in 3..N {
                (p[i][j], p[j][i]) = (ap[i][j], ap[i][j]);
            }
        }
    }

    /// Predict over `dt_s` with heat `q` and the coolant at `coolant_c`. Non-finite or
    /// non-positive inputs change nothing.
    pub fn predict(&mut self, q: Heat<f32>, coolant_c: f32, dt_s: f32) {
        let heat = [q.winding_w, q.magnet_w, q.housing_w];
        let finite = heat.iter().all(|h| h.is_finite()) && coolant_c.is_finite();
        if !(dt_s.is_finite() && dt_s > 0.0 && finite) {
            return;
        }
        if self.transition.1 != dt_s {
            self.transition = (self.transition(dt_s), dt_s);
        }
        let a = self.transition.0;
        self.propagate(&a);
        let pp = self.net.params();
        let caps = [
            pp.c_winding_j_per_k,
            pp.c_magnet_j_per_k,
            pp.c_housing_j_per_k,
        ];
        for i in 0..3 {
            let walk = self.cfg.walk_k_per_sqrt_s[i];
            let dq = self.cfg.heat_error * heat[i] * dt_s / caps[i];
            self.p[i][i] += walk * walk * dt_s + dq * dq;
        }
        self.net.step(q, coolant_c, dt_s);
    }

    /// Update with a measurement `m` whose variance counts `persist` times (≥ 1). Returns
    /// whether it was taken (finite, positive variance, within the gate).
    pub fn update(&mut self, m: &MagnetMeasurement, persist: f32) -> bool {
        let mut h = [0.0f32; N];
        (h[MAGNET], h[RESIDUAL], h[INDUCTANCE]) = (1.0, m.k_per_v, m.k_per_l);
        let r = m.variance_k2 * persist.max(1.0);
        let x3 = nodes(&self.net.temps);
        let x = [x3[0], x3[1], x3[2], self.biases[0], self.biases[1]];
        let dot = |a: &[f32; N], b: &[f32; N]| a.iter().zip(b).map(|(u, v)| u * v).sum::<f32>();
        let ph: [f32; N] = core::array::from_fn(|i| dot(&self.p[i], &h));
        let s = dot(&ph, &h) + r;
        let innovation = m.magnet_c - dot(&x, &h);
        let gate = self.cfg.gate_sigma;
        let finite = m.magnet_c.is_finite() && h.iter().all(|v| v.is_finite()) && r.is_finite();
        if !(finite && r > 0.0 && s > 0.0) || innovation * innovation > gate * gate * s {
            return false;
        }
        let k: [f32; N] = core::array::from_fn(|i| ph[i] / s);
        let mut next = x;
        for ((xi, row), ki) in next.iter_mut().zip(self.p.iter_mut()).zip(&k) {
            *xi += ki * innovation;
            // (K·H·P)[i][j] = k[i]·(P·Hᵀ)[j] since P is symmetric.
            for (v, phj) in row.iter_mut().zip(&ph) {
                *v -= ki * phj;
            }
        }
        for i in 0..N {
            for j in 0..i {
                let m = 0.5 * (self.p[i][j] + self.p[j][i]);
                (self.p[i][j], self.p[j][i]) = (m, m);
            }
        }
        self.net.temps = from_nodes([next[0], next[1], next[2]]);
        self.biases = [next[RESIDUAL], next[INDUCTANCE]];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CFG: FusionConfig = FusionConfig {
        walk_k_per_sqrt_s: [0.02, 0.02, 0.02],
        heat_error: 0.2,
        initial_sigma_k: 20.0,
        inverter_sigma_v: 1.0,
        inductance_sigma: 0.02,
        gate_sigma: 5.0,
        correlation_s: 0.1,
    };

    const ZERO: Heat<f32> = Heat {
        winding_w: 0.0,
        magnet_w: 0.0,
        housing_w: 0.0,
    };

    #[test]
    fn without_observations_it_is_the_network_and_its_variance_grows() {
        let p = ThermalParams::TRACTION_DEFAULT.to_f32();
        let mut k = ThermalKalman::new(p, CFG, 65.0);
        let mut n = ThermalNetwork::new(p, 65.0);
        let q = Heat {
            winding_w: 1000.0,
            magnet_w: 100.0,
            housing_w: 500.0,
        };
        let s0 = k.magnet_sigma_k();
        for _ in 0..100 {
            k.predict(q, 65.0, 0.1);
            n.step(q, 65.0, 0.1);
        }
        assert_eq!(k.temps(), n.temps);
        assert!(k.magnet_sigma_k() < s0, "the network forgets its start");
        k.predict(q, f32::NAN, 0.1);
        assert_eq!(k.temps(), n.temps);
    }

    #[test]
    fn observations_pull_the_magnet_to_the_truth_and_the_housing_with_it() {
        let p = ThermalParams::TRACTION_DEFAULT.to_f32();
        let mut k = ThermalKalman::new(p, CFG, 65.0);
        let m = MagnetMeasurement {
            magnet_c: 90.0,
            variance_k2: 25.0,
            k_per_v: 0.0,
            k_per_l: 0.0,
        };
        for _ in 0..600 {
            k.predict(ZERO, 65.0, 0.1);
            assert!(k.update(&m, 1.0));
        }
        let t = k.temps();
        assert!((t.magnet_c - 90.0).abs() < 3.0, "{t:?}");
        assert!(t.housing_c > 66.0, "{t:?}");
        assert!(!k.update(
            &MagnetMeasurement {
                magnet_c: f32::NAN,
                ..m
            },
            1.0
        ));
        assert!(
            !k.update(
                &MagnetMeasurement {
                    magnet_c: 1000.0,
                    variance_k2: 1.0,
                    ..m
                },
                1.0
            ),
            "beyond the gate"
        );
    }

    #[test]
    fn light_and_heavy_load_observations_separate_the_residual_from_the_magnet() {
        // The truth: magnet at 90 °C held by the observations, residual 0.8 V that biases
        // loaded observations by h·0.8 with h = −12 K/V.
        let p = ThermalParams::TRACTION_DEFAULT.to_f32();
        let mut k = ThermalKalman::new(p, CFG, 65.0);
        for step in 0..3000 {
            k.predict(ZERO, 65.0, 0.1);
            let h = if step % 2 == 0 { 0.0 } else { -12.0 };
            let m = MagnetMeasurement {
                magnet_c: 90.0 + h * 0.8,
                variance_k2: 9.0,
                k_per_v: h,
                k_per_l: 0.0,
            };
            k.update(&m, 1.0);
        }
        assert!((k.residual_v() - 0.8).abs() < 0.1, "{}", k.residual_v());
        assert!((k.temps().magnet_c - 90.0).abs() < 3.0, "{:?}", k.temps());
    }
}

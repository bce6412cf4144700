//! What the observer needs of a machine: its d-axis flux linkage at given currents and
//! magnet temperature, how fast that flux moves with the temperature, and its winding
//! resistance at the winding temperature — the machine's own temperature model
//! ([`crate::temperature`]), in f32 for the tick.
//!
//! * [`LinearFlux`]: constant parameters, `ψd = Ld·id + ψm·(1 + α_ψ·(θm − θref))`, so
//!   `∂ψd/∂θm = ψm·α_ψ` everywhere.
//! * [`GridFlux`]: a flux map, ψd sampled on a uniform current grid at each map temperature,
//!   bilinear in the currents and linear in temperature between the two maps that bracket
//!   it (the rule of [`crate::temperature`]).
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// ψd at one operating point and temperature, with what the observer weighs it by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxSense {
    /// d-axis flux linkage (Wb).
    pub psi_d_wb: f32,
    /// Its sensitivity to the magnet temperature `∂ψd/∂θm` (Wb/K).
    pub dpsi_dtheta_wb_per_k: f32,
    /// The part of ψd the d current makes, `Ld·id` (Wb): the model error of an inductance
    /// scales with it.
    pub current_flux_wb: f32,
}

/// A machine's magnet-flux temperature model, as the observer uses it.
pub trait MagnetFlux {
    /// ψd and its sensitivity at currents `(id, iq)` (A) and magnet temperature `magnet_c`
    /// (°C). Finite for finite inputs.
    fn sense(&self, id_a: f32, iq_a: f32, magnet_c: f32) -> FluxSense;
    /// Winding resistance (Ω) at `winding_c` (°C): `rs·(1 + α_r·(θw − θref))`.
    fn rs_ohm(&self, winding_c: f32) -> f32;
    /// The q inductance at zero current (H): the scale of a current change's transient.
    fn lq_h(&self) -> f32;
    /// The magnet temperatures the model covers (°C).
    fn range_c(&self) -> (f32, f32);
}

/// The winding rule of [`crate::temperature::drive_at_winding`] in f32, with the factor
/// kept at or above [`crate::temperature::MIN_FACTOR`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winding {
    /// rs at `temp_ref_c` (Ω).
    pub rs_ohm: f32,
    /// Its temperature coefficient (1/K).
    pub rs_temp_coeff: f32,
    /// The reference temperature (°C).
    pub temp_ref_c: f32,
}

impl Winding {
    /// The drive's winding rule in f32.
    pub fn of(d: &crate::DriveParams) -> Self {
        Winding {
            rs_ohm: d.rs as f32,
            rs_temp_coeff: d.rs_temp_coeff as f32,
            temp_ref_c: d.temp_ref_c as f32,
        }
    }

    /// rs at `winding_c` (°C).
    pub fn rs_ohm(&self, winding_c: f32) -> f32 {
        let f = 1.0 + self.rs_temp_coeff * (winding_c - self.temp_ref_c);
        self.rs_ohm * f.max(crate::temperature::MIN_FACTOR as f32)
    }
}

/// Constant parameters: `ψd = Ld·id + ψm·(1 + α_ψ·(θm − θref))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearFlux {
    /// d-axis inductance (H).
    pub ld_h: f32,
    /// q-axis inductance (H).
    pub lq_h: f32,
    /// Magnet flux linkage at `temp_ref_c` (Wb).
    pub psi_m_wb: f32,
    /// Its temperature coefficient α_ψ (1/K).
    pub psi_m_temp_coeff: f32,
    /// The winding.
    pub winding: Winding,
    /// Magnet temperatures where `1 + α_ψ·(θ − θref)` stays physical (°C).
    pub range_c: (f32, f32),
}

impl MagnetFlux for LinearFlux {
    fn sense(&self, id_a: f32, _iq_a: f32, magnet_c: f32) -> FluxSense {
        let dpsi = self.psi_m_wb * self.psi_m_temp_coeff;
        let current_part = self.ld_h * id_a;
        FluxSense {
            psi_d_wb: current_part + self.psi_m_wb + dpsi * (magnet_c - self.winding.temp_ref_c),
            dpsi_dtheta_wb_per_k: dpsi,
            current_flux_wb: current_part,
        }
    }

    fn rs_ohm(&self, winding_c: f32) -> f32 {
        self.winding.rs_ohm(winding_c)
    }

    fn lq_h(&self) -> f32 {
        self.lq_h
    }

    fn range_c(&self) -> (f32, f32) {
        self.range_c
    }
}

/// A uniform current grid: `n` nodes from `first` with spacing `step`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// The first node (A).
    pub first_a: f32,
    /// The spacing (A, > 0).
    pub step_a: f32,
    /// The node count (≥ 2).
    pub n: usize,
}

impl Axis {
    /// The cell `k` (`0 ..= n − 2`) holding `x` and the fraction within it, clamped to the
    /// grid (a NaN lands on the first cell).
    fn cell(&self, x: f32) -> (usize, f32) {
        let u = ((x - self.first_a) / self.step_a).clamp(0.0, (self.n - 1) as f32);
        let u = if u.is_finite() { u } else { 0.0 };
        let k = (u as usize).min(self.n - 2);
        (k, u - k as f32)
    }
}

/// A flux map's ψd on a uniform `(id, iq)` grid at each of its magnet temperatures:
/// `psi_d_wb[(t·n_id + i)·n_iq + j]` at `temps_c[t]`, `id = id.first + i·id.step`,
/// `iq = iq.first + j·iq.step`. Built by [`GridFlux::new`], which checks the shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridFlux<'a> {
    id: Axis,
    iq: Axis,
    temps_c: &'a [f32],
    psi_d_wb: &'a [f32],
    /// Ld and Lq at zero current (H).
    inductance_h: (f32, f32),
    winding: Winding,
}

/// A grid that does not hold together (lengths, order, spacing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridShapeError;

impl core::fmt::Display for GridShapeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the flux grid needs ≥ 2 nodes per axis, a positive spacing, ≥ 1 temperature in increasing order and n_temps·n_id·n_iq finite fluxes")
    }
}

impl<'a> GridFlux<'a> {
    /// The grid, checked: ≥ 2 nodes and a positive finite step per axis, temperatures
    /// finite and increasing, `temps_c.len()·n_id·n_iq` finite fluxes. `inductance_h` are
    /// the incremental Ld and Lq at zero current (H): the model-error scale
    /// `current_flux_wb = Ld·id` and the transient's.
    pub fn new(
        (id, iq): (Axis, Axis),
        temps_c: &'a [f32],
        psi_d_wb: &'a [f32],
        inductance_h: (f32, f32),
        winding: Winding,
    ) -> Result<Self, GridShapeError> {
        let axis_ok = |a: &Axis| a.n >= 2 && a.step_a.is_finite() && a.step_a > 0.0;
        let temps_ok = !temps_c.is_empty()
            && temps_c.iter().all(|t| t.is_finite())
            && temps_c.windows(2).all(|w| w[0] < w[1]);
        let len_ok = psi_d_wb.len() == temps_c.len() * id.n * iq.n;
        let values_ok = psi_d_wb.iter().all(|p| p.is_finite())
            && inductance_h.0.is_finite()
            && inductance_h.1.is_finite()
            && winding.rs_ohm.is_finite();
        if !(axis_ok(&id) && axis_ok(&iq) && temps_ok && len_ok && values_ok) {
            return Err(GridShapeError);
        }
        Ok(GridFlux {
            id,
            iq,
            temps_c,
            psi_d_wb,
            inductance_h,
            winding,
        })
    }

    /// Bilinear ψd of map `t` in cell `(i, j)` at fractions `(u, v)`.
    fn bilinear(&self, t: usize, (i, u): (usize, f32), (j, v): (usize, f32)) -> f32 {
        let n_iq = self.iq.n;
        let at = |a: usize, b: usize| self.psi_d_wb[(t * self.id.n + a) * n_iq + b];
        let lo = at(i, j) + v * (at(i, j + 1) - at(i, j));
        let hi = at(i + 1, j) + v * (at(i + 1, j + 1) - at(i + 1, j));
        lo + u * (hi - lo)
    }

    /// The temperature segment `k` (maps `k`, `k + 1`) holding `magnet_c`, clamped.
    fn segment(&self, magnet_c: f32) -> usize {
        let n = self.temps_c.len();
        (1..n.saturating_sub(1))
            .take_while(|&k| magnet_c >= self.temps_c[k])
            .last()
            .unwrap_or(0)
    }
}

impl MagnetFlux for GridFlux<'_> {
    fn sense(&self, id_a: f32, iq_a: f32, magnet_c: f32) -> FluxSense {
        let (ci, cj) = (self.id.cell(id_a), self.iq.cell(iq_a));
        let current_flux_wb = self.inductance_h.0 * id_a;
        if self.temps_c.len() == 1 {
            return FluxSense {
                psi_d_wb: self.bilinear(0, ci, cj),
                dpsi_dtheta_wb_per_k: 0.0,
                current_flux_wb,
            };
        }
        let k = self.segment(magnet_c);
        let (a, b) = (self.bilinear(k, ci, cj), self.bilinear(k + 1, ci, cj));
        let slope = (b - a) / (self.temps_c[k + 1] - self.temps_c[k]);
        FluxSense {
            psi_d_wb: a + slope * (magnet_c - self.temps_c[k]),
            dpsi_dtheta_wb_per_k: slope,
            current_flux_wb,
        }
    }

    fn rs_ohm(&self, winding_c: f32) -> f32 {
        self.winding.rs_ohm(winding_c)
    }

    fn lq_h(&self) -> f32 {
        self.inductance_h.1
    }

    fn range_c(&self) -> (f32, f32) {
        (self.temps_c[0], self.temps_c[self.temps_c.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Winding = Winding {
        rs_ohm: 0.01,
        rs_temp_coeff: 0.00393,
        temp_ref_c: 20.0,
    };

    #[test]
    fn a_grid_of_a_linear_machine_gives_back_its_flux_and_slope() {
        let lin = LinearFlux {
            ld_h: 4e-4,
            lq_h: 9e-4,
            psi_m_wb: 0.08,
            psi_m_temp_coeff: -0.001,
            winding: W,
            range_c: (-60.0, 250.0),
        };
        let temps = [20.0f32, 100.0, 180.0];
        let axis = Axis {
            first_a: -400.0,
            step_a: 50.0,
            n: 17,
        };
        let mut psi = [0.0f32; 3 * 17 * 17];
        for (t, &tc) in temps.iter().enumerate() {
            for i in 0..17 {
                for j in 0..17 {
                    let id = -400.0 + 50.0 * i as f32;
                    psi[(t * 17 + i) * 17 + j] = lin.sense(id, 0.0, tc).psi_d_wb;
                }
            }
        }
        let g = GridFlux::new((axis, axis), &temps, &psi, (4e-4, 9e-4), W).unwrap();
        for (id, iq, th) in [
            (-123.0, 77.0, 55.0),
            (-390.0, -300.0, 170.0),
            (0.0, 10.0, 20.0),
        ] {
            let (a, b) = (g.sense(id, iq, th), lin.sense(id, iq, th));
            assert!((a.psi_d_wb - b.psi_d_wb).abs() < 1e-6, "{a:?} {b:?}");
            assert!((a.dpsi_dtheta_wb_per_k - b.dpsi_dtheta_wb_per_k).abs() < 1e-8);
        }
        assert!(g.sense(f32::NAN, 0.0, 50.0).psi_d_wb.is_finite());
        assert_eq!(
            GridFlux::new((axis, axis), &temps, &psi[1..], (4e-4, 9e-4), W),
            Err(GridShapeError)
        );
    }
}

//! The analytic saturated IPMSM every crate's tests use (and `tablegen synth` writes): a
//! co-energy, so the map is reciprocal (`∂ψd/∂iq = ∂ψq/∂id`), with self- and
//! cross-saturation,
//!
//! ```text
//! W' = ψm·id + Ld/2·id² − (α/3)·Ld·id³/I0 + Lq/2·iq² − (β/4)·Lq·iq⁴/I0² − (κ/2)·(Ld/I0)·id·iq²
//! ψd = ∂W'/∂id = ψm + Ld·id − α·Ld·id²/I0 − ½κ·(Ld/I0)·iq²
//! ψq = ∂W'/∂iq = Lq·iq − β·Lq·iq³/I0² − κ·(Ld/I0)·id·iq
//! ```
//!
//! with `ψm(θm) = ψm·(1 + α_ψ·(θm − 20 °C))`; and [`sample`], which puts any flux function on
//! a [`Grid`] as an [`OwnedFluxMap`].
use lmc_core::drive::{DEFAULT_TEMP_REF_C, DriveParams};
use lmc_core::fluxmap::params::{FluxMapParams, IronLoss};
pub use lmc_io::OwnedFluxMap;
use lmc_io::{Error, NamedFluxMapMotor};

/// The constants of the analytic machine (SI, peak).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturated {
    /// Magnet flux ψm at 20 °C (Wb).
    pub psi_m: f64,
    /// Small-signal d inductance Ld (H).
    pub ld: f64,
    /// Small-signal q inductance Lq (H).
    pub lq: f64,
    /// Saturation current I0 (A).
    pub i0: f64,
    /// d self-saturation α.
    pub alpha: f64,
    /// q self-saturation β.
    pub beta: f64,
    /// Cross-saturation κ.
    pub kappa: f64,
    /// Relative change of ψm per kelvin of magnet temperature α_ψ (1/K).
    pub psi_m_temp_coeff: f64,
}

impl Saturated {
    /// Mild saturation on the paper motor's ψm, Ld, Lq: α = 0.15, β = 0.2, κ = 0.3, I0 = 400 A.
    pub const MILD: Saturated = Saturated {
        psi_m: 0.074,
        ld: 375e-6,
        lq: 835e-6,
        i0: 400.0,
        alpha: 0.15,
        beta: 0.2,
        kappa: 0.3,
        psi_m_temp_coeff: 0.0,
    };

    /// Strong saturation: α = κ = 0.3, β = 0.25 (the incremental Lq falls to 25 % of its
    /// small-signal value at 400 A and stays positive to 1.1·Imax).
    pub const STRONG: Saturated = Saturated {
        alpha: 0.3,
        beta: 0.25,
        ..Saturated::MILD
    };

    /// `(ψd, ψq)` (Wb) at `(id, iq)` (A) and 20 °C.
    pub fn flux(&self, id: f64, iq: f64) -> (f64, f64) {
        self.flux_at(id, iq, DEFAULT_TEMP_REF_C)
    }

    /// `(ψd, ψq)` (Wb) at `(id, iq)` (A) and magnet temperature `magnet_c` (°C).
    pub fn flux_at(&self, id: f64, iq: f64, magnet_c: f64) -> (f64, f64) {
        let psi_m = self.psi_m * (1.0 + self.psi_m_temp_coeff * (magnet_c - DEFAULT_TEMP_REF_C));
        let (ld, lq, i0) = (self.ld, self.lq, self.i0);
        let psi_d =
            psi_m + ld * id - self.alpha * ld * id * id / i0 - 0.5 * self.kappa * ld / i0 * iq * iq;
        let psi_q =
            lq * iq - self.beta * lq * iq.powi(3) / (i0 * i0) - self.kappa * ld / i0 * id * iq;
        (psi_d, psi_q)
    }

    /// Torque (N·m) of a `poles`-pole machine at `(id, iq)`, 20 °C: `¾·p·(ψd·iq − ψq·id)`.
    pub fn torque_nm(&self, poles: u32, id: f64, iq: f64) -> f64 {
        let (d, q) = self.flux(id, iq);
        0.75 * f64::from(poles) * (d * iq - q * id)
    }

    /// Its map on `grid` at magnet temperature `magnet_c` (°C).
    pub fn map(&self, grid: &Grid, magnet_c: f64) -> OwnedFluxMap {
        sample(|d, q| self.flux_at(d, q, magnet_c), grid)
    }

    /// A flux-map motor of its map on `grid` at 20 °C with `params` (e.g. [`params`]).
    pub fn motor(
        &self,
        name: &str,
        grid: &Grid,
        params: FluxMapParams,
    ) -> Result<NamedFluxMapMotor, Error> {
        let csv = format!("{name}.csv");
        NamedFluxMapMotor::new(
            name.into(),
            csv.into(),
            self.map(grid, DEFAULT_TEMP_REF_C),
            params,
        )
    }
}

/// The drive the synthetic machine is sold with: the paper's (6 poles, 9.5 mΩ, 240 V,
/// 11 000 rpm, c_str 3e-8) at `i_max`, and eq. 7 on the map's flux with the strong iron loss
/// of the paper's reference \[10\] (c_fe 1.5, γ 1.6).
pub fn params(i_max: f64) -> FluxMapParams {
    FluxMapParams {
        iron: IronLoss::Steinmetz {
            c_fe: 1.5,
            gamma: 1.6,
        },
        drive: DriveParams {
            i_max,
            ..DriveParams::PAPER
        },
    }
}

/// The measured-map issue's bench machine: `flux` on a 5 A grid of ±150 A, 10 poles, 20 mΩ,
/// 145 A, 400 V, 9500 rpm, copper loss only, the motor's loss as the objective.
pub fn bench(
    name: &str,
    flux: impl Fn(f64, f64) -> (f64, f64),
) -> Result<NamedFluxMapMotor, Error> {
    let grid = Grid {
        id_a: axis(-150.0, 150.0, 61),
        iq_a: axis(-150.0, 150.0, 61),
    };
    let kit = params(145.0);
    let params = FluxMapParams {
        iron: IronLoss::Steinmetz {
            c_fe: 0.0,
            gamma: 1.5,
        },
        drive: DriveParams {
            poles: 10,
            rs: 0.02,
            c_str: 0.0,
            i_max: 145.0,
            vdc: 400.0,
            rpm_max: 9500.0,
            objective: lmc_core::drive::Objective::Motor,
            ..kit.drive
        },
    };
    let csv = format!("{name}.csv");
    NamedFluxMapMotor::new(name.into(), csv.into(), sample(flux, &grid), params)
}

/// A rectangular current grid: ascending `id` and `iq` axes (A).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// d-current axis (A).
    pub id_a: Vec<f64>,
    /// q-current axis (A).
    pub iq_a: Vec<f64>,
}

/// `n ≥ 2` equal steps from `lo` to `hi`, both ends included.
pub fn axis(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

impl Grid {
    /// The control's half disc: `id ∈ [−Imax, 0]` in `n_id` nodes, `iq ∈ [−Imax, Imax]` in `n_iq`.
    pub fn half_disc(i_max: f64, n_id: usize, n_iq: usize) -> Grid {
        Grid {
            id_a: axis(-i_max, 0.0, n_id),
            iq_a: axis(-i_max, i_max, n_iq),
        }
    }

    /// Beyond the half disc, for a plant that may overshoot: `id ∈ [−1.1, 0.1]·Imax`,
    /// `iq ∈ [−1.1, 1.1]·Imax`, `n` nodes each.
    pub fn padded(i_max: f64, n: usize) -> Grid {
        Grid {
            id_a: axis(-1.1 * i_max, 0.1 * i_max, n),
            iq_a: axis(-1.1 * i_max, 1.1 * i_max, n),
        }
    }
}

/// `flux(id, iq) → (ψd, ψq)` on `grid` (iq-major, as [`OwnedFluxMap`] stores it), without
/// torque or loss columns.
pub fn sample(flux: impl Fn(f64, f64) -> (f64, f64), grid: &Grid) -> OwnedFluxMap {
    let (mut psi_d_wb, mut psi_q_wb) = (Vec::new(), Vec::new());
    for &iq in &grid.iq_a {
        for &id in &grid.id_a {
            let (d, q) = flux(id, iq);
            psi_d_wb.push(d);
            psi_q_wb.push(q);
        }
    }
    OwnedFluxMap {
        id_a: grid.id_a.clone(),
        iq_a: grid.iq_a.clone(),
        psi_d_wb,
        psi_q_wb,
        torque_nm: None,
        losses_w: Default::default(),
        mirrored: false,
        regularized: Vec::new(),
        smoothed: Vec::new(),
        extrapolated: None,
    }
}

//! The per-tick table of a flux-map motor (f32, bounded work, never panics, never NaN),
//! with the run-time DC-link correction of the paper's Fig. 4 carried over to a saturated
//! machine.
//!
//! Without ohmic drop the voltage limit is the flux limit `|ψ(id, iq)| ≤ λ = Vmax/|ω|`, so
//! the voltage-limited point of a torque curve depends on (torque, λ) alone. λ is indexed by
//! the **equivalent speed** `n_eq = |n|·Vdc_table/Vdc`: the speed at which the table's DC-link
//! voltage gives the same λ. Eight arrays, all f32:
//!
//! * `tmax_nm[n_speed]`, `id_a`, `iq_a[n_speed × n_torque]`: the envelope at the table's Vdc
//!   and the loss-minimizing point with the current limit only (no voltage limit) at
//!   `τ = |T|/T_max`;
//! * `tenv_nm[n_eq]`, `id_fw_a`, `iq_fw_a[n_eq × n_torque]`: the envelope at equivalent speed
//!   and the loss-minimizing point on the flux limit (where the torque curve crosses
//!   `|ψ| = λ` on the side of less field weakening), at `τ = |T|/T_env`;
//! * `psi[2 × n_fd × n_fq]`: ψd and ψq on a uniform grid of `id ∈ [−Imax, 0]`,
//!   `iq ∈ [0, Imax]` (ψd even and ψq odd in iq give the other half), bilinear;
//! * `tbind_nm[n_eq]`: the torque above which the interior point (at the equivalent speed,
//!   the table's Vdc) is beyond the flux limit: the flux-limit test without a grid
//!   evaluation (absent in a table written before it, read as [`TBIND_ABSENT`]: the test
//!   then never fires and the voltage is checked at the interior point);
//! * `flux_margin_eq[n_eq]`: the flux grid's margin against the map per equivalent speed,
//!   measured where the flux can be on that speed's limit (`fill`): the voltage limit the
//!   lookup keeps to is shrunk by it, so a local feature of a measured map (a ridge near the
//!   origin) costs margin only at the speeds whose flux limit passes it (absent in a table
//!   written before it: the header's one [`FluxTableHeader::flux_margin`] everywhere).
//!
//! Both tables store `iq` beside `id`. Per tick: first `T_env` at the equivalent speed — a
//! request beyond it takes the envelope point of the second table (one column), moved onto
//! the flux limit by one gradient step where the envelope is voltage-limited (between nodes
//! the interpolated envelope lies up to ~1 % beyond it), scaled onto the current circle where
//! it is current-limited. Otherwise a torque above `tbind_nm` tells that the interior point
//! is beyond the flux limit: if so, the second table's point and Newton steps on torque
//! and flux limit together (one from a table's point, at most [`FLUX_NEWTON_STEPS`]); if not,
//! the interior point and one Newton step on the torque through the flux grid (the fluxes
//! updated to first order), the flux-limit path taken where those fluxes exceed the limit
//! (from that interior point itself, its flux state giving the first Newton step, if it is
//! less than 5 % beyond: one flux-grid evaluation fewer). Last, a point outside the current
//! circle is scaled onto it. Every output is flagged as in
//! [`crate::table::Flags`].

mod error;
mod halves;
mod lookup;

use crate::table::TickLimits;

pub use crate::fluxmap::fill::{MIN_VDC_FRACTION, fill};
pub use error::FluxTableError;
pub use halves::FluxTable;
pub use lookup::FluxHalf;

/// Most Newton steps (torque and flux limit together) from the flux-limit table's point: it
/// stops after the first step shorter than [`SETTLED_STEP`] (one, from a table's point).
pub const FLUX_NEWTON_STEPS: usize = 4;
/// Most further gradient steps onto the flux limit after one longer than [`SETTLED_STEP`]
/// (`FluxTable::onto_flux_circle`).
pub const FLUX_CIRCLE_STEPS: usize = 2;
/// Longest Newton step onto the flux limit, as a fraction of `Imax`.
pub const MAX_STEP: f32 = 0.05;
/// A last Newton step longer than this (fraction of `Imax`) leaves the point unsettled: its
/// fluxes are evaluated again and it is moved onto the flux limit if beyond it.
pub const SETTLED_STEP: f32 = 0.002;
/// A flux-limited point this much short of its torque (relative) with the request within
/// [`ENVELOPE_BAND`] of the interpolated envelope takes the envelope point instead.
pub const SHORT_OF_TORQUE: f32 = 5e-3;
/// How near the interpolated envelope (relative) a request must be for
/// [`SHORT_OF_TORQUE`] to apply.
pub const ENVELOPE_BAND: f32 = 0.03;
/// Relative inward margin on both limits.
pub const MARGIN: f32 = 1e-4;
/// Largest [`FluxTableHeader::flux_margin`] a table may carry.
pub const MAX_FLUX_MARGIN: f32 = 0.2;

/// Arrays of a flux-map table.
pub const N_ARRAYS: usize = 9;
/// Their names (as in exports and images), in order.
pub const ARRAY_NAMES: [&str; N_ARRAYS] = [
    "tmax_nm",
    "id_a",
    "iq_a",
    "tenv_nm",
    "id_fw_a",
    "iq_fw_a",
    "psi",
    "tbind_nm",
    "flux_margin_eq",
];
/// Arrays of a table written before `tbind_nm` (and `flux_margin_eq`, both last): read, the
/// voltage then tested at the interior point.
pub const N_ARRAYS_WITHOUT_TBIND: usize = 7;
/// Arrays of a table written before `flux_margin_eq` (it is last): read, the header's
/// [`FluxTableHeader::flux_margin`] then kept at every equivalent speed.
pub const N_ARRAYS_WITHOUT_MARGIN: usize = 8;
/// `tbind_nm` of a table written without it: above every torque, so the flux-limit test
/// never fires.
pub const TBIND_ABSENT: f32 = f32::MAX;

/// Grid sizes of a flux-map table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FluxTableLayout {
    /// Speed nodes of the interior table (`0 ..= rpm_max`).
    pub n_speed: usize,
    /// Torque nodes of both tables (`τ = 0 ..= 1`).
    pub n_torque: usize,
    /// Equivalent-speed nodes of the flux-limit table (`0 ..= eq_speed_max`).
    pub n_eq: usize,
    /// d-current nodes of the flux grid.
    pub n_fd: usize,
    /// q-current nodes of the flux grid (`iq ≥ 0`).
    pub n_fq: usize,
}

impl FluxTableLayout {
    /// 48 speeds, 24 torques, 48 equivalent speeds, a 61 × 61 flux grid: 12.2 K values (48 KiB;
    /// the grid fine enough that PM270L8's per-tick torque is within 0.4 % of the exact one
    /// for requests of 2 % of its peak and more, where 41 × 41 missed by 0.8 % near iq ≈ 0 in
    /// deep field weakening, and that a coarse FEA map costs little voltage margin, see `fill`).
    pub const DEFAULT: FluxTableLayout = FluxTableLayout {
        n_speed: 48,
        n_torque: 24,
        n_eq: 48,
        n_fd: 61,
        n_fq: 61,
    };

    /// Values of each array, in the order of [`ARRAY_NAMES`].
    pub fn lengths(&self) -> [usize; N_ARRAYS] {
        let (int, fw) = (self.n_speed * self.n_torque, self.n_eq * self.n_torque);
        [
            self.n_speed,
            int,
            int,
            self.n_eq,
            fw,
            fw,
            2 * self.n_fd * self.n_fq,
            self.n_eq,
            self.n_eq,
        ]
    }

    /// Bytes of f32 data.
    pub fn data_bytes(&self) -> usize {
        4 * self.lengths().iter().sum::<usize>()
    }

    /// Bytes of f32 data of a table written before `tbind_nm` ([`N_ARRAYS_WITHOUT_TBIND`]).
    pub fn data_bytes_without_tbind(&self) -> usize {
        self.data_bytes_of(N_ARRAYS_WITHOUT_TBIND)
    }

    /// Bytes of f32 data of the first `arrays` arrays (a table written before the later ones).
    pub fn data_bytes_of(&self, arrays: usize) -> usize {
        4 * self.lengths().iter().take(arrays).sum::<usize>()
    }

    /// Every axis 2 ..= 256 nodes.
    pub fn is_valid(&self) -> bool {
        [self.n_speed, self.n_torque, self.n_eq, self.n_fd, self.n_fq]
            .iter()
            .all(|n| (2..=256).contains(n))
    }
}

/// The constants a flux-map table's lookup needs: the drive's limits, the flux-limit table's
/// speed axis and the flux grid's margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxTableHeader {
    /// The drive limits every kind carries (current limit, torque constant, Vdc, speeds,
    /// voltage factors).
    pub limits: TickLimits,
    /// Top of the equivalent-speed axis (rpm).
    pub eq_speed_max: f32,
    /// How far (relative) the motor's flux may exceed the table's flux grid over the current
    /// disc, measured by [`fill`] on a grid four times finer (0 ..= 0.2): the largest of
    /// `flux_margin_eq`, which the lookup shrinks the voltage limit by, so that a point on
    /// the table's flux limit is within the motor's; a table without that array keeps to this
    /// one everywhere.
    pub flux_margin: f32,
    /// Grid sizes.
    pub layout: FluxTableLayout,
}

impl FluxTableHeader {
    /// `(1 − r)·m` in f32: the share of `Vdc/√3` the lookup may use
    /// ([`TickLimits::voltage_factor`]).
    pub fn voltage_factor(&self) -> f32 {
        self.limits.voltage_factor()
    }

    /// The header's positive constants by name, in the order of the image and the exports.
    pub fn constants(&self) -> [(&'static str, f32); 6] {
        let l = &self.limits;
        [
            ("torque_const", l.torque_const),
            ("i_max", l.i_max),
            ("vdc", l.vdc),
            ("rpm_max", l.rpm_max),
            ("eq_speed_max", self.eq_speed_max),
            ("rad_s_per_rpm", l.rad_s_per_rpm),
        ]
    }
}

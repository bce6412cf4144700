//! The flux-map table ([`FluxTable`]): the half of `iq ≥ 0`, and for a map whose measured
//! halves differ (measurement noise, a rotor's real asymmetry) the half of `iq < 0` too.
//!
//! A negative torque is solved on the `iq < 0` half as measured: that half is the `iq ≥ 0`
//! half of the map reflected (`iq → −iq`: ψd even, ψq odd), tabulated as any half is, and
//! looked up with the sign of the request (its `iq` comes out negative). A map whose halves
//! are mirror images has one half, which serves both signs, as before.
use super::{FluxHalf, FluxTableError, FluxTableHeader, N_ARRAYS};
use crate::table::{Command, Flags, PerTickTable, TickLimits};

/// A validated flux-map table borrowing its data: the half of `iq ≥ 0`, serving both signs of
/// torque for a map whose halves are mirror images, and for a map whose measured halves
/// differ the half of `iq < 0` too — the `iq ≥ 0` half of the map reflected in iq (ψd even,
/// ψq odd), looked up for negative torques (its `iq` comes out negative).
#[derive(Clone, Copy, Debug)]
pub struct FluxTable<'a> {
    upper: FluxHalf<'a>,
    lower: Option<FluxHalf<'a>>,
}

impl<'a> FluxTable<'a> {
    /// Validate and wrap the data of one half (`arrays` in the order of
    /// [`super::ARRAY_NAMES`]), which serves both signs of torque.
    pub fn new(h: FluxTableHeader, arrays: [&'a [f32]; N_ARRAYS]) -> Result<Self, FluxTableError> {
        Ok(FluxTable {
            upper: FluxHalf::new(h, arrays)?,
            lower: None,
        })
    }

    /// The same table with the half of `iq < 0` (the reflected map's table: header `h`,
    /// `arrays`) for negative torques. Its layout, drive limits and equivalent-speed axis must
    /// be this table's ([`FluxTableError::HalvesDiffer`] otherwise).
    pub fn with_lower_half(
        self,
        h: FluxTableHeader,
        arrays: [&'a [f32]; N_ARRAYS],
    ) -> Result<Self, FluxTableError> {
        let u = self.upper.header();
        if h.layout != u.layout || h.limits != u.limits || h.eq_speed_max != u.eq_speed_max {
            return Err(FluxTableError::HalvesDiffer);
        }
        let lower = FluxHalf::new(h, arrays)?.with_flags(self.upper.carried_flags());
        Ok(FluxTable {
            lower: Some(lower),
            ..self
        })
    }

    /// The same table, every lookup of which also carries `flags` (a set's blend outside its
    /// temperature range: [`Flags::TEMPERATURE_CLAMPED`]).
    pub fn with_flags(self, flags: Flags) -> Self {
        FluxTable {
            upper: self.upper.with_flags(flags),
            lower: self.lower.map(|l| l.with_flags(flags)),
        }
    }

    /// The flags every lookup carries ([`Self::with_flags`]; empty for a plain table).
    pub fn carried_flags(&self) -> Flags {
        self.upper.carried_flags()
    }

    /// The header (of the `iq ≥ 0` half; the other half's differs only in its flux margin).
    pub fn header(&self) -> &FluxTableHeader {
        self.upper.header()
    }

    /// Maximum torque (N·m) at each speed node of the `iq ≥ 0` half's interior table.
    pub fn tmax_nm(&self) -> &'a [f32] {
        self.upper.tmax_nm()
    }

    /// The `iq ≥ 0` half (both signs of torque where there is no other).
    pub fn upper(&self) -> &FluxHalf<'a> {
        &self.upper
    }

    /// The `iq < 0` half (reflected), for a map whose measured halves differ.
    pub fn lower(&self) -> Option<&FluxHalf<'a>> {
        self.lower.as_ref()
    }

    /// The `iq ≥ 0` half's arrays, in the order of [`super::ARRAY_NAMES`].
    pub fn arrays(&self) -> [&'a [f32]; N_ARRAYS] {
        self.upper.arrays()
    }

    /// `(ψd, ψq)` (Wb) at `(id, iq)` (A) from the flux grid of the half `iq` is on: the model
    /// the per-tick path works on (for checks against the motor's own map).
    pub fn flux_wb(&self, id_a: f32, iq_a: f32) -> (f32, f32) {
        match &self.lower {
            Some(l) if iq_a < 0.0 => {
                let (d, q) = l.flux_wb(id_a, -iq_a);
                (d, -q)
            }
            _ => self.upper.flux_wb(id_a, iq_a),
        }
    }

    /// The per-tick path ([`FluxHalf::lookup`]) on the half of the request's sign.
    #[inline]
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        // By reference: a half is too large to copy on the per-tick path.
        match &self.lower {
            Some(l) if torque_nm < 0.0 => l.lookup(torque_nm, speed_rpm, vdc),
            _ => self.upper.lookup(torque_nm, speed_rpm, vdc),
        }
    }

    /// Fill `tbind_nm` of the `iq ≥ 0` half ([`FluxHalf::fill_bind_torques`]).
    pub(crate) fn fill_bind_torques(&self, out: &mut [f32]) {
        self.upper.fill_bind_torques(out);
    }
}

impl PerTickTable for FluxTable<'_> {
    fn kind_name(&self) -> &'static str {
        "flux-map"
    }
    #[inline]
    fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        FluxTable::lookup(self, torque_nm, speed_rpm, vdc)
    }
    fn limits(&self) -> &TickLimits {
        &self.upper.header().limits
    }
    fn tmax_nm(&self) -> &[f32] {
        self.upper.tmax_nm()
    }
    fn carried_flags(&self) -> Flags {
        self.upper.carried_flags()
    }
    fn data_bytes(&self) -> usize {
        let one = self.upper.header().layout.data_bytes();
        if self.lower.is_some() { 2 * one } else { one }
    }
}

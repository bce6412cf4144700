//! A per-tick table of either kind behind one lookup: what an image of unknown kind
//! ([`crate::image::parse`]) becomes, e.g. in the C library.
use super::fluxmap::FluxTable;
use super::{Command, Table};

/// A validated table of either kind, borrowing its data.
///
/// No allocator here, so no boxing: the enum is as large as its larger kind (the constant
/// table's start grid, 2.7 KB), which is what firmware statically reserves anyway.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub enum AnyTable<'a> {
    /// Constant parameters ([`Table`]).
    Constant(Table<'a>),
    /// A flux map ([`FluxTable`]).
    FluxMap(FluxTable<'a>),
}

impl AnyTable<'_> {
    /// The per-tick lookup of the kind: torque (N·m), mechanical speed (rpm), measured
    /// DC-link voltage (V) → current references ([`Table::lookup`], [`FluxTable::lookup`]).
    #[inline]
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        match self {
            AnyTable::Constant(t) => t.lookup(torque_nm, speed_rpm, vdc),
            AnyTable::FluxMap(t) => t.lookup(torque_nm, speed_rpm, vdc),
        }
    }
}

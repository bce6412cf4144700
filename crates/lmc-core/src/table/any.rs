//! A per-tick table of either kind behind one seam ([`PerTickTable`]): what an image of
//! unknown kind ([`crate::image::parse`]) becomes, e.g. in the C library. The dispatch over
//! the kinds is written once, in [`each_table!`](crate::each_table).
use super::fluxmap::FluxTable;
use super::{Command, Flags, PerTickTable, Table, TickLimits};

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

/// `each_table!(EXPR, ENUM, t => BODY)`: `BODY` with `t` bound to the table of whichever
/// kind the value `EXPR` of enum `ENUM` (with variants `Constant` and `FluxMap`) holds — the
/// one place the kinds are listed for dispatch ([`AnyTable`] here, the owned tables of
/// `lmc-io`). A third kind is one more line here.
#[macro_export]
macro_rules! each_table {
    ($value:expr, $enum:ident, $t:ident => $body:expr) => {
        match $value {
            $enum::Constant($t) => $body,
            $enum::FluxMap($t) => $body,
        }
    };
}

impl PerTickTable for AnyTable<'_> {
    fn kind_name(&self) -> &'static str {
        crate::each_table!(self, AnyTable, t => t.kind_name())
    }
    #[inline]
    fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        crate::each_table!(self, AnyTable, t => t.lookup(torque_nm, speed_rpm, vdc))
    }
    fn lookup_block(&self, torque_nm: &[f32], speed_rpm: &[f32], vdc: &[f32], out: &mut [Command]) {
        crate::each_table!(self, AnyTable, t => t.lookup_block(torque_nm, speed_rpm, vdc, out))
    }
    fn limits(&self) -> &TickLimits {
        crate::each_table!(self, AnyTable, t => t.limits())
    }
    fn tmax_nm(&self) -> &[f32] {
        crate::each_table!(self, AnyTable, t => PerTickTable::tmax_nm(t))
    }
    fn carried_flags(&self) -> Flags {
        crate::each_table!(self, AnyTable, t => t.carried_flags())
    }
    fn data_bytes(&self) -> usize {
        crate::each_table!(self, AnyTable, t => t.data_bytes())
    }
}

impl AnyTable<'_> {
    /// The per-tick lookup of the kind ([`PerTickTable::lookup`]), callable without the
    /// trait in scope.
    #[inline]
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        PerTickTable::lookup(self, torque_nm, speed_rpm, vdc)
    }
}

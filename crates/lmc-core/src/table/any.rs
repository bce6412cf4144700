//! A per-tick table of either kind behind one seam ([`PerTickTable`]): what an image of
//! unknown kind ([`crate::image::parse`]) becomes, e.g. in the C library. The dispatch over
//! the kinds is written once, in [`each_table!`](crate::each_table).
use super::fluxmap::FluxTable;
use super::{Command, PerTickTable, Table};

/// A validated table of either kind, borrowing its data.
///
/// No allocator here, so no boxing: the enum is as large as its larger kind (the constant
/// table's start grid, 2.8 KB), which is what firmware statically reserves anyway.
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

/// `per_tick_by_kind!(TYPE, ENUM, t => TABLE)`: implement [`PerTickTable`] for `TYPE`, an
/// enum `ENUM` over the kinds, by forwarding every method to `TABLE` (an expression of `t`, the
/// kind's value, giving that kind's table) — the one forwarding impl, used by [`AnyTable`] and
/// the owned tables of `lmc-io`.
#[macro_export]
macro_rules! per_tick_by_kind {
    ($ty:ty, $enum:ident, $t:ident => $table:expr) => {
        impl $crate::table::PerTickTable for $ty {
            fn kind_name(&self) -> &'static str {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::kind_name($table))
            }
            #[inline]
            fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> $crate::table::Command {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::lookup($table, torque_nm, speed_rpm, vdc))
            }
            fn lookup_block(
                &self,
                torque_nm: &[f32],
                speed_rpm: &[f32],
                vdc: &[f32],
                out: &mut [$crate::table::Command],
            ) {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::lookup_block($table, torque_nm, speed_rpm, vdc, out))
            }
            fn limits(&self) -> &$crate::table::TickLimits {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::limits($table))
            }
            fn tmax_nm(&self) -> &[f32] {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::tmax_nm($table))
            }
            fn carried_flags(&self) -> $crate::table::Flags {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::carried_flags($table))
            }
            fn data_bytes(&self) -> usize {
                $crate::each_table!(self, $enum, $t => $crate::table::PerTickTable::data_bytes($table))
            }
        }
    };
}

crate::per_tick_by_kind!(AnyTable<'_>, AnyTable, t => t);

impl AnyTable<'_> {
    /// The same table, every lookup of which also carries `flags` (a set's blend outside its
    /// temperature range: [`super::Flags::TEMPERATURE_CLAMPED`]).
    pub fn with_flags(self, flags: super::Flags) -> Self {
        match self {
            AnyTable::Constant(t) => AnyTable::Constant(t.with_flags(flags)),
            AnyTable::FluxMap(t) => AnyTable::FluxMap(t.with_flags(flags)),
        }
    }

    /// The per-tick lookup of the kind ([`PerTickTable::lookup`]), callable without the
    /// trait in scope.
    #[inline]
    pub fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command {
        PerTickTable::lookup(self, torque_nm, speed_rpm, vdc)
    }
}

//! The per-tick lookup and what it returns.
use lmc_core::table::{Command, Flags};

use crate::storage::{self, lmc_table};

/// One per-tick output: the current references and what the lookup did.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct lmc_command {
    /// d-axis current reference (A, peak; d axis on the magnet, so ≤ 0 in field weakening).
    pub id_a: f32,
    /// q-axis current reference (A, peak; its sign is the torque's).
    pub iq_a: f32,
    /// Torque (N·m) the references make on the table's model.
    pub torque_nm: f32,
    /// `LMC_FLAG_*` bits: the Rust `lmc_core::table::Flags` bits, plus [`LMC_FLAG_NO_TABLE`].
    pub flags: u32,
}

/// The torque request was NaN or ±∞ and was replaced by 0 N·m.
pub const LMC_FLAG_TORQUE_INVALID: u32 = 1 << 0;
/// The speed was NaN or ±∞: `rpm_max` was assumed and the torque set to 0 N·m.
pub const LMC_FLAG_SPEED_INVALID: u32 = 1 << 1;
/// The DC-link voltage was NaN, ±∞ or ≤ 0 V: 0 V was assumed.
pub const LMC_FLAG_VDC_INVALID: u32 = 1 << 2;
/// |speed| > the table's `rpm_max` (rpm): read at `rpm_max`, limits checked at the speed.
pub const LMC_FLAG_SPEED_BEYOND_TABLE: u32 = 1 << 3;
/// Moved onto the voltage limit for the measured DC-link voltage.
pub const LMC_FLAG_VOLTAGE_LIMITED: u32 = 1 << 4;
/// Moved onto the current limit (A).
pub const LMC_FLAG_CURRENT_LIMITED: u32 = 1 << 5;
/// The torque was reduced to the most the machine makes at this speed and voltage.
pub const LMC_FLAG_DERATED: u32 = 1 << 6;
/// No current within the current limit meets the voltage limit: zero-torque, least-flux
/// output, still beyond the voltage limit.
pub const LMC_FLAG_UNREACHABLE: u32 = 1 << 7;
/// The corrections did not land inside both limits; the envelope point was used.
pub const LMC_FLAG_FALLBACK: u32 = 1 << 8;
/// The table is a set's blend at a magnet temperature outside the set's range (or NaN):
/// the nearest (for NaN the coldest) slice was used.
pub const LMC_FLAG_TEMPERATURE_CLAMPED: u32 = 1 << 9;
/// C only: the table pointer was NULL or not a table; the command is zero.
pub const LMC_FLAG_NO_TABLE: u32 = 1 << 16;

// The C bits are the Rust bits (checked when this library compiles).
const _: () = {
    assert!(LMC_FLAG_TORQUE_INVALID == Flags::TORQUE_INVALID.bits() as u32);
    assert!(LMC_FLAG_SPEED_INVALID == Flags::SPEED_INVALID.bits() as u32);
    assert!(LMC_FLAG_VDC_INVALID == Flags::VDC_INVALID.bits() as u32);
    assert!(LMC_FLAG_SPEED_BEYOND_TABLE == Flags::SPEED_BEYOND_TABLE.bits() as u32);
    assert!(LMC_FLAG_VOLTAGE_LIMITED == Flags::VOLTAGE_LIMITED.bits() as u32);
    assert!(LMC_FLAG_CURRENT_LIMITED == Flags::CURRENT_LIMITED.bits() as u32);
    assert!(LMC_FLAG_DERATED == Flags::DERATED.bits() as u32);
    assert!(LMC_FLAG_UNREACHABLE == Flags::UNREACHABLE.bits() as u32);
    assert!(LMC_FLAG_FALLBACK == Flags::FALLBACK.bits() as u32);
    assert!(LMC_FLAG_TEMPERATURE_CLAMPED == Flags::TEMPERATURE_CLAMPED.bits() as u32);
    assert!(Flags::all().bits() as u32 & LMC_FLAG_NO_TABLE == 0);
};

impl From<Command> for lmc_command {
    fn from(c: Command) -> Self {
        lmc_command {
            id_a: c.id_a,
            iq_a: c.iq_a,
            torque_nm: c.torque_nm,
            flags: u32::from(c.flags.bits()),
        }
    }
}

/// The zero command of a call without a table.
const NO_TABLE: lmc_command = lmc_command {
    id_a: 0.0,
    iq_a: 0.0,
    torque_nm: 0.0,
    flags: LMC_FLAG_NO_TABLE,
};

/// The per-tick lookup (either table kind): torque request `torque_nm` (N·m, signed),
/// mechanical speed `speed_rpm` (rpm, signed), measured DC-link voltage `vdc_v` (V) → the
/// loss-minimizing current references within the current limit and the voltage limit at
/// `vdc_v`. Bounded work, no NaN out: bad inputs give a safe output with flags set; a NULL
/// or invalid `table` gives the zero command with [`LMC_FLAG_NO_TABLE`]. Equal bit for bit
/// to the Rust `lookup` of the same table.
///
/// # Safety
/// `table` is NULL or a handle from `lmc_table_from_*` whose storage and data are alive.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_lookup(
    table: *const lmc_table,
    torque_nm: f32,
    speed_rpm: f32,
    vdc_v: f32,
) -> lmc_command {
    // SAFETY: the caller's contract above is `storage::get`'s.
    match unsafe { storage::get(table) } {
        Ok(t) => t.lookup(torque_nm, speed_rpm, vdc_v).into(),
        Err(_) => NO_TABLE,
    }
}

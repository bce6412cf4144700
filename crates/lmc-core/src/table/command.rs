//! What every per-tick lookup returns, whatever the table's kind: the current references
//! ([`Command`]) and what the lookup did to get them ([`Flags`]).
use bitflags::bitflags;

bitflags! {
    /// What the per-tick path did to produce a [`Command`]. Empty: a plain table value.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
    pub struct Flags: u16 {
        /// The torque command was NaN/∞ and was replaced by 0.
        const TORQUE_INVALID = 1 << 0;
        /// The speed was NaN/∞: assumed `rpm_max`, torque set to 0.
        const SPEED_INVALID = 1 << 1;
        /// The DC-link voltage was NaN/∞/≤ 0: assumed 0 V.
        const VDC_INVALID = 1 << 2;
        /// `|speed| > rpm_max`: the table was read at `rpm_max`; limits checked at the
        /// actual speed.
        const SPEED_BEYOND_TABLE = 1 << 3;
        /// Moved onto the voltage ellipse (run-time Vdc correction).
        const VOLTAGE_LIMITED = 1 << 4;
        /// Moved onto the current circle.
        const CURRENT_LIMITED = 1 << 5;
        /// The torque was reduced to the envelope at the actual speed and Vdc.
        const DERATED = 1 << 6;
        /// No current inside the circle meets the voltage limit; the output is the
        /// least-flux current (zero torque) and violates the voltage limit.
        const UNREACHABLE = 1 << 7;
        /// The corrections did not land inside both limits; the envelope point was used.
        const FALLBACK = 1 << 8;
        /// The table is a set's blend at a magnet temperature outside the set's range (or
        /// NaN): the nearest slice was used ([`crate::image::set`]).
        const TEMPERATURE_CLAMPED = 1 << 9;
    }
}

/// One per-tick output: the current references.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// d current reference (A, peak).
    pub id_a: f32,
    /// q current reference (A, peak).
    pub iq_a: f32,
    /// Torque (N·m) that `(id_a, iq_a)` makes by eq. 5.
    pub torque_nm: f32,
    /// What was done to get here.
    pub flags: Flags,
}

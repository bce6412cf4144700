//! What the per-tick fuzz targets share: the three f32 inputs from 12 bytes, and the checks
//! every lookup's output meets whatever the table (finite; invalid inputs flagged).
use lmc_core::{Command, Flags};

/// `(torque, speed, vdc)` from 12 little-endian bytes.
pub fn inputs(data: &[u8; 12]) -> (f32, f32, f32) {
    let f = |k: usize| f32::from_le_bytes([data[k], data[k + 1], data[k + 2], data[k + 3]]);
    (f(0), f(4), f(8))
}

/// A finite command, each invalid input flagged.
pub fn assert_finite_and_flagged(c: &Command, (t, s, v): (f32, f32, f32)) {
    assert!(c.id_a.is_finite() && c.iq_a.is_finite() && c.torque_nm.is_finite());
    if !t.is_finite() {
        assert!(c.flags.contains(Flags::TORQUE_INVALID));
    }
    if !s.is_finite() {
        assert!(c.flags.contains(Flags::SPEED_INVALID));
    }
    if !(v.is_finite() && v > 0.0) {
        assert!(c.flags.contains(Flags::VDC_INVALID));
    }
}

//! The per-tick lookup with arbitrary f32 inputs: finite output, inside the current circle
//! and (where a point can meet it at all) the actual voltage ellipse, flags set when the
//! output was derated, clamped or the input invalid.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

mod inputs;
use lmc_core::{Motor, TableLayout};
use lmc_io::owned::OwnedTable;

static TABLE: OnceLock<OwnedTable> = OnceLock::new();

fuzz_target!(|data: [u8; 12]| {
    let owned =
        TABLE.get_or_init(|| OwnedTable::generate(&Motor::paper(), TableLayout::DEFAULT).unwrap());
    let (t, s, v) = inputs::inputs(&data);
    let c = owned.table().lookup(t, s, v);
    inputs::assert_finite_and_flagged(&c, (t, s, v));
    let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
    assert!(id.hypot(iq) <= 400.0, "{c:?}");
    // Voltage limit at the actual speed and Vdc, where f32 can resolve it (|speed| up to
    // 4x rpm_max and Vdc >= 1 V; see the table tests).
    if s.is_finite() && s.abs() <= 44_000.0 && v.is_finite() && v >= 1.0 {
        let m = Motor::paper();
        let omega = m.omega(f64::from(s));
        let vmax = f64::from(v) / 3f64.sqrt();
        assert!(
            m.voltage_sq(id, iq, omega).sqrt() <= vmax + 1e-6,
            "{c:?} at {t} {s} {v}"
        );
    }
    if t.is_finite() && c.flags.is_empty() {
        assert!((c.torque_nm - t).abs() <= 1e-3 * t.abs().max(1.0));
    }
});

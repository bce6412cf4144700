//! The flux-map per-tick lookup (PM270L8's table, as the firmware example has it) with
//! arbitrary f32 inputs: finite output inside the current circle, flags set when the input
//! was invalid, the requested torque where nothing limited it. Run under the address
//! sanitizer, it also checks the clamped node reads (`lmc_core`'s `nodes`).
#![no_main]
use libfuzzer_sys::fuzz_target;

mod inputs;
use lmc_core::table::fluxmap::FluxTable;

mod pm270l8 {
    include!("../../firmware/fixtures/pm270l8_table.rs");
}

fuzz_target!(|data: [u8; 12]| {
    let table = FluxTable::new(pm270l8::FLUX_TABLE_HEADER, pm270l8::FLUX_ARRAYS).unwrap();
    let (t, s, v) = inputs::inputs(&data);
    let c = table.lookup(t, s, v);
    inputs::assert_finite_and_flagged(&c, (t, s, v));
    let i_max = pm270l8::FLUX_TABLE_HEADER.limits.i_max;
    assert!(c.id_a.hypot(c.iq_a) <= i_max * (1.0 + 1e-5), "{c:?}");
    if t.is_finite() && c.flags.is_empty() {
        assert!(
            (c.torque_nm - t).abs() <= 1e-2 * t.abs().max(1.0),
            "{c:?} at {t} {s} {v}"
        );
    }
});

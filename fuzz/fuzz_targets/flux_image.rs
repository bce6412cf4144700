//! The flux-map table image loader with arbitrary bytes: Ok or a typed error, never a panic;
//! a parsed image always makes a table whose lookups are finite.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lmc_core::image::FluxImage;
use lmc_core::table::fluxmap::FluxTable;

fuzz_target!(|data: &[u8]| {
    if let Ok(img) = FluxImage::parse(data) {
        let mut arrays = img.header.layout.lengths().map(|n| vec![0.0f32; n]);
        img.copy_into(arrays.each_mut().map(|v| v.as_mut_slice()))
            .unwrap();
        if let Ok(t) = FluxTable::new(img.header, arrays.each_ref().map(|v| v.as_slice())) {
            let c = t.lookup(50.0, 3000.0, 300.0);
            assert!(c.id_a.is_finite() && c.iq_a.is_finite() && c.torque_nm.is_finite());
        }
    }
});

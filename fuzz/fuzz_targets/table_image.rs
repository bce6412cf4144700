//! The binary table loader with arbitrary bytes: Ok or a typed error, never a panic; a
//! parsed image always makes a table whose lookups are finite.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lmc_core::image::TableImage;

fuzz_target!(|data: &[u8]| {
    if let Ok(img) = TableImage::parse(data) {
        let l = img.header.layout;
        let (mut t, mut i) = (vec![0.0; l.n_speed], vec![0.0; l.id_len()]);
        img.copy_into(&mut t, &mut i).unwrap();
        let table = lmc_core::Table::new(img.header, &t, &i).unwrap();
        let c = table.lookup(50.0, 3000.0, 200.0);
        assert!(c.id_a.is_finite() && c.iq_a.is_finite());
    }
});

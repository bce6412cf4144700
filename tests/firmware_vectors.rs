//! The host values shipped with the firmware example (`firmware/fixtures/vectors.rs`) are what the
//! host computes today with the committed table; regenerate them with
//! `firmware/fixtures/regen.sh` when the per-tick path changes on purpose.
use lmc::core::Table;

mod generated {
    include!("../firmware/fixtures/paper_table.rs");
}
#[path = "../firmware/fixtures/vectors.rs"]
mod vectors;

#[test]
fn shipped_firmware_vectors_match_the_host_lookup() {
    let table = Table::new(
        generated::TABLE_HEADER,
        &generated::TABLE_TMAX_NM,
        &generated::TABLE_ID_A,
    )
    .unwrap();
    let mut stale = 0;
    for &(t, s, v, id, iq, flags) in vectors::VECTORS.iter() {
        let c = table.lookup(t, s, v);
        if (c.id_a.to_bits(), c.iq_a.to_bits(), c.flags.bits()) != (id, iq, flags) {
            stale += 1;
        }
    }
    assert_eq!(
        stale,
        0,
        "{stale} of {} firmware vectors are stale",
        vectors::VECTORS.len()
    );
}

mod fluxmap {
    include!("../firmware/fixtures/pm270l8_table.rs");
}
#[path = "../firmware/fixtures/fluxmap_vectors.rs"]
mod fluxmap_vectors;

#[test]
fn shipped_flux_map_vectors_match_the_host_lookup_and_the_table_is_tablegens() {
    use lmc::core::table::fluxmap::FluxTable;
    let table = FluxTable::new(fluxmap::FLUX_TABLE_HEADER, fluxmap::FLUX_ARRAYS).unwrap();
    let stale = fluxmap_vectors::FLUX_VECTORS
        .iter()
        .filter(|&&(t, s, v, id, iq, flags)| {
            let c = table.lookup(t, s, v);
            (c.id_a.to_bits(), c.iq_a.to_bits(), c.flags.bits()) != (id, iq, flags)
        })
        .count();
    assert_eq!(
        stale, 0,
        "{stale} flux-map firmware vectors are stale (firmware/fixtures/regen.sh)"
    );
    // The committed table is what tablegen fills today from the committed map.
    let m = lmc_testkit::pm270l8::motor();
    let fresh = lmc_tablegen::lmc_io::owned::OwnedFluxTable::generate(
        m.motor(),
        lmc_core::table::fluxmap::FluxTableLayout::DEFAULT,
    )
    .unwrap();
    let committed = fluxmap::FLUX_ARRAYS;
    for (k, (a, b)) in fresh.data().arrays.iter().zip(committed).enumerate() {
        assert!(
            a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "array {k} differs"
        );
    }
}

/// The bytes of a `const uint8_t NAME[] = { 0x.., ... };` C array (tablegen's `table.c`).
fn c_array_bytes(source: &str) -> Vec<u8> {
    let body = &source[source.find('{').unwrap() + 1..source.rfind('}').unwrap()];
    body.split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| u8::from_str_radix(t.trim_start_matches("0x"), 16).unwrap())
        .collect()
}

#[test]
fn the_c_firmwares_images_hold_the_rust_firmwares_tables() {
    use lmc::core::image::{AnyImage, parse};
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware-c/fixtures/");
    let paper = c_array_bytes(&std::fs::read_to_string(format!("{dir}paper_table.c")).unwrap());
    let Ok(AnyImage::Constant(img)) = parse(&paper) else {
        panic!("paper_table.c holds a constant-parameter image")
    };
    let (mut tmax, mut id) = (
        vec![0.0; img.header.layout.n_speed],
        vec![0.0; img.header.layout.id_len()],
    );
    img.copy_into(&mut tmax, &mut id).unwrap();
    assert_eq!(img.header, generated::TABLE_HEADER);
    assert!(
        tmax.iter()
            .zip(generated::TABLE_TMAX_NM.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    assert!(
        id.iter()
            .zip(generated::TABLE_ID_A.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let flux = c_array_bytes(&std::fs::read_to_string(format!("{dir}pm270l8_table.c")).unwrap());
    let Ok(AnyImage::FluxMap(img)) = parse(&flux) else {
        panic!("pm270l8_table.c holds a flux-map image")
    };
    assert_eq!(img.header, fluxmap::FLUX_TABLE_HEADER);
    let mut arrays: Vec<Vec<f32>> = fluxmap::FLUX_ARRAYS
        .iter()
        .map(|a| vec![0.0; a.len()])
        .collect();
    let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = &mut arrays[..] else {
        unreachable!()
    };
    img.copy_into([a0, a1, a2, a3, a4, a5, a6, a7, a8]).unwrap();
    for (a, b) in arrays.iter().zip(fluxmap::FLUX_ARRAYS) {
        assert!(
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
}

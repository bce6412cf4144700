//! Defect: flux-map table and image errors had no `Display` (Python showed their Debug text)
//! and the io layer filed map, motor and table failures under one catch-all variant. Each
//! failure now has its own variant, and its message names the values that were wrong.
use std::path::Path;

use lmc_core::image::{FluxImage, ImageError as FluxImageError};
use lmc_core::table::fluxmap::{FluxTableError, FluxTableLayout};
use lmc_io::owned::OwnedFluxTable;
use lmc_io::{AnyMotor, Error, OwnedFluxMap, load_motor_spec, parse_motor_spec};

fn pm270l8() -> std::sync::Arc<lmc_io::NamedFluxMapMotor> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/flux-maps/pm270l8");
    match load_motor_spec(&dir.join("pm270l8.toml")).unwrap() {
        AnyMotor::FluxMap(m) => m,
        AnyMotor::Constant(_) => panic!("a flux-map motor"),
    }
}

#[test]
fn flux_image_errors_name_their_values() {
    let m = pm270l8();
    let table = OwnedFluxTable::generate(m.motor(), FluxTableLayout::DEFAULT).unwrap();
    let good = table.image();
    let mut bad = good.clone();
    bad[100] ^= 0x40;
    let e = FluxImage::parse(&bad).unwrap_err();
    assert!(matches!(e, FluxImageError::BadCrc { stored, computed } if stored != computed));
    assert!(e.to_string().contains("CRC-32 0x"), "{e}");
    let e = FluxImage::parse(&good[..good.len() - 8]).unwrap_err();
    assert_eq!(
        e,
        FluxImageError::BadSize {
            expected: good.len(),
            got: good.len() - 8
        }
    );
    assert!(e.to_string().contains(&good.len().to_string()), "{e}");
    let e = FluxImage::parse(b"NOTATABLE-------").unwrap_err();
    assert!(e.to_string().contains("LMCTABLE"), "{e}");
}

#[test]
fn flux_table_errors_name_the_array_and_the_value() {
    let m = pm270l8();
    let table = OwnedFluxTable::generate(m.motor(), FluxTableLayout::DEFAULT).unwrap();
    let mut data = table.data().clone();
    data.arrays[2][7] = f32::NAN;
    let e = OwnedFluxTable::new(data.clone()).unwrap_err();
    assert!(matches!(
        e,
        FluxTableError::NonFiniteValue {
            array: "iq_a",
            index: 7,
            ..
        }
    ));
    assert!(
        e.to_string().contains("`iq_a`") && e.to_string().contains("index 7"),
        "{e}"
    );
    data.arrays[2].pop();
    let e = OwnedFluxTable::new(data.clone()).unwrap_err();
    assert!(
        e.to_string().contains("`iq_a`") && e.to_string().contains("needs"),
        "{e}"
    );
    data.header.layout.n_eq = 300;
    let e = OwnedFluxTable::new(data.clone()).unwrap_err();
    assert!(e.to_string().contains("n_eq 300"), "{e}");
    let mut data = table.data().clone();
    data.header.vdc = -1.0;
    let e = OwnedFluxTable::new(data).unwrap_err();
    assert!(
        e.to_string().contains("`vdc`") && e.to_string().contains("-1"),
        "{e}"
    );
}

#[test]
fn the_io_layer_files_each_failure_under_its_own_variant() {
    let csv_err =
        OwnedFluxMap::parse("id_a,iq_a,psi_d_wb\n0,0,0\n", Path::new("m.csv")).unwrap_err();
    assert!(matches!(csv_err, Error::FluxMapFile { .. }), "{csv_err:?}");
    let toml = lmc_io::preset("paper")
        .unwrap()
        .to_toml()
        .replace("ld = ", "ld = -");
    let e = parse_motor_spec(&toml, Path::new("p.toml")).unwrap_err();
    assert!(
        matches!(&e, Error::Param { source, .. } if source.param == lmc_core::Param::Ld),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with("p.toml: ") && e.to_string().contains("ld"),
        "{e}"
    );
    let m = pm270l8();
    let mut p = m.params();
    p.drive.i_max = 500.0;
    let e =
        lmc_io::NamedFluxMapMotor::new("x".into(), "m.csv".into(), m.map().clone(), p).unwrap_err();
    assert!(matches!(e, Error::FluxMapMotor { .. }), "{e:?}");
    assert!(e.to_string().contains("500"), "{e}");
}

/// A flux-map image of before the voltage factors (64-byte header) reads as the defaults;
/// today's carries the factors and the flux margin under its CRC.
#[test]
fn a_flux_image_with_the_short_header_reads_as_the_default_factors() {
    let m = pm270l8();
    let table = OwnedFluxTable::generate(m.motor(), FluxTableLayout::DEFAULT).unwrap();
    let image = table.image();
    assert_eq!(u16::from_le_bytes([image[10], image[11]]), 72);
    let mut old = image[..64].to_vec();
    old[10..12].copy_from_slice(&64u16.to_le_bytes());
    old.extend_from_slice(&image[72..image.len() - 4]);
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&old);
    old.extend_from_slice(&crc.to_le_bytes());
    let (new, short) = (
        FluxImage::parse(&image).unwrap(),
        FluxImage::parse(&old).unwrap(),
    );
    // The short header has no flux margin either (images of before read as margin 0).
    assert_eq!(
        lmc_core::table::fluxmap::FluxTableHeader {
            flux_margin: 0.0,
            ..new.header
        },
        short.header
    );
    assert!(new.header.flux_margin > 0.0 && short.header.flux_margin == 0.0);
    assert_eq!(
        (short.header.modulation_limit, short.header.voltage_reserve),
        (1.0, 0.0)
    );
    let mut bad = image.clone();
    bad[62] ^= 0x01; // inside the modulation limit
    assert!(matches!(
        FluxImage::parse(&bad),
        Err(FluxImageError::BadCrc { .. })
    ));
}

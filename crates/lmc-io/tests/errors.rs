//! Defect: flux-map table and image errors had no `Display` (Python showed their Debug text)
//! and the io layer filed map, motor and table failures under one catch-all variant. Each
//! failure now has its own variant, and its message names the values that were wrong.
use std::path::Path;

use lmc_core::image::{FluxImage, ImageError as FluxImageError};
use lmc_core::table::fluxmap::{FluxTableError, FluxTableLayout};
use lmc_io::owned::OwnedFluxTable;
use lmc_io::{Error, OwnedFluxMap, parse_motor_spec};

use lmc_testkit::pm270l8::motor as pm270l8;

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
    data.header.limits.vdc = -1.0;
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
        (
            short.header.limits.modulation_limit,
            short.header.limits.voltage_reserve
        ),
        (1.0, 0.0)
    );
    let mut bad = image.clone();
    bad[62] ^= 0x01; // inside the modulation limit
    assert!(matches!(
        FluxImage::parse(&bad),
        Err(FluxImageError::BadCrc { .. })
    ));
}

/// Flux-map images of before `flux_margin_eq` (eight arrays) and of before `tbind_nm` (seven;
/// their data bytes say so) read: the borrowed table lacks those arrays, a copy has
/// `tbind_nm` [`TBIND_ABSENT`] and `flux_margin_eq` the header's margin at every node, and
/// both look up alike (the header's margin kept everywhere; the voltage checked at the
/// interior point without `tbind_nm`), within the motor's limits and but for one request in
/// 20 as today's table does.
/// A data-bytes field of none of the sizes is refused.
#[test]
fn flux_images_written_before_the_last_arrays_read_and_look_up() {
    use lmc_core::table::fluxmap::{N_ARRAYS, N_ARRAYS_WITHOUT_TBIND, TBIND_ABSENT};
    let m = pm270l8();
    let layout = FluxTableLayout::DEFAULT;
    let table = OwnedFluxTable::generate(m.motor(), layout).unwrap();
    let image = table.image();
    assert!(FluxImage::parse(&image).unwrap().has_margins());
    for arrays in [N_ARRAYS - 1, N_ARRAYS_WITHOUT_TBIND] {
        let data = layout.data_bytes_of(arrays);
        let mut old = image[..72 + data].to_vec();
        old[56..60].copy_from_slice(&(data as u32).to_le_bytes());
        let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&old);
        old.extend_from_slice(&crc.to_le_bytes());
        // 4-byte aligned for the borrow in place.
        let words: Vec<u32> = old
            .chunks(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let aligned: &[u8] = bytemuck::cast_slice(&words);
        let img = FluxImage::parse(aligned).unwrap();
        assert!(!img.has_margins());
        assert_eq!(img.has_tbind(), arrays > N_ARRAYS_WITHOUT_TBIND);
        let borrowed = img.table().unwrap();
        let copied = OwnedFluxTable::from_image(&img).unwrap();
        let [.., tbind, margins] = copied.table().arrays();
        assert!(borrowed.arrays()[arrays..].iter().all(|a| a.is_empty()));
        let margin = img.header.flux_margin;
        assert!(margins.len() == layout.n_eq && margins.iter().all(|&v| v == margin));
        if arrays == N_ARRAYS_WITHOUT_TBIND {
            assert!(tbind.iter().all(|&t| t == TBIND_ABSENT));
        }
        let (worst_i, worst_v, differ) = compare_lookups(&m, &borrowed, &copied, &table);
        assert!(
            worst_i <= 0.0 && worst_v <= 1e-3,
            "{arrays} arrays: current {worst_i:e}, voltage {worst_v:e}"
        );
        // The truncated data were made for today's margins per equivalent speed, the old
        // lookup keeps to the largest: some flux-limited requests move (as the C library's
        // host test allows, one in 20).
        println!("{arrays} arrays: {differ} of 600 lookups differ from today's table");
        assert!(
            differ <= 30,
            "{arrays} arrays: {differ} of 600 lookups differ from today's table"
        );
        let mut bad = old.clone();
        bad[56..60].copy_from_slice(&((data + 4) as u32).to_le_bytes());
        assert!(matches!(
            FluxImage::parse(&bad),
            Err(FluxImageError::BadSize { .. })
        ));
    }
}

/// 600 lookups over speed, DC link and torque: the borrowed and the copied old table alike
/// bit for bit; their worst current and voltage beyond the motor's limits (relative) and how
/// many differ from today's table (flags, or currents by more than 1 % of Imax).
fn compare_lookups(
    m: &lmc_io::NamedFluxMapMotor,
    borrowed: &lmc_core::table::fluxmap::FluxTable<'_>,
    copied: &OwnedFluxTable,
    today: &OwnedFluxTable,
) -> (f64, f64, usize) {
    use lmc_core::MachineModel;
    let model = m.motor();
    let d = *model.drive();
    let (mut worst_i, mut worst_v, mut differ) = (0.0f64, f64::NEG_INFINITY, 0);
    for k in 0..600 {
        let speed = d.rpm_max * ((k % 25) as f64 / 12.0 - 1.0);
        let vdc = d.vdc * (0.6 + 0.4 * ((k / 25) % 6) as f64 / 5.0);
        let t = model.max_torque(speed, vdc).unwrap().torque_nm * ((k / 150) as f64 / 3.0);
        let (t, s, v) = (t as f32, speed as f32, vdc as f32);
        let (a, b, new) = (
            borrowed.lookup(t, s, v),
            copied.table().lookup(t, s, v),
            today.table().lookup(t, s, v),
        );
        assert_eq!(
            (a.id_a.to_bits(), a.iq_a.to_bits(), a.flags),
            (b.id_a.to_bits(), b.iq_a.to_bits(), b.flags)
        );
        let (id, iq) = (f64::from(a.id_a), f64::from(a.iq_a));
        worst_i = worst_i.max(id.hypot(iq) / d.i_max - 1.0);
        let omega = model.omega(speed);
        worst_v = worst_v.max(model.voltage_sq(id, iq, omega).sqrt() / model.vmax(vdc) - 1.0);
        let gap = f64::from(a.id_a - new.id_a).hypot(f64::from(a.iq_a - new.iq_a));
        differ += usize::from(a.flags != new.flags || gap > 0.01 * d.i_max);
    }
    (worst_i, worst_v, differ)
}

/// Defect (a new user's first hour): the missing-key message ran unit and meaning together
/// ("ohmstator"), and a misspelt key got no suggestion.
#[test]
fn a_missing_key_reads_well_and_a_misspelt_one_gets_the_nearest_name() {
    let paper = lmc_io::preset("paper").unwrap().to_toml();
    let at = std::path::Path::new("m.toml");
    let without_rs: String = paper
        .lines()
        .filter(|l| !l.starts_with("rs ="))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = lmc_io::parse_motor(&without_rs, at)
        .unwrap_err()
        .to_string();
    assert!(e.contains("rs (ohm, stator phase resistance)"), "{e}");
    let misspelt = paper.replace("psi_m =", "psim =");
    let e = lmc_io::parse_motor(&misspelt, at).unwrap_err().to_string();
    assert!(e.contains("did you mean `psi_m`?"), "{e}");
    let flux = std::fs::read_to_string(lmc_testkit::pm270l8::toml_path()).unwrap();
    let e = parse_motor_spec(
        &flux.replace("rpm_max", "rpm_mx"),
        &lmc_testkit::pm270l8::dir().join("m.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("did you mean `rpm_max`?"), "{e}");
}

/// A file with several problems gets all of them in one error, a line each: of the keys
/// (unknown, missing, wrong type) in both kinds of file, and of the rules (two parameters
/// out of range).
#[test]
fn every_problem_of_a_file_is_reported_at_once() {
    let paper = lmc_io::preset("paper").unwrap().to_toml();
    let at = std::path::Path::new("m.toml");
    let bad: String = paper
        .lines()
        .filter(|l| !l.starts_with("rs ="))
        .map(|l| {
            l.replace("psi_m =", "psim =")
                .replace("poles = 6", "poles = 6.5")
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let e = lmc_io::parse_motor(&bad, at).unwrap_err().to_string();
    // missing `rs`, missing `psi_m`, unknown `psim`, fractional poles.
    assert!(e.contains("4 problems:"), "{e}");
    for want in [
        "unknown key `psim`",
        "did you mean `psi_m`",
        "missing key `rs`",
        "missing key `psi_m`",
        "`poles` must be a whole number",
    ] {
        assert!(e.contains(want), "{want}: {e}");
    }
    assert_eq!(e.lines().count(), 5, "{e}");
    let rules = paper
        .replace("i_max = ", "i_max = -")
        .replace("gamma = 1.5", "gamma = 15.0");
    let e = lmc_io::parse_motor(&rules, at).unwrap_err().to_string();
    assert!(
        e.contains("2 problems:") && e.contains("i_max") && e.contains("gamma"),
        "{e}"
    );
    let flux = std::fs::read_to_string(lmc_testkit::pm270l8::toml_path()).unwrap();
    let e = parse_motor_spec(
        &flux
            .replace("rpm_max", "rpm_mx")
            .replace("poles = 8", "poles = 8.5"),
        &lmc_testkit::pm270l8::dir().join("m.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("2 problems:") && e.contains("rpm_mx") && e.contains("`poles`"),
        "{e}"
    );
}

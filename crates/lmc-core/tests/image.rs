//! The binary table image: round trip, the version-1 layout still read, one parse entry
//! for either kind, and every corruption a typed error.
use lmc_core::image::constant::{HEADER_BYTES, SHORT_HEADER_BYTES};
use lmc_core::image::{
    AnyImage, ImageError, Kind, MotorRecord, TableImage, encode, image_len, parse as parse_any,
    version_and_kind,
};
use lmc_core::table::fill;
use lmc_core::{Motor, TableError, TableLayout};

/// The same table in the version-1 layout of before (no kind tag, fields 4 bytes earlier):
/// how older `table.bin` files look.
fn as_v1(v2: &[u8]) -> Vec<u8> {
    // Version 1: 80-byte header, the fields 4 bytes earlier (no kind tag), no voltage factors.
    let mut b = vec![0u8; SHORT_HEADER_BYTES];
    b[..8].copy_from_slice(&v2[..8]);
    b[8..10].copy_from_slice(&1u16.to_le_bytes());
    b[10..12].copy_from_slice(&(SHORT_HEADER_BYTES as u16).to_le_bytes());
    b[12..72].copy_from_slice(&v2[16..76]);
    b.extend_from_slice(&v2[HEADER_BYTES..]);
    let n = b.len();
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&b[..n - 4]);
    b[n - 4..].copy_from_slice(&crc.to_le_bytes());
    b
}

fn image(layout: TableLayout) -> (Vec<u8>, Vec<f32>, Vec<f32>) {
    let motor = Motor::paper();
    let mut tmax = vec![0.0; layout.n_speed];
    let mut id = vec![0.0; layout.id_len()];
    let header = fill(&motor, layout, &mut tmax, &mut id).unwrap();
    let mut bytes = vec![0u8; image_len(layout)];
    let n = encode(&header, &MotorRecord::of(&motor), &tmax, &id, &mut bytes).unwrap();
    assert_eq!(n, bytes.len());
    (bytes, tmax, id)
}

/// Bytes copied into a 4-byte aligned buffer, then viewed as `&[u8]`.
fn aligned(bytes: &[u8]) -> Vec<u32> {
    let mut words = vec![0u32; bytes.len().div_ceil(4)];
    for (k, b) in bytes.iter().enumerate() {
        words[k / 4] |= u32::from(*b) << (8 * (k % 4));
    }
    words
}

#[test]
fn round_trip_borrowed_and_copied() {
    let layout = TableLayout::DEFAULT;
    let (bytes, tmax, id) = image(layout);
    assert_eq!(bytes.len(), HEADER_BYTES + 8448 + 4);
    let words = aligned(&bytes);
    let view: &[u8] = &bytemuck::cast_slice::<u32, u8>(&words)[..bytes.len()];
    let img = TableImage::parse(view).unwrap();
    let table = img.table().unwrap();
    assert_eq!(table.tmax_nm(), &tmax[..]);
    assert_eq!(table.id_a(), &id[..]);
    assert_eq!(img.record.poles, 6);
    let (mut t2, mut i2) = (vec![0.0; tmax.len()], vec![0.0; id.len()]);
    TableImage::parse(&bytes)
        .unwrap()
        .copy_into(&mut t2, &mut i2)
        .unwrap();
    assert_eq!((t2, i2), (tmax, id));
}

#[test]
fn misaligned_data_cannot_be_borrowed_but_can_be_copied() {
    let layout = TableLayout {
        n_speed: 4,
        n_torque: 3,
    };
    let (bytes, tmax, _) = image(layout);
    let mut shifted = vec![0u8];
    shifted.extend_from_slice(&bytes);
    let words = aligned(&shifted);
    let view = &bytemuck::cast_slice::<u32, u8>(&words)[1..1 + bytes.len()];
    let img = TableImage::parse(view).unwrap();
    assert_eq!(img.table().err(), Some(ImageError::Misaligned));
    let (mut t, mut i) = (vec![0.0; 4], vec![0.0; 12]);
    img.copy_into(&mut t, &mut i).unwrap();
    assert_eq!(t, tmax);
}

#[test]
fn corruptions_are_typed_errors() {
    let (bytes, _, _) = image(TableLayout {
        n_speed: 8,
        n_torque: 5,
    });
    let parse = |b: &[u8]| TableImage::parse(b).map(|_| ());
    assert!(parse(&bytes).is_ok());
    let mut b = bytes.clone();
    b[0] = b'X';
    assert_eq!(parse(&b), Err(ImageError::BadMagic));
    let mut b = bytes.clone();
    b[8] = 3;
    assert_eq!(
        parse(&b),
        Err(ImageError::UnsupportedVersion {
            version: 3,
            kind: 0
        })
    );
    let mut b = bytes.clone();
    b[12] = 1; // says flux map
    assert!(matches!(
        parse(&b),
        Err(ImageError::UnsupportedVersion { .. })
    ));
    assert!(matches!(
        parse(&bytes[..bytes.len() - 1]),
        Err(ImageError::BadSize { .. })
    ));
    assert!(matches!(parse(&bytes[..10]), Err(ImageError::BadMagic)));
    assert!(matches!(parse(&[]), Err(ImageError::BadMagic)));
    let mut b = bytes.clone();
    b.push(0);
    assert!(matches!(parse(&b), Err(ImageError::BadSize { .. })));
    let mut b = bytes.clone();
    b[HEADER_BYTES + 7] ^= 0x40;
    assert!(matches!(parse(&b), Err(ImageError::BadCrc { .. })));
    let e = parse(&b).unwrap_err().to_string();
    assert!(e.contains("CRC-32 0x"), "{e}");
    // Every single-bit flip anywhere is caught.
    for k in 0..bytes.len() {
        let mut b = bytes.clone();
        b[k] ^= 1;
        assert!(parse(&b).is_err(), "bit flip at byte {k} not detected");
    }
}

#[test]
fn a_bad_value_behind_a_valid_crc_is_rejected() {
    let (mut bytes, _, _) = image(TableLayout {
        n_speed: 4,
        n_torque: 3,
    });
    let n = bytes.len();
    // id_a[0] := NaN, then re-seal the CRC.
    bytes[HEADER_BYTES + 16..HEADER_BYTES + 20].copy_from_slice(&f32::NAN.to_le_bytes());
    let crc = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC).checksum(&bytes[..n - 4]);
    bytes[n - 4..].copy_from_slice(&crc.to_le_bytes());
    assert_eq!(
        TableImage::parse(&bytes).err(),
        Some(ImageError::Table(TableError::BadValue {
            what: "id_a",
            index: 0
        }))
    );
}

/// A `table.bin` of the version-1 layout stays readable and gives the same table; every bit
/// flip of it is caught too.
#[test]
fn a_version_1_image_reads_as_the_same_table() {
    let (v2, tmax, id) = image(TableLayout {
        n_speed: 8,
        n_torque: 5,
    });
    let v1 = as_v1(&v2);
    assert_eq!(version_and_kind(&v1), Ok((1, Kind::Constant)));
    assert_eq!(version_and_kind(&v2), Ok((2, Kind::Constant)));
    let (a, b) = (
        TableImage::parse(&v1).unwrap(),
        TableImage::parse(&v2).unwrap(),
    );
    assert_eq!((a.header, a.record), (b.header, b.record));
    let (mut t, mut i) = (vec![0.0; tmax.len()], vec![0.0; id.len()]);
    a.copy_into(&mut t, &mut i).unwrap();
    assert_eq!((t, i), (tmax, id));
    for k in 0..v1.len() {
        let mut b = v1.clone();
        b[k] ^= 1;
        assert!(
            TableImage::parse(&b).is_err(),
            "bit flip at byte {k} not detected"
        );
    }
}

/// One parse entry returns either kind.
#[test]
fn one_parse_entry_returns_either_kind() {
    let (v2, _, _) = image(TableLayout::DEFAULT);
    assert!(matches!(parse_any(&v2), Ok(AnyImage::Constant(_))));
    assert!(matches!(parse_any(&as_v1(&v2)), Ok(AnyImage::Constant(_))));
    assert!(matches!(parse_any(b"LMCTABLE"), Err(ImageError::BadMagic)));
}

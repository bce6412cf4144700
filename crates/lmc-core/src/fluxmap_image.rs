//! The binary image of a flux-map table ([`crate::fluxmap_table`]): the same magic and CRC
//! as [`crate::image`], format version 2, with a kind tag.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `b"LMCTABLE"` |
//! | 8 | 2 | format version `u16` = [`FLUX_FORMAT_VERSION`] (a constant-parameter image is version 1) |
//! | 10 | 2 | header bytes `u16` = [`FLUX_HEADER_BYTES`] |
//! | 12 | 2 | kind `u16` = [`KIND_FLUX_MAP`] |
//! | 14 | 2 | reserved, zero |
//! | 16 | 5×2 | `u16`: n_speed, n_torque, n_eq, n_fd, n_fq |
//! | 26 | 2 | reserved, zero |
//! | 28 | 6×4 | `f32`: torque constant (3/2)(p/2), Imax (A), Vdc (V), rpm_max, eq_speed_max (rpm), rad/s per rpm |
//! | 52 | 4 | poles `u32` |
//! | 56 | 4 | data bytes `u32` |
//! | 60 | 4 | reserved, zero |
//! | 64 | data | the arrays of [`crate::fluxmap_table::ARRAY_NAMES`] in order (`f32`, lengths of [`FluxTableLayout::lengths`]) |
//! | end−4 | 4 | CRC-32 (ISO-HDLC) of every byte before it |
use crc::{CRC_32_ISO_HDLC, Crc};

use crate::fluxmap_table::{
    ARRAY_NAMES, FluxTable, FluxTableError, FluxTableHeader, FluxTableLayout, N_ARRAYS,
};
use crate::image::MAGIC;

/// The format version of flux-map images.
pub const FLUX_FORMAT_VERSION: u16 = 2;
/// Bytes before the data.
pub const FLUX_HEADER_BYTES: usize = 64;
/// The kind tag of a flux-map table.
pub const KIND_FLUX_MAP: u16 = 1;

const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

/// Why an image was rejected (each variant with the values that were wrong).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FluxImageError {
    /// Not an lmc table (no `LMCTABLE` magic, or shorter than its version field).
    BadMagic,
    /// Another version or kind (a constant-parameter table is version 1).
    UnsupportedVersion {
        /// Version found.
        version: u16,
        /// Kind found (0 for version 1).
        kind: u16,
    },
    /// The header's size field is not this format's.
    BadHeaderSize {
        /// The size field.
        got: usize,
    },
    /// The length disagrees with the header (or a buffer with the layout).
    BadSize {
        /// Bytes the header (layout) needs.
        expected: usize,
        /// Bytes there are.
        got: usize,
    },
    /// The CRC does not match.
    BadCrc {
        /// CRC-32 stored in the image.
        stored: u32,
        /// CRC-32 of the bytes before it.
        computed: u32,
    },
    /// The table rejected the data.
    Table(FluxTableError),
}

impl core::fmt::Display for FluxImageError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            FluxImageError::BadMagic => f.write_str("not an lmc table image (no LMCTABLE magic)"),
            FluxImageError::UnsupportedVersion { version, kind } => write!(
                f,
                "table image version {version}, kind {kind}: a flux-map table is version {FLUX_FORMAT_VERSION}, kind {KIND_FLUX_MAP}"
            ),
            FluxImageError::BadHeaderSize { got } => write!(
                f,
                "table image header size {got}, this format's is {FLUX_HEADER_BYTES}"
            ),
            FluxImageError::BadSize { expected, got } => {
                write!(f, "table image of {got} bytes, its header needs {expected}")
            }
            FluxImageError::BadCrc { stored, computed } => write!(
                f,
                "table image CRC-32 {stored:#010x} does not match its bytes ({computed:#010x})"
            ),
            FluxImageError::Table(e) => write!(f, "table image: {e}"),
        }
    }
}

impl core::error::Error for FluxImageError {}

/// Size of the image of a table with `layout`.
pub fn flux_image_len(layout: FluxTableLayout) -> usize {
    FLUX_HEADER_BYTES + layout.data_bytes() + 4
}

/// `(version, kind)` of an lmc table image: version 1 is a constant-parameter table
/// ([`crate::image`], kind 0), version 2 carries its kind.
pub fn version_and_kind(bytes: &[u8]) -> Option<(u16, u16)> {
    if bytes.len() < 14 || bytes[0..8] != MAGIC {
        return None;
    }
    let v = u16::from_le_bytes([bytes[8], bytes[9]]);
    let kind = if v >= 2 {
        u16::from_le_bytes([bytes[12], bytes[13]])
    } else {
        0
    };
    Some((v, kind))
}

/// Write the image of a flux-map table into `out` (at least [`flux_image_len`] bytes).
pub fn encode_flux(
    h: &FluxTableHeader,
    poles: u32,
    arrays: [&[f32]; N_ARRAYS],
    out: &mut [u8],
) -> Result<usize, FluxImageError> {
    FluxTable::new(*h, arrays).map_err(FluxImageError::Table)?;
    let l = h.layout;
    let len = flux_image_len(l);
    if out.len() < len {
        return Err(FluxImageError::BadSize {
            expected: len,
            got: out.len(),
        });
    }
    let out = &mut out[..len];
    out.fill(0);
    out[0..8].copy_from_slice(&MAGIC);
    let put16 = |o: &mut [u8], at: usize, v: u16| o[at..at + 2].copy_from_slice(&v.to_le_bytes());
    let put32 = |o: &mut [u8], at: usize, v: u32| o[at..at + 4].copy_from_slice(&v.to_le_bytes());
    put16(out, 8, FLUX_FORMAT_VERSION);
    put16(out, 10, FLUX_HEADER_BYTES as u16);
    put16(out, 12, KIND_FLUX_MAP);
    for (k, n) in [l.n_speed, l.n_torque, l.n_eq, l.n_fd, l.n_fq]
        .iter()
        .enumerate()
    {
        put16(out, 16 + 2 * k, *n as u16);
    }
    let floats = [
        h.torque_const,
        h.i_max,
        h.vdc,
        h.rpm_max,
        h.eq_speed_max,
        h.rad_s_per_rpm,
    ];
    for (k, v) in floats.iter().enumerate() {
        put32(out, 28 + 4 * k, v.to_bits());
    }
    put32(out, 52, poles);
    put32(out, 56, l.data_bytes() as u32);
    let values = arrays.iter().flat_map(|a| a.iter());
    for (k, v) in values.enumerate() {
        put32(out, FLUX_HEADER_BYTES + 4 * k, v.to_bits());
    }
    let crc = CRC32.checksum(&out[..len - 4]);
    put32(out, len - 4, crc);
    Ok(len)
}

/// A validated flux-map image: its header, pole count and data (copy it out with
/// [`FluxImage::copy_into`]).
#[derive(Clone, Copy, Debug)]
pub struct FluxImage<'a> {
    /// The lookup constants.
    pub header: FluxTableHeader,
    /// Number of poles.
    pub poles: u32,
    data: &'a [u8],
}

impl<'a> FluxImage<'a> {
    /// Validate `bytes`: magic, version and kind, sizes, CRC, and the table's own checks.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, FluxImageError> {
        let (version, kind) = version_and_kind(bytes).ok_or(FluxImageError::BadMagic)?;
        if version != FLUX_FORMAT_VERSION || kind != KIND_FLUX_MAP {
            return Err(FluxImageError::UnsupportedVersion { version, kind });
        }
        if bytes.len() < FLUX_HEADER_BYTES + 4 {
            return Err(FluxImageError::BadSize {
                expected: FLUX_HEADER_BYTES + 4,
                got: bytes.len(),
            });
        }
        let u16_at = |at: usize| u16::from_le_bytes([bytes[at], bytes[at + 1]]) as usize;
        let u32_at = |at: usize| {
            u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        let layout = FluxTableLayout {
            n_speed: u16_at(16),
            n_torque: u16_at(18),
            n_eq: u16_at(20),
            n_fd: u16_at(22),
            n_fq: u16_at(24),
        };
        if u16_at(10) != FLUX_HEADER_BYTES {
            return Err(FluxImageError::BadHeaderSize { got: u16_at(10) });
        }
        if !layout.is_valid() {
            return Err(FluxImageError::Table(FluxTableError::BadLayout { layout }));
        }
        let len = flux_image_len(layout);
        if bytes.len() != len {
            return Err(FluxImageError::BadSize {
                expected: len,
                got: bytes.len(),
            });
        }
        if u32_at(56) as usize != layout.data_bytes() {
            return Err(FluxImageError::BadSize {
                expected: flux_image_len(layout),
                got: FLUX_HEADER_BYTES + u32_at(56) as usize + 4,
            });
        }
        let (stored, computed) = (u32_at(len - 4), CRC32.checksum(&bytes[..len - 4]));
        if stored != computed {
            return Err(FluxImageError::BadCrc { stored, computed });
        }
        let f = |k: usize| f32::from_bits(u32_at(28 + 4 * k));
        let header = FluxTableHeader {
            torque_const: f(0),
            i_max: f(1),
            vdc: f(2),
            rpm_max: f(3),
            eq_speed_max: f(4),
            rad_s_per_rpm: f(5),
            layout,
        };
        let image = FluxImage {
            header,
            poles: u32_at(52),
            data: &bytes[FLUX_HEADER_BYTES..len - 4],
        };
        // Validate the values now, through the table's own checks, on a copy of each array.
        image.check()?;
        Ok(image)
    }

    fn value(&self, k: usize) -> f32 {
        let b = &self.data[4 * k..4 * k + 4];
        f32::from_bits(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn check(&self) -> Result<(), FluxImageError> {
        let mut start = 0;
        for (array, n) in ARRAY_NAMES.into_iter().zip(self.header.layout.lengths()) {
            if let Some(index) = (0..n).find(|&i| !self.value(start + i).is_finite()) {
                let value = self.value(start + index);
                return Err(FluxImageError::Table(FluxTableError::NonFiniteValue {
                    array,
                    index,
                    value,
                }));
            }
            start += n;
        }
        Ok(())
    }

    /// Copy the arrays into caller buffers (lengths of [`FluxTableLayout::lengths`]).
    pub fn copy_into(&self, out: [&mut [f32]; N_ARRAYS]) -> Result<(), FluxImageError> {
        let mut k = 0;
        for ((buf, n), array) in out
            .into_iter()
            .zip(self.header.layout.lengths())
            .zip(ARRAY_NAMES)
        {
            if buf.len() != n {
                return Err(FluxImageError::Table(FluxTableError::LengthMismatch {
                    array,
                    expected: n,
                    got: buf.len(),
                }));
            }
            for v in buf.iter_mut() {
                *v = self.value(k);
                k += 1;
            }
        }
        Ok(())
    }
}

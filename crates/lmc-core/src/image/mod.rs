//! The binary table image (`table.bin`) of either kind: one framing — magic, format
//! version, header size, kind tag, CRC-32 trailer — around a payload per kind, validated
//! before use and borrowed in place (no copy) where it is 4-byte aligned. [`parse`] is the one
//! entry that returns either table.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `b"LMCTABLE"` |
//! | 8 | 2 | format version `u16` ([`FORMAT_VERSION`] = 2; version 1 is the constant-parameter layout of before, still read) |
//! | 10 | 2 | header bytes `u16` (the kind's) |
//! | 12 | 2 | kind `u16`: [`Kind::Constant`] 0, [`Kind::FluxMap`] 1, [`Kind::Set`] 2 |
//! | 14 | 2 | reserved, zero |
//! | 16 | … | the kind's header ([`constant`], [`fluxmap`], [`set`]) |
//! | header bytes | data | the kind's `f32` arrays, little-endian |
//! | end−4 | 4 | CRC-32 (ISO-HDLC, as zlib) of every byte before it |
//!
//! Any mismatch — magic, version, kind, sizes, CRC, or a value the table rejects — is a typed
//! [`ImageError`] with the values that were wrong, never a panic or an out-of-bounds read.
use core::fmt;

use crc::{CRC_32_ISO_HDLC, Crc};

use crate::error::TableError;
use crate::table::AnyTable;
use crate::table::fluxmap::FluxTableError;

pub mod constant;
pub mod fluxmap;
pub mod set;

pub use constant::{MotorRecord, TableImage, encode, image_len};
pub use fluxmap::{
    FluxImage, encode_flux, encode_flux_table, flux_image_len, flux_table_image_len,
};
pub use set::{
    SetAxes, SetError, TableSet, encode_set, encode_set_axes, set_axes_image_len, set_image_len,
};

/// File magic.
pub const MAGIC: [u8; 8] = *b"LMCTABLE";
/// The format version this build writes (both kinds).
pub const FORMAT_VERSION: u16 = 2;
/// The constant-parameter layout before the kind tag (read, not written).
pub const LEGACY_VERSION: u16 = 1;

const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

/// The kind of table an image holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Constant-parameter table ([`crate::table`]).
    Constant = 0,
    /// Flux-map table ([`crate::table::fluxmap`]).
    FluxMap = 1,
    /// A table set over magnet temperature ([`set`]).
    Set = 2,
}

impl Kind {
    fn from_tag(tag: u16) -> Option<Kind> {
        match tag {
            0 => Some(Kind::Constant),
            1 => Some(Kind::FluxMap),
            2 => Some(Kind::Set),
            _ => None,
        }
    }
}

/// Why an image was rejected (each variant with the values that were wrong).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImageError {
    /// Not an lmc table (no `LMCTABLE` magic).
    BadMagic,
    /// A format version or kind this build does not read, or not the kind asked for.
    UnsupportedVersion {
        /// Version found.
        version: u16,
        /// Kind tag found (0 for version 1).
        kind: u16,
    },
    /// The header's size field is not its kind's.
    BadHeaderSize {
        /// The size field.
        got: usize,
        /// The kind's header size.
        expected: usize,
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
    /// The data are not 4-byte aligned in memory, so they cannot be borrowed as `f32` (copy
    /// them into an aligned buffer, or align the image).
    Misaligned,
    /// A constant-parameter table rejected the data.
    Table(TableError),
    /// A flux-map table rejected the data.
    FluxTable(FluxTableError),
    /// A table set is malformed, or was used without a temperature.
    Set(SetError),
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ImageError::BadMagic => f.write_str("not an lmc table image (no LMCTABLE magic)"),
            ImageError::UnsupportedVersion { version, kind } => write!(
                f,
                "table image version {version}, kind {kind}: this build reads version {FORMAT_VERSION} kinds 0 (constant) and 1 (flux map), and version {LEGACY_VERSION} (constant)"
            ),
            ImageError::BadHeaderSize { got, expected } => {
                write!(f, "table image header size {got}, its kind's is {expected}")
            }
            ImageError::BadSize { expected, got } => {
                write!(f, "table image of {got} bytes, its header needs {expected}")
            }
            ImageError::BadCrc { stored, computed } => write!(
                f,
                "table image CRC-32 {stored:#010x} does not match its bytes ({computed:#010x})"
            ),
            ImageError::Misaligned => f.write_str(
                "table image data are not 4-byte aligned; copy them into an aligned buffer",
            ),
            ImageError::Table(e) => write!(f, "table image: {e}"),
            ImageError::Set(e) => write!(f, "table set: {e}"),
            ImageError::FluxTable(e) => write!(f, "table image: {e}"),
        }
    }
}

impl core::error::Error for ImageError {}

impl From<TableError> for ImageError {
    fn from(e: TableError) -> Self {
        ImageError::Table(e)
    }
}

impl From<FluxTableError> for ImageError {
    fn from(e: FluxTableError) -> Self {
        ImageError::FluxTable(e)
    }
}

/// A validated image of either kind, borrowing its bytes (no allocator: a set's slice list
/// is held inline, so that variant is the largest).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub enum AnyImage<'a> {
    /// A constant-parameter table.
    Constant(TableImage<'a>),
    /// A flux-map table.
    FluxMap(FluxImage<'a>),
    /// A table set over magnet temperature.
    Set(TableSet<'a>),
}

impl<'a> AnyImage<'a> {
    /// Borrow the data in place as a table of the image's kind (4-byte aligned data on a
    /// little-endian target, else [`ImageError::Misaligned`]).
    pub fn table(&self) -> Result<AnyTable<'a>, ImageError> {
        match self {
            AnyImage::Constant(i) => i.table().map(AnyTable::Constant),
            AnyImage::FluxMap(i) => i.table().map(AnyTable::FluxMap),
            AnyImage::Set(_) => Err(SetError::NeedsTemperature.into()),
        }
    }
}

/// Validate `bytes` as a table image of either kind: framing, CRC, the kind's header and
/// the table's own checks of every value.
pub fn parse(bytes: &[u8]) -> Result<AnyImage<'_>, ImageError> {
    match version_and_kind(bytes)? {
        (_, Kind::Constant) => TableImage::parse(bytes).map(AnyImage::Constant),
        (_, Kind::FluxMap) => FluxImage::parse(bytes).map(AnyImage::FluxMap),
        (_, Kind::Set) => TableSet::parse(bytes).map(AnyImage::Set),
    }
}

/// `(version, kind)` of an image: version 1 is a constant-parameter table, version 2
/// carries its kind tag.
pub fn version_and_kind(bytes: &[u8]) -> Result<(u16, Kind), ImageError> {
    if bytes.len() < 16 || bytes[0..8] != MAGIC {
        return Err(ImageError::BadMagic);
    }
    let version = get_u16(bytes, 8);
    let tag = if version == LEGACY_VERSION {
        0
    } else {
        get_u16(bytes, 12)
    };
    let kind = Kind::from_tag(tag).filter(|_| version == FORMAT_VERSION || tag == 0);
    match (version, kind) {
        (LEGACY_VERSION | FORMAT_VERSION, Some(kind)) => Ok((version, kind)),
        _ => Err(ImageError::UnsupportedVersion { version, kind: tag }),
    }
}

/// The framing of an image of `kind` with a header of `header_bytes` (its kind's) and
/// `data_bytes` of data: checks the version and kind, the header size field, the total
/// length and the CRC. Returns the version and the data bytes.
pub(crate) fn check_frame(
    bytes: &[u8],
    kind: Kind,
    header_bytes: usize,
    data_bytes: usize,
) -> Result<(u16, &[u8]), ImageError> {
    let (version, found) = version_and_kind(bytes)?;
    if found != kind {
        return Err(ImageError::UnsupportedVersion {
            version,
            kind: found as u16,
        });
    }
    let stated = usize::from(get_u16(bytes, 10));
    if stated != header_bytes {
        return Err(ImageError::BadHeaderSize {
            got: stated,
            expected: header_bytes,
        });
    }
    let len = header_bytes + data_bytes + 4;
    if bytes.len() != len {
        return Err(ImageError::BadSize {
            expected: len,
            got: bytes.len(),
        });
    }
    let (stored, computed) = (get_u32(bytes, len - 4), CRC32.checksum(&bytes[..len - 4]));
    if stored != computed {
        return Err(ImageError::BadCrc { stored, computed });
    }
    Ok((version, &bytes[header_bytes..len - 4]))
}

/// Start an image of `kind` in `out` (at least `len` bytes): zeroes it and writes the
/// magic, version, header size and kind; returns the image's slice.
pub(crate) fn begin_frame(
    out: &mut [u8],
    kind: Kind,
    header_bytes: usize,
    len: usize,
) -> Result<&mut [u8], ImageError> {
    if out.len() < len {
        return Err(ImageError::BadSize {
            expected: len,
            got: out.len(),
        });
    }
    let out = &mut out[..len];
    out.fill(0);
    out[0..8].copy_from_slice(&MAGIC);
    put_u16(out, 8, FORMAT_VERSION);
    put_u16(out, 10, header_bytes as u16);
    put_u16(out, 12, kind as u16);
    Ok(out)
}

/// Write the data `values` after the header and the CRC trailer; `out` is the image.
pub(crate) fn end_frame<'v>(
    out: &mut [u8],
    header_bytes: usize,
    values: impl Iterator<Item = &'v f32>,
) {
    for (k, v) in values.enumerate() {
        put_f32(out, header_bytes + 4 * k, *v);
    }
    let len = out.len();
    let crc = CRC32.checksum(&out[..len - 4]);
    put_u32(out, len - 4, crc);
}

/// Write the CRC trailer of the image `out` (every byte before the last four).
pub(crate) fn end_frame_bytes(out: &mut [u8]) {
    let len = out.len();
    let crc = CRC32.checksum(&out[..len - 4]);
    put_u32(out, len - 4, crc);
}

pub(crate) fn put_u16(out: &mut [u8], at: usize, v: u16) {
    out[at..at + 2].copy_from_slice(&v.to_le_bytes());
}

pub(crate) fn put_u32(out: &mut [u8], at: usize, v: u32) {
    out[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

pub(crate) fn put_f32(out: &mut [u8], at: usize, v: f32) {
    out[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

/// The `u16` at `at` (0 beyond the end: callers check lengths first).
pub(crate) fn get_u16(b: &[u8], at: usize) -> u16 {
    let mut a = [0u8; 2];
    if let Some(s) = b.get(at..at + 2) {
        a.copy_from_slice(s);
    }
    u16::from_le_bytes(a)
}

/// The `u32` at `at` (0 beyond the end).
pub(crate) fn get_u32(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    if let Some(s) = b.get(at..at + 4) {
        a.copy_from_slice(s);
    }
    u32::from_le_bytes(a)
}

/// The `f32` at `at` (0 beyond the end).
pub(crate) fn get_f32(b: &[u8], at: usize) -> f32 {
    f32::from_bits(get_u32(b, at))
}

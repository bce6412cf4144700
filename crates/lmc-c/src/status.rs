//! Status codes: one per way a call can fail, each with a name ([`lmc_status_name`]).
use core::ffi::c_char;

use lmc_core::error::TableError;
use lmc_core::image::{ImageError, SetError};
use lmc_core::table::fluxmap::FluxTableError;

/// What a call did: `LMC_OK`, or why it refused (nothing was written then, except
/// `*table_out = NULL`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum lmc_status {
    /// Success.
    LMC_OK = 0,
    /// A required pointer argument was NULL.
    LMC_ERR_NULL_POINTER = 1,
    /// The storage is shorter than `lmc_table_storage_bytes()` (zero-length included).
    LMC_ERR_STORAGE_TOO_SMALL = 2,
    /// The storage is not aligned to `LMC_TABLE_STORAGE_ALIGN` bytes.
    LMC_ERR_STORAGE_MISALIGNED = 3,
    /// The image (or an array) is not 4-byte aligned, so its floats cannot be read in place.
    LMC_ERR_IMAGE_MISALIGNED = 4,
    /// Not an lmc table image (no `LMCTABLE` magic, or shorter than its framing).
    LMC_ERR_BAD_MAGIC = 5,
    /// An image format version or kind this library does not read.
    LMC_ERR_UNSUPPORTED_VERSION = 6,
    /// The image's header-size field is not its kind's.
    LMC_ERR_BAD_HEADER_SIZE = 7,
    /// The image length disagrees with its header.
    LMC_ERR_BAD_SIZE = 8,
    /// The image's CRC-32 does not match its bytes.
    LMC_ERR_BAD_CRC = 9,
    /// A grid size out of range (each axis 2 nodes at least; the kind's maximum at most).
    LMC_ERR_BAD_LAYOUT = 10,
    /// An array's length is not the one its layout needs.
    LMC_ERR_LENGTH_MISMATCH = 11,
    /// A header constant or array value is NaN, infinite or outside its physical range.
    LMC_ERR_BAD_VALUE = 12,
    /// The table pointer does not point at a table made by `lmc_table_from_*`.
    LMC_ERR_NOT_A_TABLE = 13,
    /// A table set over magnet temperature is malformed (slice count, temperatures, slices
    /// of another kind or layout), or the set pointer is not a set.
    LMC_ERR_BAD_SET = 14,
    /// The working buffer is shorter than `lmc_set_work_floats()`.
    LMC_ERR_WORK_TOO_SMALL = 15,
    /// The image is a table set over magnet temperature: use `lmc_set_from_image` and
    /// `lmc_table_from_set`.
    LMC_ERR_NEEDS_TEMPERATURE = 16,
    /// The image is a single table, not a table set: use `lmc_table_from_image`.
    LMC_ERR_NOT_A_SET = 17,
    /// The estimator was not made by `lmc_estimator_init` (or its parameters were refused).
    LMC_ERR_NOT_AN_ESTIMATOR = 18,
}

/// The names, indexed by status code (NUL-terminated).
const NAMES: [&[u8]; 19] = [
    b"LMC_OK\0",
    b"LMC_ERR_NULL_POINTER\0",
    b"LMC_ERR_STORAGE_TOO_SMALL\0",
    b"LMC_ERR_STORAGE_MISALIGNED\0",
    b"LMC_ERR_IMAGE_MISALIGNED\0",
    b"LMC_ERR_BAD_MAGIC\0",
    b"LMC_ERR_UNSUPPORTED_VERSION\0",
    b"LMC_ERR_BAD_HEADER_SIZE\0",
    b"LMC_ERR_BAD_SIZE\0",
    b"LMC_ERR_BAD_CRC\0",
    b"LMC_ERR_BAD_LAYOUT\0",
    b"LMC_ERR_LENGTH_MISMATCH\0",
    b"LMC_ERR_BAD_VALUE\0",
    b"LMC_ERR_NOT_A_TABLE\0",
    b"LMC_ERR_BAD_SET\0",
    b"LMC_ERR_WORK_TOO_SMALL\0",
    b"LMC_ERR_NEEDS_TEMPERATURE\0",
    b"LMC_ERR_NOT_A_SET\0",
    b"LMC_ERR_NOT_AN_ESTIMATOR\0",
];

const UNKNOWN: &[u8] = b"LMC_UNKNOWN_STATUS\0";

/// The status code's name, e.g. `"LMC_ERR_BAD_CRC"`: a static NUL-terminated string, never
/// NULL; `"LMC_UNKNOWN_STATUS"` for a value outside the enum.
#[unsafe(no_mangle)]
pub extern "C" fn lmc_status_name(status: lmc_status) -> *const c_char {
    // C may pass any int as an enum: read the bits, not the Rust enum.
    // SAFETY: `status` is a live local; a volatile read of its 4 bytes as an i32 is valid
    // for any bit pattern.
    let raw = unsafe { core::ptr::read_volatile((&raw const status).cast::<i32>()) };
    let name = usize::try_from(raw)
        .ok()
        .and_then(|k| NAMES.get(k))
        .copied()
        .unwrap_or(UNKNOWN);
    name.as_ptr().cast()
}

impl From<TableError> for lmc_status {
    fn from(e: TableError) -> Self {
        match e {
            TableError::BadLayout { .. } => lmc_status::LMC_ERR_BAD_LAYOUT,
            TableError::LengthMismatch { .. } => lmc_status::LMC_ERR_LENGTH_MISMATCH,
            // `Solve` comes from filling a table (tablegen), never from wrapping one.
            TableError::BadValue { .. } | TableError::Solve(_) => lmc_status::LMC_ERR_BAD_VALUE,
        }
    }
}

impl From<FluxTableError> for lmc_status {
    fn from(e: FluxTableError) -> Self {
        match e {
            FluxTableError::BadLayout { .. } => lmc_status::LMC_ERR_BAD_LAYOUT,
            FluxTableError::LengthMismatch { .. } => lmc_status::LMC_ERR_LENGTH_MISMATCH,
            FluxTableError::NonFiniteValue { .. }
            | FluxTableError::BadConstant { .. }
            | FluxTableError::BadMargin { .. }
            | FluxTableError::HalvesDiffer => lmc_status::LMC_ERR_BAD_VALUE,
        }
    }
}

impl From<ImageError> for lmc_status {
    fn from(e: ImageError) -> Self {
        match e {
            ImageError::BadMagic => lmc_status::LMC_ERR_BAD_MAGIC,
            ImageError::UnsupportedVersion { .. } => lmc_status::LMC_ERR_UNSUPPORTED_VERSION,
            ImageError::BadHeaderSize { .. } => lmc_status::LMC_ERR_BAD_HEADER_SIZE,
            ImageError::BadSize { .. } => lmc_status::LMC_ERR_BAD_SIZE,
            ImageError::BadCrc { .. } => lmc_status::LMC_ERR_BAD_CRC,
            ImageError::Misaligned => lmc_status::LMC_ERR_IMAGE_MISALIGNED,
            ImageError::Table(t) => t.into(),
            ImageError::FluxTable(t) => t.into(),
            ImageError::Set(SetError::WorkTooShort { .. }) => lmc_status::LMC_ERR_WORK_TOO_SMALL,
            ImageError::Set(SetError::NeedsTemperature) => lmc_status::LMC_ERR_NEEDS_TEMPERATURE,
            ImageError::Set(SetError::NotASet { .. }) => lmc_status::LMC_ERR_NOT_A_SET,
            ImageError::Set(_) => lmc_status::LMC_ERR_BAD_SET,
        }
    }
}

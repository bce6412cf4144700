//! Table sets over magnet temperature: parse a set image once ([`lmc_set_from_image`]), then,
//! whenever the magnet-temperature estimate moves (seconds, off the current-control tick),
//! blend the two slices around it into a working table ([`lmc_table_from_set`]) that
//! [`crate::lmc_lookup`] uses every tick.
use lmc_core::image::TableSet;
use lmc_core::table::AnyTable;

use crate::status::lmc_status;
use crate::storage::{self, lmc_table};

/// A parsed table set, opaque to C: made in caller storage by [`lmc_set_from_image`].
pub struct lmc_set {
    _opaque: [u8; 0],
}

/// `"SSSS"`: marks storage that holds a set.
const SET_MAGIC: u32 = 0x5353_5353;

#[repr(C)]
struct SetHandle {
    magic: u32,
    set: TableSet<'static>,
}

const _: () = assert!(core::mem::size_of::<SetHandle>() <= storage::LMC_TABLE_STORAGE_BYTES);

/// The set behind a C handle, if it is one.
///
/// # Safety
/// `set` is NULL or points at readable memory of `lmc_table_storage_bytes()` bytes.
unsafe fn get(set: *const lmc_set) -> Result<&'static TableSet<'static>, lmc_status> {
    if set.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    let h = set.cast::<SetHandle>();
    // SAFETY: non-null and readable (caller's contract); unaligned reads are valid anywhere.
    let magic = unsafe { (&raw const (*h).magic).read_unaligned() };
    if magic != SET_MAGIC || !(h as usize).is_multiple_of(core::mem::align_of::<SetHandle>()) {
        return Err(lmc_status::LMC_ERR_BAD_SET);
    }
    // SAFETY: the magic says `lmc_set_from_image` wrote a SetHandle here.
    Ok(unsafe { &(*h).set })
}

/// Parse a table-set image (`table.bin` of `tablegen --magnet-temps`: framing, CRC, the
/// temperatures, every slice checked) into `storage` (`lmc_table_storage_bytes()` bytes at
/// least, `LMC_TABLE_STORAGE_ALIGN`-aligned). The image is borrowed: 4-byte aligned, kept
/// in place and unchanged while the set and its tables are used. `*set_out` is NULL on
/// failure.
///
/// # Safety
/// Each pointer is NULL or valid for its length.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_set_from_image(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    image: *const u8,
    image_len: usize,
    set_out: *mut *const lmc_set,
) -> lmc_status {
    if set_out.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: `set_out` is non-null and writable (caller's contract).
    unsafe { set_out.write(core::ptr::null()) };
    let at = match storage::check_storage_for::<SetHandle>(storage.cast(), storage_len) {
        Ok(at) => at,
        Err(e) => return e,
    };
    if image.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: non-null, readable for `image_len` bytes, alive as long as the set (contract).
    let bytes: &'static [u8] = unsafe { core::slice::from_raw_parts(image, image_len) };
    match TableSet::parse(bytes) {
        Ok(set) => {
            // SAFETY: `at` passed the storage checks; SetHandle has no destructor.
            unsafe {
                at.write(SetHandle {
                    magic: SET_MAGIC,
                    set,
                });
                set_out.write(at.cast_const().cast());
            }
            lmc_status::LMC_OK
        }
        Err(e) => e.into(),
    }
}

/// Values (`float`s) of the working buffer a table of `set` needs; 0 for a NULL or invalid
/// set.
///
/// # Safety
/// `set` is NULL or a live handle from [`lmc_set_from_image`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_set_work_floats(set: *const lmc_set) -> usize {
    // SAFETY: the caller's contract is `get`'s.
    unsafe { get(set) }.map_or(0, |s| s.working_len())
}

/// The working table of `set` at `magnet_temp_c` (°C): the two slices around it blended
/// into `work` (`work_floats` ≥ `lmc_set_work_floats(set)` floats, RAM the table then
/// borrows), the table in `storage` as [`crate::lmc_table_from_image`] makes it. Outside the
/// set's range (or NaN) the nearest (NaN: the coldest) slice, and every lookup carries
/// `LMC_FLAG_TEMPERATURE_CLAMPED`. The slow call (about 0.7 M instructions for a 64 × 32
/// constant table on a Cortex-M4F): run it off the current-control tick, into a second
/// storage and work buffer while the first table is in use, then swap the pointers.
///
/// # Safety
/// Each pointer is NULL or valid for its length; `set` a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_table_from_set(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    work: *mut f32,
    work_floats: usize,
    set: *const lmc_set,
    magnet_temp_c: f32,
    table_out: *mut *const lmc_table,
) -> lmc_status {
    if table_out.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: `table_out` is non-null and writable (caller's contract).
    unsafe { table_out.write(core::ptr::null()) };
    let at = match storage::check_storage(storage.cast(), storage_len) {
        Ok(at) => at,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract is `get`'s.
    let set = match unsafe { get(set) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    if work.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    if !(work as usize).is_multiple_of(core::mem::align_of::<f32>()) {
        return lmc_status::LMC_ERR_IMAGE_MISALIGNED;
    }
    // SAFETY: non-null, aligned, writable for `work_floats` floats, alive and not otherwise
    // used as long as the table is (the caller's contract).
    let work: &'static mut [f32] = unsafe { core::slice::from_raw_parts_mut(work, work_floats) };
    match set.blend(magnet_temp_c, work) {
        Ok(table) => {
            let table: AnyTable<'static> = table;
            // SAFETY: `at` passed `check_storage`; `table_out` is writable.
            unsafe { table_out.write(storage::place(at, table)) };
            lmc_status::LMC_OK
        }
        Err(e) => e.into(),
    }
}

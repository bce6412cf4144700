//! Table sets over magnet temperature (and winding temperature): parse a set image once
//! ([`lmc_set_from_image`]), then, whenever the temperature estimates move (seconds, off the
//! current-control tick), blend the slices around them into a working table
//! ([`lmc_table_from_set`], [`lmc_table_from_set_winding`]) that [`crate::lmc_lookup`] uses
//! every tick.
use lmc_core::image::TableSet;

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
    // SAFETY: the caller's contract is `make_in`'s and `slice`'s; `place_set` takes checked
    // storage.
    unsafe {
        storage::make_in(
            storage.cast(),
            storage_len,
            set_out,
            || Ok(TableSet::parse(crate::init::slice(image, image_len)?)?),
            place_set,
        )
    }
}

/// Write `set` into checked storage and return it as the C handle.
///
/// # Safety
/// `at` passed [`storage::check_storage_for`] on writable storage; the image `set` borrows
/// outlives every use of the handle (the C API's contract).
unsafe fn place_set(at: *mut SetHandle, set: TableSet<'static>) -> *const lmc_set {
    // SAFETY: non-null, aligned and large enough; SetHandle has no destructor.
    unsafe {
        at.write(SetHandle {
            magic: SET_MAGIC,
            set,
        })
    };
    at.cast_const().cast()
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
    let place = Place {
        storage,
        storage_len,
        work,
        work_floats,
        table_out,
    };
    // SAFETY: the caller's contract is `blend_into`'s.
    unsafe { blend_into(place, set, |s, w| s.blend(magnet_temp_c, w)) }
}

/// Where a blended table goes: its storage, its working buffer and the handle out.
struct Place {
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    work: *mut f32,
    work_floats: usize,
    table_out: *mut *const lmc_table,
}

/// `blend` of the set behind `set` into `place`'s working buffer, the table in its storage.
///
/// # Safety
/// Each pointer of `place` is NULL or valid for its length; `set` NULL or a live handle.
unsafe fn blend_into(
    place: Place,
    set: *const lmc_set,
    blend: impl FnOnce(
        &TableSet<'static>,
        &'static mut [f32],
    ) -> Result<lmc_core::table::AnyTable<'static>, lmc_core::image::ImageError>,
) -> lmc_status {
    // SAFETY: the caller's contract is `make`'s and `get`'s; `work` is checked below.
    unsafe {
        crate::init::make(
            place.storage.cast(),
            place.storage_len,
            place.table_out,
            || {
                let set = get(set)?;
                let work = work_slice(place.work, place.work_floats)?;
                Ok(blend(set, work)?)
            },
        )
    }
}

/// [`lmc_table_from_set`] at the winding temperature `winding_temp_c` (°C) too: a set with a
/// winding axis (`tablegen --winding-temps`) blends the four slices around the two
/// temperatures; outside the winding axis (or NaN) its nearest (NaN: coldest) node, flagged
/// `LMC_FLAG_TEMPERATURE_CLAMPED`. A set without a winding axis ignores `winding_temp_c`.
/// The same slow call, off the current-control tick.
///
/// # Safety
/// Each pointer is NULL or valid for its length; `set` a live handle.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn lmc_table_from_set_winding(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    work: *mut f32,
    work_floats: usize,
    set: *const lmc_set,
    magnet_temp_c: f32,
    winding_temp_c: f32,
    table_out: *mut *const lmc_table,
) -> lmc_status {
    let place = Place {
        storage,
        storage_len,
        work,
        work_floats,
        table_out,
    };
    // SAFETY: the caller's contract is `blend_into`'s.
    unsafe {
        blend_into(place, set, |s, w| {
            s.blend_with_winding(magnet_temp_c, winding_temp_c, w)
        })
    }
}

/// Winding temperatures (°C) of `set`'s winding axis: the count, with up to `max` of them
/// written to `temps_c` (which may be NULL when `max` is 0); 0 for a set without the axis,
/// a NULL or an invalid set.
///
/// # Safety
/// `set` is NULL or a live handle; `temps_c` NULL or writable for `max` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_set_winding_temps(
    set: *const lmc_set,
    temps_c: *mut f32,
    max: usize,
) -> usize {
    // SAFETY: the caller's contract is `get`'s.
    let Ok(set) = (unsafe { get(set) }) else {
        return 0;
    };
    let temps = set.winding_temps_c();
    if !temps_c.is_null() {
        for (k, t) in temps.iter().take(max).enumerate() {
            // SAFETY: `k < max`, writable for `max` floats (the caller's contract).
            unsafe { temps_c.add(k).write_unaligned(*t) };
        }
    }
    temps.len()
}

/// `floats` values at `work` as the set's writable working buffer.
///
/// # Safety
/// `work` is NULL or writable for `floats` values, alive and not otherwise used as long as
/// the table that borrows it is.
unsafe fn work_slice(work: *mut f32, floats: usize) -> Result<&'static mut [f32], lmc_status> {
    if work.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    if !(work as usize).is_multiple_of(core::mem::align_of::<f32>()) {
        return Err(lmc_status::LMC_ERR_IMAGE_MISALIGNED);
    }
    // SAFETY: non-null, aligned, writable for `floats` values (the caller's contract).
    Ok(unsafe { core::slice::from_raw_parts_mut(work, floats) })
}

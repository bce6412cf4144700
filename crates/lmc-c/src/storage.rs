//! The table in caller storage: a magic word and the core's [`AnyTable`], written in place
//! by the `lmc_table_from_*` calls and checked by every call that reads it.
use core::mem::{align_of, size_of};

use lmc_core::table::AnyTable;

use crate::status::lmc_status;

/// Bytes of storage a table needs on every target this library supports (for static
/// buffers; the exact need of this build is [`lmc_table_storage_bytes`]).
pub const LMC_TABLE_STORAGE_BYTES: usize = 4096;

/// Alignment (bytes) the storage needs (e.g. `_Alignas(8)` or `__attribute__((aligned(8)))`).
pub const LMC_TABLE_STORAGE_ALIGN: usize = 8;

/// A table, opaque to C: made in caller storage by an `lmc_table_from_*` call.
pub struct lmc_table {
    _opaque: [u8; 0],
}

/// `"LLLL"`: marks storage that holds a table (a Thumb-2 immediate: one compare per tick).
const MAGIC: u32 = 0x4C4C_4C4C;

/// What the storage holds.
#[repr(C)]
pub(crate) struct Handle {
    magic: u32,
    pub(crate) table: AnyTable<'static>,
}

const _: () = assert!(size_of::<Handle>() <= LMC_TABLE_STORAGE_BYTES);
const _: () = assert!(align_of::<Handle>() <= LMC_TABLE_STORAGE_ALIGN);

/// Bytes of storage a table needs in this build (at most [`LMC_TABLE_STORAGE_BYTES`]).
#[unsafe(no_mangle)]
pub extern "C" fn lmc_table_storage_bytes() -> usize {
    size_of::<Handle>()
}

/// Check `storage` of `len` bytes for a `T`: not NULL, long and aligned enough.
pub(crate) fn check_storage_for<T>(storage: *mut u8, len: usize) -> Result<*mut T, lmc_status> {
    if storage.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    if len < size_of::<T>() {
        return Err(lmc_status::LMC_ERR_STORAGE_TOO_SMALL);
    }
    if !(storage as usize).is_multiple_of(align_of::<T>()) {
        return Err(lmc_status::LMC_ERR_STORAGE_MISALIGNED);
    }
    Ok(storage.cast())
}

/// What every `lmc_*_from_*` call does around its own work, written once: `*out` set to NULL,
/// the storage checked for an `H`, `make` run, and on success its value written into the
/// storage by `place` and `*out` pointed at it.
///
/// # Safety
/// `storage` is NULL or writable for `storage_len` bytes; `out` is NULL or writable; `place`
/// may be called with storage that passed [`check_storage_for`].
pub(crate) unsafe fn make_in<H, T, O>(
    storage: *mut u8,
    storage_len: usize,
    out: *mut *const O,
    make: impl FnOnce() -> Result<T, lmc_status>,
    place: unsafe fn(*mut H, T) -> *const O,
) -> lmc_status {
    if out.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: `out` is non-null and writable (caller's contract).
    unsafe { out.write(core::ptr::null()) };
    let made = check_storage_for::<H>(storage, storage_len).and_then(|at| Ok((at, make()?)));
    match made {
        Ok((at, value)) => {
            // SAFETY: `at` passed the storage checks; the data's lifetime is the caller's
            // contract; `out` is writable.
            unsafe { out.write(place(at, value)) };
            lmc_status::LMC_OK
        }
        Err(e) => e,
    }
}

/// Write `table` into checked storage and return it as the C handle.
///
/// # Safety
/// `at` comes from [`check_storage_for`] on writable storage the caller owns; the data `table`
/// borrows must outlive every use of the handle (the C API's documented contract).
pub(crate) unsafe fn place(at: *mut Handle, table: AnyTable<'static>) -> *const lmc_table {
    // SAFETY: `at` is non-null, aligned and large enough (check_storage_for); `write` does not
    // read or drop the old contents (AnyTable has no destructor).
    unsafe {
        at.write(Handle {
            magic: MAGIC,
            table,
        })
    };
    at.cast_const().cast()
}

/// The table behind a C handle, if it is one.
///
/// # Safety
/// `table` is NULL or points at readable memory of at least `lmc_table_storage_bytes()`
/// bytes (a handle from `lmc_table_from_*`, whose storage and data are still alive).
pub(crate) unsafe fn get<'t>(table: *const lmc_table) -> Result<&'t AnyTable<'static>, lmc_status> {
    if table.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    let h = table.cast::<Handle>();
    // SAFETY: non-null; the caller guarantees the memory is readable; an unaligned read
    // is valid for any address (an aligned handle is checked below by its magic).
    let magic = unsafe { (&raw const (*h).magic).read_unaligned() };
    if magic != MAGIC || !(h as usize).is_multiple_of(align_of::<Handle>()) {
        return Err(lmc_status::LMC_ERR_NOT_A_TABLE);
    }
    // SAFETY: the magic says an `lmc_table_from_*` call wrote a Handle here.
    Ok(unsafe { &(*h).table })
}

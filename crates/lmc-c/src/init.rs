//! Making a table in caller storage: from a `table.bin` image (either kind) or from the
//! arrays of `table.h`; and what a made table is ([`lmc_table_get_info`]).
use lmc_core::image;
use lmc_core::table::fluxmap::{
    FluxTable, FluxTableHeader, FluxTableLayout, N_ARRAYS, N_ARRAYS_WITHOUT_MARGIN,
    N_ARRAYS_WITHOUT_TBIND,
};
use lmc_core::table::{AnyTable, PerTickTable, Table, TableHeader, TableLayout, TickLimits};

use crate::status::lmc_status;
use crate::storage::{self, lmc_table};

/// The constants of a constant-parameter table, as `table.h` defines them
/// (`LMC_CONSTANT_HEADER_INIT`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct lmc_constant_header {
    /// Torque constant `3p/4` (p = number of poles) (N·m/(Wb·A)).
    pub torque_const: f32,
    /// Magnet flux linkage ψm (Wb, peak).
    pub psi_m_wb: f32,
    /// d-axis inductance (H).
    pub ld_h: f32,
    /// q-axis inductance (H).
    pub lq_h: f32,
    /// Peak current limit (A).
    pub i_max_a: f32,
    /// DC-link voltage the table was made for (V).
    pub vdc_v: f32,
    /// Top of the speed axis (mechanical rpm).
    pub rpm_max: f32,
    /// Electrical rad/s per mechanical rpm (`2π/60 · p/2`).
    pub rad_s_per_rpm: f32,
    /// Modulation limit m: `Vmax = m·Vdc/√3`.
    pub modulation_limit: f32,
    /// Voltage reserve r: the lookup keeps within `(1 − r)·Vmax`.
    pub voltage_reserve: f32,
    /// Speed nodes.
    pub n_speed: u32,
    /// Torque nodes.
    pub n_torque: u32,
}

/// The constants of a flux-map table, as `table.h` defines them (`LMC_FLUX_HEADER_INIT`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct lmc_flux_header {
    /// Torque constant `(3/2)(p/2)` (p = number of poles).
    pub torque_const: f32,
    /// Peak current limit (A).
    pub i_max_a: f32,
    /// DC-link voltage the tables were made for (V).
    pub vdc_v: f32,
    /// Top of the speed axis (mechanical rpm).
    pub rpm_max: f32,
    /// Top of the equivalent-speed axis of the flux-limit table (rpm).
    pub eq_speed_max_rpm: f32,
    /// Electrical rad/s per mechanical rpm.
    pub rad_s_per_rpm: f32,
    /// Modulation limit m: `Vmax = m·Vdc/√3`.
    pub modulation_limit: f32,
    /// Voltage reserve r: the lookup keeps within `(1 − r)·Vmax`.
    pub voltage_reserve: f32,
    /// The flux grid's margin against the motor's map (relative, `0 ..= 0.2`).
    pub flux_margin: f32,
    /// Speed nodes of the interior table.
    pub n_speed: u32,
    /// Torque nodes of both tables.
    pub n_torque: u32,
    /// Equivalent-speed nodes of the flux-limit table.
    pub n_eq: u32,
    /// d-current nodes of the flux grid.
    pub n_fd: u32,
    /// q-current nodes of the flux grid.
    pub n_fq: u32,
}

/// The kind of a table.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum lmc_table_kind {
    /// Constant parameters (ψm, Ld, Lq).
    LMC_TABLE_CONSTANT = 0,
    /// A saturated machine's flux map.
    LMC_TABLE_FLUX_MAP = 1,
}

/// What a made table is, for shims and start-up checks.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct lmc_table_info {
    /// The kind.
    pub kind: lmc_table_kind,
    /// DC-link voltage the table was made for (V).
    pub vdc_v: f32,
    /// Top of the speed axis (mechanical rpm).
    pub rpm_max: f32,
    /// Peak current limit (A).
    pub i_max_a: f32,
    /// Electrical rad/s per mechanical rpm.
    pub rad_s_per_rpm: f32,
    /// Most torque at standstill within the current limit (N·m).
    pub max_torque_nm: f32,
}

/// Make `*table_out` from the checked inputs (`make` may still refuse), or set it to NULL
/// ([`storage::make_in`] for a table).
///
/// # Safety
/// `storage` is NULL or writable for `storage_len` bytes; `table_out` is NULL or writable.
pub(crate) unsafe fn make(
    storage: *mut u8,
    storage_len: usize,
    table_out: *mut *const lmc_table,
    make: impl FnOnce() -> Result<AnyTable<'static>, lmc_status>,
) -> lmc_status {
    // SAFETY: the caller's contract is `make_in`'s; `place` takes checked storage.
    unsafe { storage::make_in(storage, storage_len, table_out, make, storage::place) }
}

/// `len` bytes at `ptr` as a slice, if `ptr` is not NULL (any length, 0 included).
///
/// # Safety
/// `ptr` is NULL or readable for `len` elements and alive for `'static` as far as the
/// returned table is used.
pub(crate) unsafe fn slice<T>(ptr: *const T, len: usize) -> Result<&'static [T], lmc_status> {
    if ptr.is_null() {
        return Err(lmc_status::LMC_ERR_NULL_POINTER);
    }
    if !(ptr as usize).is_multiple_of(core::mem::align_of::<T>()) {
        return Err(lmc_status::LMC_ERR_IMAGE_MISALIGNED);
    }
    // SAFETY: non-null, aligned, readable for `len` elements (caller's contract).
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// The value at `ptr`, if it is not NULL and aligned.
///
/// # Safety
/// `ptr` is NULL or readable.
unsafe fn read<T: Copy + 'static>(ptr: *const T) -> Result<T, lmc_status> {
    // SAFETY: the caller's contract is `slice`'s for one element.
    let one = unsafe { slice(ptr, 1)? };
    one.first().copied().ok_or(lmc_status::LMC_ERR_NULL_POINTER)
}

/// Make a table of either kind from a `table.bin` image: framing, version, kind, sizes,
/// CRC and every value are checked. The image is **borrowed, not copied**: it must be
/// 4-byte aligned (`tablegen`'s `table.c` is) and stay in place, unchanged, as long as the
/// table is used (flash is ideal). `storage` (`storage_len` bytes, at least
/// `lmc_table_storage_bytes()`, aligned to `LMC_TABLE_STORAGE_ALIGN`) receives the table;
/// `*table_out` points into it on `LMC_OK` and is NULL otherwise.
///
/// # Safety
/// Each pointer is NULL or valid for its length (`storage` writable, `image` readable,
/// `table_out` writable).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_table_from_image(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    image: *const u8,
    image_len: usize,
    table_out: *mut *const lmc_table,
) -> lmc_status {
    // SAFETY: the caller's contract is `make`'s and `slice`'s.
    unsafe {
        make(storage.cast(), storage_len, table_out, || {
            let bytes = slice(image, image_len)?;
            Ok(image::parse(bytes)?.table()?)
        })
    }
}

/// Make a constant-parameter table from the arrays of `table.h`: `header` (e.g.
/// `LMC_CONSTANT_HEADER_INIT`), `tmax_nm` (`n_speed` values, N·m) and `id_a`
/// (`n_speed·n_torque` values, A), borrowed as [`lmc_table_from_image`] borrows its image.
///
/// # Safety
/// Each pointer is NULL or valid for its length; `header` readable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_table_from_constant_arrays(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    header: *const lmc_constant_header,
    tmax_nm: *const f32,
    tmax_len: usize,
    id_a: *const f32,
    id_len: usize,
    table_out: *mut *const lmc_table,
) -> lmc_status {
    // SAFETY: the caller's contract is `make`'s and `slice`'s.
    unsafe {
        make(storage.cast(), storage_len, table_out, || {
            let h = read(header)?;
            let (tmax, id) = (slice(tmax_nm, tmax_len)?, slice(id_a, id_len)?);
            Ok(AnyTable::Constant(Table::new(
                constant_header(&h),
                tmax,
                id,
            )?))
        })
    }
}

/// The [`TickLimits`] of a C header of either kind (both name the limits alike), written
/// once.
macro_rules! tick_limits {
    ($h:expr) => {
        TickLimits {
            torque_const: $h.torque_const,
            i_max: $h.i_max_a,
            vdc: $h.vdc_v,
            rpm_max: $h.rpm_max,
            rad_s_per_rpm: $h.rad_s_per_rpm,
            modulation_limit: $h.modulation_limit,
            voltage_reserve: $h.voltage_reserve,
        }
    };
}

fn constant_header(h: &lmc_constant_header) -> TableHeader {
    TableHeader {
        limits: tick_limits!(h),
        psi_m: h.psi_m_wb,
        ld: h.ld_h,
        lq: h.lq_h,
        layout: TableLayout {
            n_speed: h.n_speed as usize,
            n_torque: h.n_torque as usize,
        },
    }
}

/// Make a flux-map table from the arrays of `table.h`: `header` (e.g.
/// `LMC_FLUX_HEADER_INIT`), `arrays` and `lengths`, `n_arrays` (= `LMC_FLUX_N_ARRAYS`, 9)
/// of each, in the order `tmax_nm, id_a, iq_a, tenv_nm, id_fw_a, iq_fw_a, psi, tbind_nm,
/// flux_margin_eq` (`LMC_FLUX_ARRAYS_INIT`, `LMC_FLUX_LENGTHS_INIT`), borrowed as
/// [`lmc_table_from_image`] borrows its image; 18 for a map whose halves differ (the
/// `iq ≥ 0` half's, then the `iq < 0` half's; `LMC_FLUX_N_ARRAYS` says which). The 8 arrays
/// of a `table.h` written before
/// `flux_margin_eq` are taken too (the header's `flux_margin` then kept everywhere), and the
/// 7 of one written before `tbind_nm` (the voltage then checked at the interior point).
///
/// # Safety
/// Each pointer is NULL or valid for its length; `arrays` and `lengths` readable for
/// `n_arrays` elements, each array readable for its length.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_table_from_flux_arrays(
    storage: *mut core::ffi::c_void,
    storage_len: usize,
    header: *const lmc_flux_header,
    arrays: *const *const f32,
    lengths: *const usize,
    n_arrays: usize,
    table_out: *mut *const lmc_table,
) -> lmc_status {
    // SAFETY: the caller's contract is `make`'s and `slice`'s.
    unsafe {
        make(storage.cast(), storage_len, table_out, || {
            let h = read(header)?;
            let (ptrs, lens) = (slice(arrays, n_arrays)?, slice(lengths, n_arrays)?);
            let counts = [
                2 * N_ARRAYS,
                N_ARRAYS,
                N_ARRAYS_WITHOUT_MARGIN,
                N_ARRAYS_WITHOUT_TBIND,
            ];
            if !counts.contains(&n_arrays) {
                return Err(lmc_status::LMC_ERR_LENGTH_MISMATCH);
            }
            let mut data: [[&'static [f32]; N_ARRAYS]; 2] = [[&[]; N_ARRAYS]; 2];
            let slots = data.iter_mut().flat_map(|half| half.iter_mut());
            for ((d, &p), &n) in slots.zip(ptrs).zip(lens) {
                *d = slice(p, n)?;
            }
            let header = flux_header(&h);
            let table = FluxTable::new(header, data[0])?;
            if n_arrays < 2 * N_ARRAYS {
                return Ok(AnyTable::FluxMap(table));
            }
            // The iq < 0 half's flux margin: the largest of its `flux_margin_eq`.
            let most = data[1][N_ARRAYS - 1].iter().fold(0.0f32, |m, &v| m.max(v));
            let lower = FluxTableHeader {
                flux_margin: most,
                ..header
            };
            Ok(AnyTable::FluxMap(table.with_lower_half(lower, data[1])?))
        })
    }
}

fn flux_header(h: &lmc_flux_header) -> FluxTableHeader {
    FluxTableHeader {
        limits: tick_limits!(h),
        eq_speed_max: h.eq_speed_max_rpm,
        flux_margin: h.flux_margin,
        layout: FluxTableLayout {
            n_speed: h.n_speed as usize,
            n_torque: h.n_torque as usize,
            n_eq: h.n_eq as usize,
            n_fd: h.n_fd as usize,
            n_fq: h.n_fq as usize,
        },
    }
}

/// Fill `*info` with what `table` is.
///
/// # Safety
/// `table` is NULL or a live handle; `info` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lmc_table_get_info(
    table: *const lmc_table,
    info: *mut lmc_table_info,
) -> lmc_status {
    if info.is_null() {
        return lmc_status::LMC_ERR_NULL_POINTER;
    }
    // SAFETY: the caller's contract is `storage::get`'s.
    let t = match unsafe { storage::get(table) } {
        Ok(t) => t,
        Err(e) => return e,
    };
    let l = t.limits();
    let out = lmc_table_info {
        kind: match t {
            AnyTable::Constant(_) => lmc_table_kind::LMC_TABLE_CONSTANT,
            AnyTable::FluxMap(_) => lmc_table_kind::LMC_TABLE_FLUX_MAP,
        },
        vdc_v: l.vdc,
        rpm_max: l.rpm_max,
        i_max_a: l.i_max,
        rad_s_per_rpm: l.rad_s_per_rpm,
        max_torque_nm: t.tmax_nm().first().copied().unwrap_or(0.0),
    };
    // SAFETY: non-null and writable (caller's contract).
    unsafe { info.write(out) };
    lmc_status::LMC_OK
}

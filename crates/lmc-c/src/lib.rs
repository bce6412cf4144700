//! # lmc-c — lmc's per-tick lookup as a C library
//!
//! The Rust core ([`lmc_core`]) behind a C ABI, so that a C firmware gets the numbers the
//! Rust tests prove, bit for bit: `liblmc_c.a` and the cbindgen header `include/lmc.h`.
//! `no_std`, no allocation, no globals: a table lives in storage the caller provides
//! ([`lmc_table_storage_bytes`], [`LMC_TABLE_STORAGE_BYTES`]) and borrows its data (a
//! `table.bin` image in flash, or the arrays of `table.h`), which must outlive it.
//!
//! | module | content |
//! |---|---|
//! | [`status`] | [`lmc_status`]: one code per failure, [`lmc_status_name`] |
//! | [`command`] | [`lmc_command`], the `LMC_FLAG_*` bits, [`lmc_lookup`] |
//! | [`storage`] | the table in caller storage: placement and checked access |
//! | [`init`] | [`lmc_table_from_image`], [`lmc_table_from_constant_arrays`], [`lmc_table_from_flux_arrays`], [`lmc_table_get_info`] |
//! | [`set`] | table sets over magnet temperature: [`lmc_set_from_image`], [`lmc_table_from_set`] |
//! | [`estimator`] | the magnet temperature without a sensor: [`lmc_estimator_init`], [`lmc_estimator_tick`], [`lmc_estimator_slow`], [`lmc_estimator_magnet_c`] |
//!
//! Every pointer and length is checked; nothing panics across the boundary (the core's
//! constructors return `Result`s and its lookups are panic-free); the `panic-handler`
//! feature (default) supplies the handler a firmware without Rust needs.
#![no_std]
#![allow(non_camel_case_types)]

pub mod command;
pub mod estimator;
pub mod init;
pub mod set;
pub mod status;
pub mod storage;

pub use command::{lmc_command, lmc_lookup};
pub use estimator::{
    LMC_ESTIMATOR_WORDS, lmc_estimator, lmc_estimator_init, lmc_estimator_magnet_c,
    lmc_estimator_params, lmc_estimator_slow, lmc_estimator_tick, lmc_estimator_winding_c,
};
pub use init::{
    lmc_constant_header, lmc_flux_header, lmc_table_from_constant_arrays,
    lmc_table_from_flux_arrays, lmc_table_from_image, lmc_table_get_info, lmc_table_info,
    lmc_table_kind,
};
pub use set::{lmc_set, lmc_set_from_image, lmc_set_work_floats, lmc_table_from_set};
pub use status::{lmc_status, lmc_status_name};
pub use storage::{
    LMC_TABLE_STORAGE_ALIGN, LMC_TABLE_STORAGE_BYTES, lmc_table, lmc_table_storage_bytes,
};

/// Halt on a Rust panic (none is reachable: see the crate docs): `udf` traps into the
/// firmware's HardFault handler on Arm; elsewhere the C library's `abort`.
#[cfg(feature = "panic-handler")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    #[cfg(target_arch = "arm")]
    loop {
        // SAFETY: `udf` raises an undefined-instruction fault and has no other effect.
        unsafe { core::arch::asm!("udf #0") };
    }
    #[cfg(not(target_arch = "arm"))]
    {
        unsafe extern "C" {
            fn abort() -> !;
        }
        // SAFETY: the C library's `abort` takes no arguments and does not return.
        unsafe { abort() }
    }
}

/// The unwinder's personality routine the precompiled `core` of hosted targets refers to;
/// never called (this library is built with `panic = "abort"`). Bare-metal targets (the
/// firmware) need none.
///
/// cbindgen:ignore
#[cfg(all(feature = "panic-handler", not(target_os = "none")))]
#[unsafe(no_mangle)]
pub extern "C" fn rust_eh_personality() {}

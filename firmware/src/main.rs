//! Cortex-M4F firmware example for QEMU (`mps2-an386`): the paper motor's table and the
//! PM270L8 flux-map table, compiled in from `tablegen`'s Rust exports, looked up over fixed
//! inputs; every output must equal, bit for bit, what the host computed (`vectors.rs`,
//! `fluxmap_vectors.rs`), and the magnet-temperature estimator's ticks and slow steps over
//! fixed samples against the host's estimate (`estimator_vectors.rs`). Exits through
//! semihosting with status 0 on success, 1 on any mismatch.
//!
//! It also estimates instructions per lookup: under `qemu -icount shift=0` one instruction
//! takes 1 ns of virtual time, and SysTick (25 MHz core clock on this board) counts it.
#![no_std]
#![no_main]

use cortex_m::peripheral::{SYST, syst::SystClkSource};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use lmc_core::table::fluxmap::FluxTable;
use lmc_core::{Command, Flags, Table};
use panic_semihosting as _;

mod generated {
    include!("../fixtures/paper_table.rs");
}
#[path = "../fixtures/vectors.rs"]
mod vectors;
mod fluxmap {
    include!("../fixtures/pm270l8_table.rs");
}
#[path = "../fixtures/estimator_vectors.rs"]
mod estimator_vectors;
#[path = "../fixtures/fluxmap_vectors.rs"]
mod fluxmap_vectors;
#[path = "../fixtures/set_vectors.rs"]
mod set_vectors;

/// 4-byte alignment for an included image, so the blend reads its floats in place.
#[repr(C, align(4))]
struct Aligned<T: ?Sized>(T);

/// The paper motor's table set over magnet temperature (−40, 20, 80, 150 °C) and winding
/// temperature (−40, 180 °C).
static SET_IMAGE: &Aligned<[u8]> = &Aligned(*include_bytes!("../fixtures/paper_set.bin"));
/// The magnet temperature `set_vectors.rs` was computed at (°C).
const SET_TEMP_C: f32 = 65.0;
/// The winding temperature `set_vectors.rs` was computed at (°C).
const SET_WINDING_C: f32 = 110.0;
/// Values of the working table the blend fills (the paper layout: 64 + 64 × 32).
const WORK_LEN: usize = 2112;

/// A host vector: `(torque_nm, speed_rpm, vdc, id bits, iq bits, flags)`.
type Vector = (f32, f32, f32, u32, u32, u16);

/// The per-tick paths a vector takes, by its host flags: interior (neither voltage-limited
/// nor derated), on the voltage (flux) limit, derated.
const PATHS: [&str; 3] = ["interior", "voltage-limited", "derated"];

fn path_of(flags: u16) -> usize {
    let f = Flags::from_bits_truncate(flags);
    if f.contains(Flags::DERATED) {
        2
    } else if f.contains(Flags::VOLTAGE_LIMITED) {
        1
    } else {
        0
    }
}

/// `(count, median, max)` of the instructions of the vectors that take `path`.
fn path_counts(
    vectors: &[Vector],
    per_call: &[u32],
    path: usize,
    scratch: &mut [u32],
) -> (usize, u32, u32) {
    let mut n = 0;
    for (v, &c) in vectors.iter().zip(per_call) {
        if path_of(v.5) == path {
            scratch[n] = c;
            n += 1;
        }
    }
    scratch[..n].sort_unstable();
    match n {
        0 => (0, 0, 0),
        _ => (n, scratch[n / 2], scratch[n - 1]),
    }
}

/// Mismatches of `lookup` against `vectors`, and instructions per lookup (min, median, max;
/// and `(count, median, max)` per path of [`PATHS`]) measured by SysTick under
/// `qemu -icount shift=0`, loop overhead `overhead` removed.
fn run_vectors(
    syst: &mut SYST,
    vectors: &[Vector],
    per_call: &mut [u32],
    overhead: u32,
    lookup: impl Fn(f32, f32, f32) -> Command,
) -> (u32, u32, u32, u32, [(usize, u32, u32); 3]) {
    let ns_per_tick = 1_000_000_000 / CORE_HZ;
    let mut mismatches = 0u32;
    for (k, &(t, s, v, id, iq, flags)) in vectors.iter().enumerate() {
        let c = lookup(t, s, v);
        if c.id_a.to_bits() != id || c.iq_a.to_bits() != iq || c.flags.bits() != flags {
            mismatches += 1;
            hprintln!(
                "mismatch #{}: lookup({}, {}, {}) = ({}, {}, {:#x}), host ({}, {}, {:#x})",
                k,
                t,
                s,
                v,
                c.id_a,
                c.iq_a,
                c.flags.bits(),
                f32::from_bits(id),
                f32::from_bits(iq),
                flags
            );
        }
        syst.clear_current();
        let start = SYST::get_current();
        for _ in 0..REPEAT {
            core::hint::black_box(lookup(
                core::hint::black_box(t),
                core::hint::black_box(s),
                core::hint::black_box(v),
            ));
        }
        let end = SYST::get_current();
        per_call[k] = (elapsed_ticks(start, end) * ns_per_tick / REPEAT).saturating_sub(overhead);
    }
    let n = vectors.len();
    let mut scratch = [0u32; MAX_VECTORS];
    let paths = [0, 1, 2].map(|p| path_counts(vectors, &per_call[..n], p, &mut scratch));
    let per_call = &mut per_call[..n];
    per_call.sort_unstable();
    (
        mismatches,
        per_call[0],
        per_call[n / 2],
        per_call[n - 1],
        paths,
    )
}

/// QEMU's MPS2 core clock (Hz): one SysTick tick is 40 ns, i.e. 40 instructions at shift=0.
const CORE_HZ: u32 = 25_000_000;
/// The most vectors of one set.
const MAX_VECTORS: usize = 256;
/// Lookups per timed batch.
const REPEAT: u32 = 64;

/// SysTick ticks from `start` to `end` (raw counter values; it counts down, 24 bits).
fn elapsed_ticks(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & 0x00FF_FFFF
}

#[entry]
fn main() -> ! {
    let mut core = cortex_m::Peripherals::take().unwrap();
    let syst = &mut core.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(0x00FF_FFFF);
    syst.clear_current();
    syst.enable_counter();
    let ns_per_tick = 1_000_000_000 / CORE_HZ;
    // Construction (validation + the start grid of the fast ellipse path), once at boot.
    let start = SYST::get_current();
    let table = match Table::new(
        generated::TABLE_HEADER,
        &generated::TABLE_TMAX_NM,
        &generated::TABLE_ID_A,
    ) {
        Ok(t) => t,
        Err(_) => fail("lmc firmware: table rejected"),
    };
    let table_new_instructions = elapsed_ticks(start, SYST::get_current()) * ns_per_tick;
    let flux = match FluxTable::new(fluxmap::FLUX_TABLE_HEADER, fluxmap::FLUX_ARRAYS) {
        Ok(t) => t,
        Err(_) => fail("lmc firmware: flux-map table rejected"),
    };
    // Loop overhead: the same batch with a trivial body.
    let start = SYST::get_current();
    for _ in 0..REPEAT {
        core::hint::black_box(core::hint::black_box(1.0f32) + core::hint::black_box(2.0f32));
    }
    let overhead = elapsed_ticks(start, SYST::get_current()) * ns_per_tick / REPEAT;
    // The table set: parse (CRC of every slice) once, then the slow call that blends the four
    // slices around the magnet and winding temperatures into the working table.
    let start = SYST::get_current();
    let set = lmc_core::image::TableSet::parse(&SET_IMAGE.0);
    let set_parse_instructions = elapsed_ticks(start, SYST::get_current()) * ns_per_tick;
    // The working table in RAM, taken once (cortex-m's singleton: no `unsafe`).
    let Some(work) = cortex_m::singleton!(: [f32; WORK_LEN] = [0.0; WORK_LEN]) else {
        fail("lmc firmware: working table already taken");
    };
    let start = SYST::get_current();
    let blended = set.and_then(|s| s.blend_with_winding(SET_TEMP_C, SET_WINDING_C, work));
    let blend_instructions = elapsed_ticks(start, SYST::get_current()) * ns_per_tick;
    let blended = match blended {
        Ok(t) => t,
        Err(_) => fail("lmc firmware: table set rejected"),
    };
    // The magnet-temperature estimate: the lumped thermal network stepped at a slow rate
    // (here 100 steps of 10 ms with a constant loss), f32.
    let mut thermal = lmc_core::thermal::ThermalNetwork::new(
        lmc_core::thermal::ThermalParams::TRACTION_DEFAULT.to_f32(),
        25.0f32,
    );
    let heat = lmc_core::thermal::Heat {
        winding_w: core::hint::black_box(1500.0f32),
        magnet_w: 150.0,
        housing_w: 800.0,
    };
    let start = SYST::get_current();
    for _ in 0..100 {
        core::hint::black_box(&mut thermal).step(
            core::hint::black_box(heat),
            core::hint::black_box(65.0),
            core::hint::black_box(0.01),
        );
    }
    let thermal_instructions = elapsed_ticks(start, SYST::get_current()) * ns_per_tick / 100;
    let (derating_instructions, derated) = run_derating();
    let (estimator_mismatches, tick_instructions, slow_instructions) =
        run_estimator(syst, overhead);
    let mut per_call = [0u32; MAX_VECTORS];
    let mut mismatches = estimator_mismatches;
    let runs: [(&str, &[Vector]); 3] = [
        ("paper table", &vectors::VECTORS),
        ("flux-map table (PM270L8)", &fluxmap_vectors::FLUX_VECTORS),
        ("table set blended at 65 degC", &set_vectors::SET_VECTORS),
    ];
    for (k, (name, set)) in runs.iter().enumerate() {
        let (bad, min, median, max, paths) = if k == 0 {
            run_vectors(syst, set, &mut per_call, overhead, |t, s, v| {
                table.lookup(t, s, v)
            })
        } else if k == 1 {
            run_vectors(syst, set, &mut per_call, overhead, |t, s, v| {
                flux.lookup(t, s, v)
            })
        } else {
            run_vectors(syst, set, &mut per_call, overhead, |t, s, v| {
                blended.lookup(t, s, v)
            })
        };
        mismatches += bad;
        hprintln!(
            "lmc firmware: {}: {} vectors, {} mismatches; instructions per lookup (qemu -icount, loop overhead {} removed, +-{}): min {} median {} max {}",
            name,
            set.len(),
            bad,
            overhead,
            ns_per_tick / REPEAT + 1,
            min,
            median,
            max
        );
        for (path, (count, median, max)) in PATHS.iter().zip(paths) {
            hprintln!(
                "lmc firmware:   {}: {} vectors, median {}, max {}",
                path,
                count,
                median,
                max
            );
        }
    }
    hprintln!(
        "lmc firmware: Table::new {} instructions (+-{})",
        table_new_instructions,
        ns_per_tick
    );
    hprintln!(
        "lmc firmware: thermal network step {} instructions (+-{}); magnet estimate after 1 s {} degC",
        thermal_instructions,
        ns_per_tick / 100 + 1,
        thermal.temps.magnet_c
    );
    hprintln!(
        "lmc firmware: thermal derating step (allowed share and limited command) {} instructions (+-{}); at winding 175 degC, -200 N·m of 150 N·m: {} N·m",
        derating_instructions,
        ns_per_tick / 100 + 1,
        derated
    );
    if derated != -75.0 {
        fail("lmc firmware: thermal derating differs from the host's");
    }
    hprintln!(
        "lmc firmware: magnet-temperature estimator: {} periods, {} mismatches; observer tick {} instructions (+-{}), slow task (heat, predict, update) median {} max {} (+-{})",
        estimator_vectors::PERIODS.len(),
        estimator_mismatches,
        tick_instructions,
        ns_per_tick / REPEAT + 1,
        slow_instructions.0,
        slow_instructions.1,
        ns_per_tick
    );
    hprintln!(
        "lmc firmware: table set: TableSet::parse {} instructions, blend at magnet {} degC, winding {} degC (four slices checked and blended, Table::new) {} instructions (+-{})",
        set_parse_instructions,
        SET_TEMP_C,
        SET_WINDING_C,
        blend_instructions,
        ns_per_tick
    );
    if mismatches != 0 {
        fail("lmc firmware: outputs differ from the host's");
    }
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}

/// The slow task's thermal derating ([`lmc_core::derating`]): the share of the envelope
/// allowed at the winding and magnet estimates and the command limited to it, 100 times;
/// instructions per step and the command at winding 175 °C (half the band left: -75 N·m of
/// a -200 N·m request against a 150 N·m envelope, exactly, as on the host).
fn run_derating() -> (u32, f32) {
    let ns_per_tick = 1_000_000_000 / CORE_HZ;
    let d = lmc_core::derating::ThermalDerating {
        winding_max_c: 180.0f32,
        magnet_max_c: 150.0,
        band_k: 10.0,
    };
    let mut last = 0.0f32;
    let start = SYST::get_current();
    for _ in 0..100 {
        let d = core::hint::black_box(&d);
        let allowed = d.allowed(core::hint::black_box(175.0), core::hint::black_box(100.0));
        last = d
            .limit(
                core::hint::black_box(-200.0),
                core::hint::black_box(150.0),
                allowed,
            )
            .torque_nm;
    }
    let instructions = elapsed_ticks(start, SYST::get_current()) * ns_per_tick / 100;
    (instructions, core::hint::black_box(last))
}

/// The magnet-temperature estimator over the fixture's periods: per period its ticks
/// (observer sums) and one slow step (the period's heat from the motor's loss, the Kalman
/// predict and update), the estimate compared bit for bit with the host's. Returns the
/// mismatches, the instructions of one tick (loop overhead `overhead` removed) and of the slow
/// step (median, max over the periods).
fn run_estimator(syst: &mut SYST, overhead: u32) -> (u32, u32, (u32, u32)) {
    use estimator_vectors as ev;
    use lmc_core::estimator::TemperatureEstimator;
    use lmc_core::estimator::heat::PeriodHeat as _;
    use lmc_core::estimator::observer::Sample;
    let ns_per_tick = 1_000_000_000 / CORE_HZ;
    let mut est = TemperatureEstimator::new(ev::THERMAL, ev::CONFIG, ev::INITIAL_C);
    let (mut bad, mut tick_cost, mut slow) = (0u32, 0u32, [0u32; ev::PERIODS.len()]);
    for (k, &(id, iq, ud, uq, w, magnet, winding)) in ev::PERIODS.iter().enumerate() {
        let s = Sample {
            id_a: id,
            iq_a: iq,
            ud_v: ud,
            uq_v: uq,
            omega_rad_s: w,
        };
        for tick in 0..ev::TICKS {
            if (k, tick) == ev::NAN_AT {
                est.tick(&Sample {
                    uq_v: f32::NAN,
                    ..s
                });
            } else {
                est.tick(&s);
            }
        }
        // One tick, timed on a copy so the estimate is not disturbed.
        let mut copy = est;
        syst.clear_current();
        let start = SYST::get_current();
        for _ in 0..REPEAT {
            core::hint::black_box(&mut copy).tick(core::hint::black_box(&s));
        }
        let t = elapsed_ticks(start, SYST::get_current()) * ns_per_tick / REPEAT;
        tick_cost = tick_cost.max(t.saturating_sub(overhead));
        syst.clear_current();
        let start = SYST::get_current();
        let heat = ev::LOSS.heat(&est.period(), est.winding_c());
        let e = core::hint::black_box(&mut est).slow(&ev::FLUX, heat, ev::COOLANT_C, ev::PERIOD_S);
        slow[k] = elapsed_ticks(start, SYST::get_current()) * ns_per_tick;
        if e.magnet_c.to_bits() != magnet || e.winding_c.to_bits() != winding {
            bad += 1;
            hprintln!(
                "estimator mismatch #{}: magnet {} winding {}, host {} {}",
                k,
                e.magnet_c,
                e.winding_c,
                f32::from_bits(magnet),
                f32::from_bits(winding)
            );
        }
    }
    slow.sort_unstable();
    (bad, tick_cost, (slow[slow.len() / 2], slow[slow.len() - 1]))
}

/// Print `why`, exit QEMU with failure, and stop.
fn fail(why: &str) -> ! {
    hprintln!("{}", why);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

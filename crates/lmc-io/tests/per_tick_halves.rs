//! The per-tick table of a map whose measured halves differ: the `iq < 0` half tabulated as
//! measured (the table of the map reflected in iq), looked up for negative torques, carried
//! through the image; a map whose halves are mirror images keeps one half.
use lmc_core::MachineModel;
use lmc_core::fluxmap::solver::optimal_current;
use lmc_core::image::FluxImage;
use lmc_core::table::fluxmap::{FluxTable, FluxTableLayout};
use lmc_io::NamedFluxMapMotor;
use lmc_io::owned::OwnedFluxTable;
use lmc_testkit::judge::quantile;

/// The reproduction: a 5 A grid of ±150 A, `ψd = 0.04 + 2.5e-4·d + 2e-6·q`,
/// `ψq = 6e-4·q + 0.004·tanh(q/50)²` (the halves differ), 10 poles, 145 A, 400 V.
fn asymmetric() -> NamedFluxMapMotor {
    let flux = |d: f64, q: f64| {
        (
            0.04 + 2.5e-4 * d + 2e-6 * q,
            6e-4 * q + 0.004 * (q / 50.0).tanh().powi(2),
        )
    };
    lmc_testkit::saturated::bench("asym", flux).unwrap()
}

/// Requests of both signs over speed, DC link (60–100 %) and torque (5–95 % of the envelope of
/// their sign: of the map, and of the map reflected in iq), each `(torque, speed, vdc)`.
fn requests(m: &NamedFluxMapMotor) -> Vec<(f64, f64, f64)> {
    let model = m.motor();
    let d = *model.drive();
    let reflected = lmc_io::fluxmap_file::reflected(model.map());
    let lower =
        lmc_core::fluxmap::motor::FluxMapMotor::new(reflected.map().unwrap(), m.params()).unwrap();
    let mut out = Vec::new();
    for k in 0..240 {
        let speed = d.rpm_max * (k % 12) as f64 / 11.5;
        let vdc = d.vdc * (0.6 + 0.4 * ((k / 12) % 4) as f64 / 3.0);
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        let half = if sign > 0.0 { model } else { &lower };
        let Ok(env) = half.max_torque(speed, vdc) else {
            continue;
        };
        let frac = 0.05 + 0.9 * ((k / 48) as f64 / 4.0);
        out.push((sign * frac * env.torque_nm.abs(), speed, vdc));
    }
    out
}

/// Both signs meet the per-tick targets on the map as measured (torque within 0.5 %, the
/// limits, excess loss over the exact optimum median ≤ 0.2 %, p99 ≤ 2 %), the negative ones
/// with `iq < 0`. The same table with its `iq ≥ 0` half only (the mirror of before) misses
/// the negative torques by several per cent.
#[test]
fn a_map_whose_halves_differ_gets_both_halves_per_tick() {
    let m = asymmetric();
    let motor = m.motor();
    assert!(!motor.halves_mirrored());
    let owned = OwnedFluxTable::generate(motor, FluxTableLayout::DEFAULT).unwrap();
    let table = owned.table();
    assert!(table.lower().is_some());
    let d = owned.data();
    let mirrored_only =
        FluxTable::new(d.header, d.arrays.each_ref().map(|v| v.as_slice())).unwrap();
    let (mut torque, mut voltage, mut current, mut excess) =
        (0.0f64, f64::NEG_INFINITY, f64::NEG_INFINITY, Vec::new());
    let mut mirrored_torque = 0.0f64;
    for (t, speed, vdc) in requests(&m) {
        let c = table.lookup(t as f32, speed as f32, vdc as f32);
        let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
        assert!(iq * t >= 0.0, "{t} -> {c:?}");
        let omega = motor.omega(speed);
        let e = (motor.torque_nm(id, iq) - t).abs() / t.abs();
        torque = torque.max(e);
        voltage = voltage.max(motor.voltage_sq(id, iq, omega).sqrt() / motor.vmax(vdc) - 1.0);
        current = current.max(id.hypot(iq) / motor.params().drive.i_max - 1.0);
        let exact = optimal_current(motor, t, speed, vdc).unwrap();
        let loss = |id: f64, iq: f64| motor.loss(id, iq, omega).total_w;
        excess.push(loss(id, iq) / loss(exact.id_a, exact.iq_a) - 1.0);
        if t < 0.0 {
            let o = mirrored_only.lookup(t as f32, speed as f32, vdc as f32);
            let made = motor.torque_nm(f64::from(o.id_a), f64::from(o.iq_a));
            mirrored_torque = mirrored_torque.max((made - t).abs() / t.abs());
        }
    }
    excess.sort_by(f64::total_cmp);
    let (median, p99) = (quantile(&excess, 0.5), quantile(&excess, 0.99));
    println!(
        "asymmetric map, both halves per tick, {} requests: torque off max {:.3} %, voltage beyond {:.4} %, current beyond {:.4} %, excess loss median {:.4} %, p99 {:.3} %; the iq >= 0 half mirrored: negative torques off by up to {:.2} %",
        excess.len(),
        100.0 * torque,
        100.0 * voltage,
        100.0 * current,
        100.0 * median,
        100.0 * p99,
        100.0 * mirrored_torque
    );
    assert!(torque <= 5e-3, "torque {torque:e}");
    assert!(
        voltage <= 1e-4 && current <= 1e-6,
        "{voltage:e} {current:e}"
    );
    assert!(median <= 2e-3 && p99 <= 2e-2, "excess {median:e} {p99:e}");
    assert!(mirrored_torque > 2e-2, "{mirrored_torque:e}");
    let c = table.lookup(-30.0, 1000.0, 400.0);
    let made = motor.torque_nm(f64::from(c.id_a), f64::from(c.iq_a));
    assert!(
        (made + 30.0).abs() <= 0.15,
        "lookup(-30, 1000) makes {made} N·m: {c:?}"
    );
}

/// The image of a two-half table holds both halves: read in place and copied, it looks up bit
/// for bit as the table it was made from, for either sign; a mirror-image map's image has one.
#[test]
fn both_halves_go_through_the_image() {
    let m = asymmetric();
    let owned = OwnedFluxTable::generate(m.motor(), FluxTableLayout::DEFAULT).unwrap();
    let image = owned.image();
    let words: Vec<u32> = image
        .chunks(4)
        .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let aligned: &[u8] = bytemuck::cast_slice(&words);
    let img = FluxImage::parse(aligned).unwrap();
    assert!(img.has_lower_half());
    let borrowed = img.table().unwrap();
    let copied = OwnedFluxTable::from_image(&img).unwrap();
    assert_eq!(copied.image(), image);
    for (t, speed, vdc) in requests(&m) {
        let (t, s, v) = (t as f32, speed as f32, vdc as f32);
        let [a, b, c] = [
            owned.table().lookup(t, s, v),
            borrowed.lookup(t, s, v),
            copied.table().lookup(t, s, v),
        ];
        let bits = |c: lmc_core::Command| (c.id_a.to_bits(), c.iq_a.to_bits(), c.flags);
        assert_eq!(bits(a), bits(b));
        assert_eq!(bits(a), bits(c));
    }
    let pm = lmc_testkit::pm270l8::motor();
    let one = OwnedFluxTable::generate(pm.motor(), FluxTableLayout::DEFAULT).unwrap();
    assert!(one.table().lower().is_none());
    assert!(!FluxImage::parse(&one.image()).unwrap().has_lower_half());
}

/// A `iq < 0` half of another layout or another DC link than the `iq ≥ 0` half is refused,
/// naming why.
#[test]
fn halves_of_different_tables_are_refused() {
    use lmc_core::table::fluxmap::FluxTableError;
    let owned = OwnedFluxTable::generate(asymmetric().motor(), FluxTableLayout::DEFAULT).unwrap();
    let d = owned.data();
    let lower = d.lower.as_ref().unwrap();
    let upper = FluxTable::new(d.header, d.arrays.each_ref().map(|v| v.as_slice())).unwrap();
    let lower_arrays = lower.arrays.each_ref().map(|v| v.as_slice());
    let mut other = lower.header;
    other.limits.vdc *= 0.5;
    let e = upper.with_lower_half(other, lower_arrays).unwrap_err();
    assert_eq!(e, FluxTableError::HalvesDiffer);
    assert!(e.to_string().contains("iq < 0 half"), "{e}");
    assert!(upper.with_lower_half(lower.header, lower_arrays).is_ok());
}

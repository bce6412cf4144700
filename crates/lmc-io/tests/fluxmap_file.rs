//! Flux-map files: the PM270L8 FEA map reads, mirrors and round-trips; every kind of bad map
//! is an error naming the file, and the row and column where there is one.
use std::path::{Path, PathBuf};

use lmc_core::MachineModel;
use lmc_io::{AnyMotor, OwnedFluxMap, load_motor_spec, parse_motor_spec};

fn data() -> PathBuf {
    lmc_testkit::pm270l8::dir()
}

fn pm270l8_csv() -> String {
    std::fs::read_to_string(data().join("pm270l8.csv")).unwrap()
}

fn pm270l8_toml() -> String {
    std::fs::read_to_string(data().join("pm270l8.toml")).unwrap()
}

#[test]
fn the_fea_map_reads_mirrored_and_round_trips() {
    let m = OwnedFluxMap::parse(&pm270l8_csv(), Path::new("pm270l8.csv")).unwrap();
    assert!(m.mirrored && m.has_losses());
    assert_eq!(m.id_a, vec![-200.0, -160.0, -120.0, -80.0, -40.0, 0.0]);
    assert_eq!(m.iq_a.len(), 11);
    let n = m.id_a.len();
    // psi_d even, psi_q odd in iq; losses even.
    for j in 0..5 {
        let (neg, pos) = (j, 10 - j);
        for i in 0..n {
            assert_eq!(m.psi_d_wb[neg * n + i], m.psi_d_wb[pos * n + i]);
            assert_eq!(m.psi_q_wb[neg * n + i], -m.psi_q_wb[pos * n + i]);
            assert_eq!(m.losses_w[1][neg * n + i], m.losses_w[1][pos * n + i]);
        }
    }
    // A value from the file: (id -200, iq 0) has psi_d -0.151411.
    assert_eq!(m.psi_d_wb[5 * n], -0.151411);
    let again = OwnedFluxMap::parse(&m.to_csv(), Path::new("again.csv")).unwrap();
    assert_eq!(again.psi_q_wb, m.psi_q_wb);
    assert!(!again.mirrored);
}

#[test]
fn the_pm270l8_motor_file_loads_and_its_torque_matches_the_fea_column() {
    let AnyMotor::FluxMap(m) = load_motor_spec(&data().join("pm270l8.toml")).unwrap() else {
        panic!("a flux-map motor")
    };
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    // At grid nodes the interpolant returns the node values, so the torque is the FEA one.
    let t = m.map().torque_nm.clone().unwrap();
    let k = 2 * 6 + 3 + 30; // iq row 7 of 11 (80 A), id -80 A
    let (id, iq) = (m.map().id_a[k % 6], m.map().iq_a[k / 6]);
    assert!(
        (m.motor().torque_nm(id, iq) - t[k]).abs() < 1e-3 * t[k].abs().max(1.0),
        "{id} {iq}"
    );
}

fn expect_error(csv: &str, toml: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.csv"), csv).unwrap();
    let toml_path = dir.path().join("m.toml");
    let toml = toml.replace("pm270l8.csv", "m.csv");
    std::fs::write(&toml_path, &toml).unwrap();
    let e = parse_motor_spec(&toml, &toml_path).unwrap_err().to_string();
    for n in needles {
        assert!(e.contains(n), "{n:?} missing from: {e}");
    }
}

#[test]
fn every_bad_map_is_an_error_naming_file_row_and_column() {
    let csv = pm270l8_csv();
    let toml = pm270l8_toml();
    let lines: Vec<&str> = csv.lines().collect();
    let with_line = |k: usize, new: &str| {
        let mut l = lines.clone();
        l[k] = new;
        l.join("\n") + "\n"
    };
    expect_error(
        &csv.replace("psi_q_wb", "psi_x"),
        &toml,
        &["m.csv", "unknown column `psi_x`"],
    );
    expect_error(&csv.replace(",psi_q_wb", ""), &toml, &["m.csv"]);
    // Row 3 of the file is (-160, 0).
    expect_error(
        &with_line(2, "-160,0,abc,0,0,662.161,256.99,58.52"),
        &toml,
        &["m.csv", "row 3", "`psi_d_wb`", "not a number"],
    );
    expect_error(
        &with_line(2, "-160,0,NaN,0,0,662.161,256.99,58.52"),
        &toml,
        &["row 3", "`psi_d_wb`", "not finite"],
    );
    expect_error(
        &with_line(2, "-200,0,-0.1,0,0,662.161,256.99,58.52"),
        &toml,
        &["row 3", "repeats the grid point", "row 2"],
    );
    let missing = lines[..lines.len() - 1].join("\n") + "\n";
    expect_error(
        &missing,
        &toml,
        &["m.csv", "not a full rectangular grid", "missing"],
    );
    // psi_d of (-160, 0) below that of (-200, 0): not increasing along id.
    expect_error(
        &with_line(2, "-160,0,-0.2,0,0,662.161,256.99,58.52"),
        &toml,
        &["rows 2 and 3", "`psi_d_wb`", "does not increase along id"],
    );
    // psi_q of (-200, 40) made negative: not increasing along iq (row 8 is (-200, 40)).
    assert!(lines[7].starts_with("-200,40,"));
    let row8: Vec<&str> = lines[7].split(',').collect();
    let bad_q = format!("-200,40,{},-0.5,{}", row8[2], row8[4..].join(","));
    expect_error(
        &with_line(7, &bad_q),
        &toml,
        &["rows 8 and 2", "`psi_q_wb`", "does not increase along iq"],
    );
    expect_error(
        &csv,
        &toml.replace("i_max = 200.0", "i_max = 250.0"),
        &["m.csv", "outside the flux map"],
    );
    expect_error(
        &csv,
        &toml.replace("loss_ref_rpm = 3000.0", ""),
        &["m.toml", "loss_ref_rpm"],
    );
    let no_loss: String = csv
        .lines()
        .map(|l| l.split(',').take(5).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    expect_error(
        &no_loss,
        &toml,
        &["m.toml", "`loss_ref_rpm` needs loss columns"],
    );
    let steinmetz = toml.replace("loss_ref_rpm = 3000.0", "");
    expect_error(&no_loss, &steinmetz, &["missing key `c_fe`"]);
    expect_error(&csv, &toml.replace("poles = 8", "poles = 7"), &["`poles`"]);
    expect_error(&csv, &format!("{toml}\nld = 1e-3\n"), &["unknown key `ld`"]);
    // A map without loss columns and c_fe, gamma is fine.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.csv"), &no_loss).unwrap();
    let t = steinmetz.replace("pm270l8.csv", "m.csv") + "c_fe = 0.5\ngamma = 1.6\n";
    assert!(matches!(
        parse_motor_spec(&t, &dir.path().join("m.toml")).unwrap(),
        AnyMotor::FluxMap(_)
    ));
}

#[test]
fn a_fea_torque_that_disagrees_with_the_fluxes_is_a_warning() {
    let csv = pm270l8_csv();
    let lines: Vec<String> = csv
        .lines()
        .map(|l| {
            if l.starts_with("-120,120,") {
                let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
                f[4] = "10".into();
                f.join(",")
            } else {
                l.to_string()
            }
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pm270l8.csv"), lines.join("\n") + "\n").unwrap();
    let p = dir.path().join("m.toml");
    let AnyMotor::FluxMap(m) = parse_motor_spec(&pm270l8_toml(), &p).unwrap() else {
        panic!()
    };
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("FEA torque") && w.contains("(id -120, iq")),
        "{:?}",
        m.warnings
    );
}

/// Defect: a map with some loss columns (FEA often gives hysteresis and eddy loss and no
/// magnet loss) was refused ("loss columns come together"); a missing column is zero loss.
#[test]
fn a_map_with_some_loss_columns_reads_missing_ones_as_zero() {
    let full = OwnedFluxMap::parse(&pm270l8_csv(), Path::new("pm270l8.csv")).unwrap();
    let no_magnet: String = pm270l8_csv()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    assert!(no_magnet.starts_with("id_a,iq_a,psi_d_wb,psi_q_wb,torque_nm,p_hyst_w,p_eddy_w\n"));
    let m = OwnedFluxMap::parse(&no_magnet, Path::new("m.csv")).unwrap();
    assert!(m.has_losses());
    assert_eq!(m.losses_w[0], full.losses_w[0]);
    assert_eq!(m.losses_w[1], full.losses_w[1]);
    assert!(
        m.losses_w[2].iter().all(|&w| w == 0.0) && m.losses_w[2].len() == full.losses_w[2].len()
    );
    // The motor's iron loss is then the sum of the two components there are.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pm270l8.csv"), &no_magnet).unwrap();
    let AnyMotor::FluxMap(motor) =
        parse_motor_spec(&pm270l8_toml(), &dir.path().join("m.toml")).unwrap()
    else {
        panic!("a flux-map motor")
    };
    let AnyMotor::FluxMap(reference) = load_motor_spec(&data().join("pm270l8.toml")).unwrap()
    else {
        panic!("a flux-map motor")
    };
    let omega = motor.motor().omega(3000.0);
    let (id, iq) = (-80.0, 120.0);
    let k = full.id_a.iter().position(|&x| x == id).unwrap()
        + full.iq_a.iter().position(|&x| x == iq).unwrap() * full.id_a.len();
    let magnet_w = full.losses_w[2][k];
    let (a, b) = (
        motor.motor().loss(id, iq, omega).iron_w,
        reference.motor().loss(id, iq, omega).iron_w,
    );
    assert!((b - a - magnet_w).abs() < 1e-9 * b, "{a} {b} {magnet_w}");
    // Without `loss_ref_rpm` a map with any loss column is an error naming the key.
    expect_error(
        &no_magnet,
        &pm270l8_toml().replace("loss_ref_rpm = 3000.0", ""),
        &["m.toml", "loss_ref_rpm"],
    );
}

/// The measured-map reproduction, with a ridge of ψd along iq = 0 strong enough that
/// ψd does not increase along id there: the map is read, made monotone by the least change,
/// and the change is reported where it was; cells away from the ridge are bit-identical; the
/// motor's warnings carry it. A map broken by more than noise is still refused.
#[test]
fn a_ridge_of_measurement_noise_is_regularised_and_reported() {
    let truth = |d: f64, q: f64| {
        let ridge = 0.006 * (-(q / 5.0).powi(2) - (d / 8.0).powi(2)).exp();
        (0.04 + 2.5e-4 * d + ridge, 6e-4 * q)
    };
    let mut csv = String::from("id_a,iq_a,psi_d_wb,psi_q_wb\n");
    let axis: Vec<f64> = (-30..=30).map(|k| 5.0 * f64::from(k)).collect();
    for &q in &axis {
        for &d in &axis {
            let (pd, pq) = truth(d, q);
            csv += &format!("{d},{q},{pd:?},{pq:?}\n");
        }
    }
    let m = OwnedFluxMap::parse(&csv, Path::new("bench.csv")).unwrap();
    assert_eq!(m.regularized.len(), 1, "{:?}", m.regularized);
    let r = &m.regularized[0];
    assert_eq!(r.axis, "psi_d along id");
    assert!(r.pairs > 0 && r.pairs < 20, "{r:?}");
    assert!(r.max_change_wb > 1e-4 && r.max_change_wb < 0.006, "{r:?}");
    assert!(r.at.0.abs() <= 15.0 && r.at.1.abs() <= 5.0, "{r:?}");
    let n = axis.len();
    for (j, &q) in axis.iter().enumerate() {
        for (i, &d) in axis.iter().enumerate() {
            let k = j * n + i;
            if i + 1 < n {
                assert!(m.psi_d_wb[k + 1] > m.psi_d_wb[k], "monotone at ({d}, {q})");
            }
            if q.abs() > 10.0 {
                assert_eq!(m.psi_d_wb[k], truth(d, q).0, "untouched at ({d}, {q})");
            }
        }
    }
    // The motor reads it and says what was changed.
    let toml = "name = \"bench\"\nflux_map = \"bench.csv\"\nrs = 0.02\npoles = 10\ni_max = 145.0\nvdc = 400.0\nrpm_max = 9500.0\nc_fe = 0.0\ngamma = 1.5\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bench.csv"), &csv).unwrap();
    std::fs::write(dir.path().join("bench.toml"), toml).unwrap();
    let motor = load_motor_spec(&dir.path().join("bench.toml")).unwrap();
    assert!(
        motor
            .warnings()
            .iter()
            .any(|w| w.contains("measurement noise") && w.contains("mWb")),
        "{:?}",
        motor.warnings()
    );
    assert!(motor.optimal_current(20.0, 3000.0, 400.0).is_ok());
}

/// The reproduction of one local feature shrinking the voltage limit everywhere: a
/// 5 A grid of ±150 A, `ψd = 0.04 + 2.5e-4·d` plus a ridge `0.003·exp(−(q/5)² − (d/30)²)`,
/// `ψq = 6e-4·q`, 10 poles, 145 A, a 400 V table looked up at 250 V. With one margin over
/// the whole disc `lookup(1.0, 9500, 250)` sat 0.57 % inside the voltage limit and cost 2.7 %
/// more loss than the exact optimum; with the margin per equivalent speed the ridge costs
/// only the speeds whose flux limit passes it: within 0.1 % of the limit, 0.5 % of the loss.
#[test]
fn a_ridge_near_the_origin_costs_no_voltage_at_speeds_whose_flux_limit_is_elsewhere() {
    use lmc_core::fluxmap::solver::optimal_current;
    let flux = |d: f64, q: f64| {
        let ridge = 0.003 * (-(q / 5.0).powi(2) - (d / 30.0).powi(2)).exp();
        (0.04 + 2.5e-4 * d + ridge, 6e-4 * q)
    };
    let m = lmc_testkit::saturated::bench("ridge", flux).unwrap();
    let motor = m.motor();
    let table = lmc_io::owned::OwnedFluxTable::generate(
        motor,
        lmc_core::table::fluxmap::FluxTableLayout::DEFAULT,
    )
    .unwrap();
    let (t, speed, vdc) = (1.0, 9500.0, 250.0);
    let c = table.table().lookup(t as f32, speed as f32, vdc as f32);
    let (id, iq) = (f64::from(c.id_a), f64::from(c.iq_a));
    let omega = motor.omega(speed);
    let headroom = 1.0 - motor.voltage_sq(id, iq, omega).sqrt() / motor.vmax(vdc);
    let exact = optimal_current(motor, t, speed, vdc).unwrap();
    let loss = |id: f64, iq: f64| motor.loss(id, iq, omega).total_w;
    let excess = loss(id, iq) / loss(exact.id_a, exact.iq_a) - 1.0;
    println!(
        "lookup(1, 9500, 250) on the ridged map: {:.3} % inside the voltage limit, {:.3} % more loss than the exact optimum (header margin {:.3} %)",
        100.0 * headroom,
        100.0 * excess,
        100.0 * table.table().header().flux_margin
    );
    assert!(c.flags.contains(lmc_core::Flags::VOLTAGE_LIMITED), "{c:?}");
    assert!((-1e-4..=1e-3).contains(&headroom), "headroom {headroom:e}");
    assert!(excess <= 5e-3, "excess {excess:e}");
}

/// A noisy half map (iq ≥ 0, as FEA and many benches give it) is mirrored, then smoothed:
/// the smoothing is reported and the map stays exactly mirrored (ψd even, ψq odd, ψq = 0 on
/// iq = 0).
#[test]
fn a_noisy_half_map_is_smoothed_and_stays_mirrored() {
    let mut g = lmc_testkit::noise::gauss(17);
    let mut csv = String::from("id_a,iq_a,psi_d_wb,psi_q_wb\n");
    for q in (0..=20).map(|k| 10.0 * f64::from(k)) {
        for d in (-20..=0).map(|k| 10.0 * f64::from(k)) {
            let (pd, pq) = (0.06 + 2e-4 * d - 2e-7 * q * q, 5e-4 * q - 2e-7 * d * q);
            let noise = if q == 0.0 { 0.0 } else { 2e-4 };
            csv += &format!("{d},{q},{:?},{:?}\n", pd + noise * g(), pq + noise * g());
        }
    }
    let m = OwnedFluxMap::parse(&csv, Path::new("half.csv")).unwrap();
    assert!(m.mirrored);
    let fluxes: Vec<&str> = m.smoothed.iter().map(|s| s.flux).collect();
    assert_eq!(fluxes, ["psi_d", "psi_q"], "{:?}", m.smoothed);
    let (n_id, n_iq) = (m.id_a.len(), m.iq_a.len());
    for j in 0..n_iq {
        let jm = n_iq - 1 - j;
        assert_eq!(m.iq_a[j], -m.iq_a[jm]);
        for i in 0..n_id {
            let (k, km) = (j * n_id + i, jm * n_id + i);
            assert_eq!(m.psi_d_wb[k], m.psi_d_wb[km], "psi_d even at ({i}, {j})");
            assert_eq!(m.psi_q_wb[k], -m.psi_q_wb[km], "psi_q odd at ({i}, {j})");
        }
    }
}

/// The test kit's co-energy machine is conservative (with and without noise of 0.2 mWb);
/// the same with a cross term of ψq doubled is not, found where the cross-derivatives part
/// most and beyond noise.
#[test]
fn reciprocity_tells_a_conservative_map_from_one_that_is_not() {
    use lmc_testkit::saturated::{Grid, Saturated, sample};
    let a = Saturated::STRONG;
    let grid = Grid::half_disc(400.0, 25, 49);
    let conservative = sample(|d, q| a.flux(d, q), &grid);
    let r = lmc_io::map_findings::reciprocity(&conservative).unwrap();
    assert!(!r.beyond_noise && r.share < 0.01, "{r}");
    let mut g = lmc_testkit::noise::gauss(23);
    let mut noisy = conservative.clone();
    for v in noisy.psi_d_wb.iter_mut().chain(noisy.psi_q_wb.iter_mut()) {
        *v += 2e-4 * g();
    }
    let r = lmc_io::map_findings::reciprocity(&noisy).unwrap();
    assert!(!r.beyond_noise, "{r}");
    let extra = |d: f64, q: f64| a.kappa * a.ld / a.i0 * d * q;
    let broken = sample(|d, q| (a.flux(d, q).0, a.flux(d, q).1 - extra(d, q)), &grid);
    let r = lmc_io::map_findings::reciprocity(&broken).unwrap();
    assert!(r.beyond_noise && r.share > 0.1, "{r}");
    assert!(r.to_string().contains("not conservative") && r.to_string().contains("at (id"));
    let f = lmc_io::map_findings::MapFindings::of(&broken, 6, 400.0);
    assert!(
        f.to_string().contains("not conservative beyond its noise"),
        "{f}"
    );
}

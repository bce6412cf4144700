//! `tablegen fit`: synthetic measurements with known coefficients and noise come back
//! within tolerance; bad measurement files are errors naming the line.
use std::fmt::Write as _;

use assert_cmd::Command;
use lmc_core::{Motor, MotorParams};
use lmc_tablegen::fit::{Measurement, fit};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// Measurements of `truth` at random currents and speeds, with Gaussian-ish relative noise.
fn synthetic(truth: &Motor, n: usize, noise: f64, seed: u64) -> Vec<Measurement> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let speed_rpm = rng.random_range(200.0..11_000.0);
            let id_a = rng.random_range(-300.0..0.0);
            let iq_a = rng.random_range(0.0..300.0);
            let loss = truth.loss(id_a, iq_a, truth.omega(speed_rpm)).total_w;
            // Sum of uniforms: approximately normal, std = noise.
            let e: f64 = (0..12).map(|_| rng.random_range(-0.5..0.5)).sum::<f64>();
            Measurement {
                speed_rpm,
                id_a,
                iq_a,
                loss_w: loss * (1.0 + noise * e),
            }
        })
        .collect()
}

#[test]
fn fit_recovers_known_coefficients_from_noisy_data() {
    let truth = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    let data = synthetic(&truth, 400, 0.01, 3);
    let f = fit(&truth, &data, 1.0, 2.5).unwrap();
    let p = truth.params();
    println!(
        "fit: rs {:.4e} (true {:.4e}), c_fe {:.4e} ({:.4e}), c_str {:.4e} ({:.4e}), gamma {:.4} ({}), rms {:.2} W, R2 {:.6}",
        f.rs, p.drive.rs, f.c_fe, p.c_fe, f.c_str, p.drive.c_str, f.gamma, p.gamma, f.rms_w, f.r2
    );
    // Stated tolerance for 1 % noise on 400 points: rs and c_str within 5 %, gamma within
    // 0.03, and the loss predicted within 2 % at every point.
    assert!((f.rs / p.drive.rs - 1.0).abs() < 0.05);
    assert!((f.c_str / p.drive.c_str - 1.0).abs() < 0.05);
    assert!((f.gamma - p.gamma).abs() < 0.03);
    assert!(f.r2 > 0.99);
    let fitted = f.apply(&truth).unwrap();
    for d in &data {
        let a = truth.loss(d.id_a, d.iq_a, truth.omega(d.speed_rpm)).total_w;
        let b = fitted
            .loss(d.id_a, d.iq_a, fitted.omega(d.speed_rpm))
            .total_w;
        assert!((b / a - 1.0).abs() < 0.02, "{d:?}: {a} vs {b}");
    }
    // Without noise it is exact.
    let exact = fit(&truth, &synthetic(&truth, 50, 0.0, 4), 1.0, 2.5).unwrap();
    assert!(
        (exact.gamma - 1.6).abs() < 1e-4 && (exact.c_fe / 1.5 - 1.0).abs() < 1e-3,
        "{exact:?}"
    );
}

fn write_csv(path: &std::path::Path, rows: &[Measurement]) {
    let mut s = String::from("speed_rpm,id_a,iq_a,loss_w\n");
    for r in rows {
        let _ = writeln!(s, "{},{},{},{}", r.speed_rpm, r.id_a, r.iq_a, r.loss_w);
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn fit_cli_writes_a_motor_file_that_loads() {
    let dir = tempfile::tempdir().unwrap();
    let truth = Motor::new(MotorParams::STRONG_IRON_LOSS).unwrap();
    let data = dir.path().join("meas.csv");
    write_csv(&data, &synthetic(&truth, 200, 0.005, 9));
    let out = Command::cargo_bin("tablegen")
        .unwrap()
        .args([
            "fit",
            "--data",
            data.to_str().unwrap(),
            "--preset",
            "strong-iron",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.contains("gamma") && stdout.contains("R^2"),
        "{stdout}"
    );
    let fitted = lmc_tablegen::lmc_io::load_motor(&dir.path().join("meas-fit.toml")).unwrap();
    assert_eq!(fitted.name, "strong-iron-fit");
    assert!((fitted.motor.params().gamma - 1.6).abs() < 0.05);
}

#[test]
fn bad_measurement_files_are_errors_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let truth = Motor::paper();
    let mut rows = synthetic(&truth, 20, 0.0, 1);
    let few = dir.path().join("few.csv");
    write_csv(&few, &rows[..5]);
    rows[6].loss_w = f64::NAN;
    let nan = dir.path().join("nan.csv");
    write_csv(&nan, &rows);
    let junk = dir.path().join("junk.csv");
    std::fs::write(&junk, "speed_rpm,id_a,iq_a,loss_w\n1000,-10,20,abc\n").unwrap();
    for (file, needle) in [(&few, "at least 8"), (&nan, "line 8"), (&junk, "line 2")] {
        let out = Command::cargo_bin("tablegen")
            .unwrap()
            .args(["fit", "--data", file.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle) && err.contains(file.file_name().unwrap().to_str().unwrap()),
            "{err}"
        );
    }
    let out = Command::cargo_bin("tablegen")
        .unwrap()
        .args([
            "fit",
            "--data",
            dir.path().join("none.csv").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}

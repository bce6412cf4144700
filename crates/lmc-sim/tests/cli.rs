//! `lmc-sim` from the command line: a run writes a readable log; bad input is an error.
use assert_cmd::Command;

fn sim() -> Command {
    Command::cargo_bin("lmc-sim").unwrap()
}

#[test]
fn vdc_sag_run_prints_a_summary_and_writes_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sag.mcap");
    let o = sim()
        .args(["vdc-sag", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("energy balance error") && text.contains("real-time factor"),
        "{text}"
    );
    let bytes = std::fs::read(&out).unwrap();
    assert!(mcap::MessageStream::new(&bytes).unwrap().count() > 1000);
}

/// A flux-map motor runs every strategy side by side (the PM270L8 of `data/flux-maps`).
#[test]
fn a_flux_map_motor_runs_with_compare() {
    let pm270l8 = lmc_testkit::pm270l8::toml_path();
    let o = sim()
        .args(["vdc-sag", "--compare", "--motor", pm270l8.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    for needle in [
        "VdcSag / lmc-drive",
        "VdcSag / lmc-motor",
        "VdcSag / mtpa",
        "VdcSag / exact",
        "lmc-drive saves",
        "lmc-motor saves",
        "DC link ",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}

#[test]
fn bad_inputs_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad_motor = dir.path().join("m.toml");
    std::fs::write(&bad_motor, "name = \"x\"\nld = 1.0\n").unwrap();
    for (args, needle) in [
        (
            vec!["torque-steps", "--motor", bad_motor.to_str().unwrap()],
            "m.toml",
        ),
        (
            vec!["torque-steps", "--motor", dir.path().to_str().unwrap()],
            "cannot read",
        ),
        (vec!["drive-cycle", "--cycle", "nope"], "unknown cycle"),
        (
            vec!["drive-cycle", "--data", dir.path().to_str().unwrap()],
            "cannot read",
        ),
    ] {
        let o = sim().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert_eq!(
        sim().args(["warp"]).output().unwrap().status.code(),
        Some(2)
    );
}

#[test]
fn the_readme_synopsis_names_every_flag_of_the_help_and_no_other() {
    use lmc_testkit::cli::{long_flags, readme_block};
    let synopsis = readme_block("lmc-sim ").expect("a synopsis of lmc-sim in README.md");
    let out = Command::cargo_bin("lmc-sim")
        .unwrap()
        .arg("--help")
        .output()
        .unwrap();
    let help = long_flags(&String::from_utf8_lossy(&out.stdout));
    assert_eq!(
        long_flags(&synopsis),
        help,
        "README.md's lmc-sim synopsis against `lmc-sim --help`"
    );
}

#[test]
fn the_readme_synopsis_of_estimate_names_every_flag_of_its_help() {
    use lmc_testkit::cli::{long_flags, readme_block};
    let synopsis = readme_block("lmc-sim estimate").expect("a synopsis of lmc-sim estimate");
    let out = sim().args(["estimate", "--help"]).output().unwrap();
    assert_eq!(
        long_flags(&synopsis),
        long_flags(&String::from_utf8_lossy(&out.stdout)),
        "README.md's lmc-sim estimate synopsis against `lmc-sim estimate --help`"
    );
}

/// `lmc-sim estimate` on a dyno log written here: a motor at a steady 95 °C magnet (the
/// voltage equation of the paper's motor with an NdFeB coefficient), coolant column given;
/// the observer alone reads the temperature back, the output carries the log's columns
/// and the estimates; a missing column and a time that runs back are errors naming them.
#[test]
fn estimate_reads_a_dyno_log_and_writes_the_estimates_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    let motor = dir.path().join("ndfeb.toml");
    let text =
        std::fs::read_to_string(lmc_testkit::cli::repo_root().join("motors/paper-fcev.toml"))
            .unwrap()
            .replace(
                "name = \"paper-fcev\"",
                "name = \"ndfeb\"\npsi_m_temp_coeff = -0.0011",
            );
    std::fs::write(&motor, text).unwrap();
    let (psi_m, ld, rs) = (
        0.074 * (1.0 - 0.0011 * 75.0),
        375e-6,
        9.5e-3 * (1.0 + 0.00393 * 45.0),
    );
    let mut csv = String::from("t_s,id_a,iq_a,ud_v,uq_v,speed_rpm,coolant_c,torque_nm\n");
    for k in 0..20_000 {
        let (id, iq, rpm) = (-40.0, 120.0, 4000.0);
        let omega = rpm * std::f64::consts::PI / 30.0 * 3.0;
        let uq = rs * iq + omega * (ld * id + psi_m);
        csv += &format!(
            "{},{id},{iq},{},{uq},{rpm},65,1.0\n",
            k as f64 * 1e-3,
            rs * id
        );
    }
    let log = dir.path().join("dyno.csv");
    std::fs::write(&log, csv).unwrap();
    let o = sim()
        .args([
            "estimate",
            "--log",
            log.to_str().unwrap(),
            "--motor",
            motor.to_str().unwrap(),
            "--mode",
            "flux",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = std::fs::read_to_string(dir.path().join("dyno.estimate.csv")).unwrap();
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,id_a,iq_a,ud_v,uq_v,speed_rpm,coolant_c,torque_nm,magnet_c,winding_c,magnet_sigma_k,observed"
    );
    let last: Vec<&str> = out.lines().last().unwrap().split(',').collect();
    let magnet: f64 = last[8].parse().unwrap();
    assert!((magnet - 95.0).abs() < 1.5, "{magnet}");
    assert_eq!(out.lines().count(), 20_001);

    std::fs::write(&log, "t_s,id_a,iq_a,ud_v,speed_rpm\n0,1,1,1,1\n").unwrap();
    let o = sim()
        .args(["estimate", "--log", log.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("uq_v"));
    std::fs::write(
        &log,
        "t_s,id_a,iq_a,ud_v,uq_v,speed_rpm\n0,1,1,1,1,1\n0,1,1,1,1,1\n",
    )
    .unwrap();
    let o = sim()
        .args(["estimate", "--log", log.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("t_s"), "{o:?}");
}

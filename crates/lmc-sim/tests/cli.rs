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

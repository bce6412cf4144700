//! `tablegen` from the command line: outputs, cross-checks, exports round-tripping to the
//! numbers the core looks up, and every bad-input path.
use lmc_core::table::PerTickTable as _;
use std::path::{Path, PathBuf};
use std::process::Command as StdCommand;

use assert_cmd::Command;
use lmc_core::image::TableImage;

fn tablegen() -> Command {
    Command::cargo_bin("tablegen").unwrap()
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_ok(args: &[&str]) -> String {
    let out = tablegen().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "tablegen {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn run_err(args: &[&str]) -> (i32, String) {
    let out = tablegen().args(args).output().unwrap();
    assert!(!out.status.success(), "tablegen {args:?} should fail");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn header_of(csv: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(csv).unwrap();
    text.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect()
}

#[test]
fn default_run_writes_every_output_and_both_checks_pass() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let stdout = run_ok(&[
        "--out",
        out.to_str().unwrap(),
        "--check",
        "kkt",
        "--check",
        "scan",
        "--quiet",
    ]);
    assert!(
        stdout.contains("kkt check") && stdout.contains("scan check"),
        "{stdout}"
    );
    // kkt, scan and the per-tick check of the table written.
    assert_eq!(stdout.matches(": PASS").count(), 3, "{stdout}");
    assert!(stdout.contains("per-tick check"), "{stdout}");
    assert!(
        stdout.contains("8448 data bytes; table.bin 8540 bytes"),
        "{stdout}"
    );
    for f in [
        "table.csv",
        "crosscheck.csv",
        "table.bin",
        "table.rs",
        "table.h",
        "table.c",
        "efficiency_map.csv",
        "motor.toml",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let t = header_of(&out.join("table.csv"));
    for c in ["speed_rpm", "torque_nm", "id_a", "iq_a", "loss_w"] {
        assert!(t.contains(&c.to_string()), "table.csv lacks {c}");
    }
    let c = header_of(&out.join("crosscheck.csv"));
    for col in [
        "speed_rpm",
        "torque_nm",
        "id_a",
        "iq_a",
        "id_kkt_a",
        "iq_kkt_a",
        "id_scan_a",
    ] {
        assert!(c.contains(&col.to_string()), "crosscheck.csv lacks {col}");
    }
    let rows = std::fs::read_to_string(out.join("table.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 64 * 32);
    let e = header_of(&out.join("efficiency_map.csv"));
    assert!(e.contains(&"efficiency".to_string()));
    // The drive efficiency recomputed from the columns: shaft / (shaft + motor + inverter loss).
    let col = |name: &str| e.iter().position(|h| h == name).unwrap();
    let text = std::fs::read_to_string(out.join("efficiency_map.csv")).unwrap();
    let (mut checked, mut continuous) = (0, 0);
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        let (p, loss, inv) = (
            v[col("shaft_power_w")],
            v[col("loss_w")],
            v[col("inverter_w")],
        );
        // The continuous envelope (0 where even idling overheats: the paper motor's stray
        // loss at top speed), and `continuous` marks the rows within it.
        let s1 = v[col("s1_torque_nm")];
        assert!(s1 >= 0.0, "{line}");
        let within = v[col("feasible")] == 1.0 && s1 > 0.0 && v[col("torque_nm")] <= s1;
        assert_eq!(v[col("continuous")] == 1.0, within, "{line}");
        continuous += usize::from(within);
        if v[col("feasible")] == 1.0 && p > 0.0 {
            let want = p / (p + loss + inv);
            assert!((v[col("drive_efficiency")] - want).abs() < 1e-9, "{line}");
            assert!(inv > 0.0 && want < v[col("efficiency")], "{line}");
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
    // The paper motor holds part of its envelope continuously, not all of it.
    assert!(
        continuous > 50 && continuous < checked,
        "{continuous} of {checked}"
    );
    // No temporary files left behind.
    let names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn report_is_one_self_contained_page_holding_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let args = [
        "--out",
        out.to_str().unwrap(),
        "--check",
        "kkt",
        "--check",
        "scan",
    ];
    run_ok(&[&args[..], &["--report", "--quiet"]].concat());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>"))
        .expect("report.html is well-formed");
    // The terminal's verdicts and the envelope table are in the page.
    let checks = html
        .split("<h2>Checks</h2>")
        .nth(1)
        .expect("a checks section");
    assert!(
        checks.contains("KKT certificate")
            && checks.contains("per tick (verdict on the limits only)")
    );
    assert!(
        checks.contains("<td>PASS</td>")
            && !checks.split("</table>").next().unwrap().contains("FAIL")
    );
    assert!(
        checks.contains("excess loss median"),
        "the per-tick numbers"
    );
    let envelope = html
        .split("<h2>Envelope</h2>")
        .nth(1)
        .expect("an envelope table");
    assert!(envelope.contains("<td>mtpa-circle</td>"));
    // The loss split at the corner and top speed, one row each.
    let split = html
        .split("<h2>Loss split</h2>")
        .nth(1)
        .expect("a loss split");
    let split = split.split("</table>").next().unwrap();
    assert!(split.contains("<td>corner</td>") && split.contains("<td>top speed</td>"));
    assert!(split.contains("<th>stray (W)</th>") && split.contains("<th>inverter (W)</th>"));
    assert!(html.contains("negative: LMC saves"));
    // The saving of each objective against MTPA, split into motor and inverter.
    let saving = html
        .split("Saving against MTPA by objective")
        .nth(1)
        .expect("saving table");
    assert!(saving.contains("<td>motor</td>") && saving.contains("<td>drive</td>"));
    let svgs: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("svg"))
        .collect();
    assert_eq!(
        svgs.len(),
        12,
        "envelope, ratings, id, iq, efficiency, LMC-MTPA, psi_d, psi_q, L_dd, L_qq, KKT, scan"
    );
    for svg in &svgs {
        // Each plot draws something beyond its axes: dozens of elements at least.
        assert!(svg.descendants().count() > 40, "an empty plot");
    }
    let captions: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("figcaption"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    for want in [
        "Envelope",
        "d current",
        "q current",
        "Efficiency",
        "MTPA",
        "d-axis flux",
        "q-axis flux",
        "incremental inductance d",
        "incremental inductance q",
        "KKT",
        "Scan",
    ] {
        assert!(
            captions.iter().any(|c| c.contains(want)),
            "{want} missing: {captions:?}"
        );
    }
    // Self-contained: no script, no external resource.
    assert!(!html.contains("<script"));
    for attr in ["src=", "href="] {
        assert!(!html.contains(attr), "{attr} in report.html");
    }
    assert!(
        html.contains(">psi_m<") && html.contains(">i_max<"),
        "parameter table"
    );
    // Without --report there is no report.
    let plain = dir.path().join("p");
    run_ok(&[
        "--out",
        plain.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert!(!plain.join("report.html").exists());
}

#[test]
fn a_flux_map_motor_gets_its_table_checked_by_the_dense_scan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pm");
    let toml = lmc_testkit::pm270l8::toml_path();
    let stdout = run_ok(&[
        "--motor",
        toml.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        stdout.contains("scan check") && stdout.contains(": PASS"),
        "{stdout}"
    );
    assert!(
        stdout.contains("kkt check: not for flux-map motors"),
        "{stdout}"
    );
    for f in [
        "table.csv",
        "crosscheck.csv",
        "efficiency_map.csv",
        "flux_map.csv",
        "motor.toml",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // table.bin: format version 2, kind flux map; it parses, makes the same lookups as the
    // in-process table, and any flipped bit is refused.
    let bin = std::fs::read(out.join("table.bin")).unwrap();
    assert_eq!(
        lmc_core::image::version_and_kind(&bin),
        Ok((2, lmc_core::image::Kind::FluxMap))
    );
    let img = lmc_core::image::FluxImage::parse(&bin).unwrap();
    let mut bufs = img.header.layout.lengths().map(|n| vec![0.0f32; n]);
    img.copy_into(bufs.each_mut().map(|v| v.as_mut_slice()))
        .unwrap();
    let from_file =
        lmc_core::table::fluxmap::FluxTable::new(img.header, bufs.each_ref().map(|v| v.as_slice()))
            .unwrap();
    let spec = lmc_tablegen::lmc_io::load_motor_spec(&toml).unwrap();
    let fresh = lmc_tablegen::lmc_io::owned::OwnedAnyTable::generate(&spec, None, None).unwrap();
    for (t, n, v) in [
        (100.0f32, 2000.0f32, 400.0f32),
        (60.0, 7000.0, 300.0),
        (-40.0, 11000.0, 250.0),
        (f32::NAN, 1.0, 400.0),
    ] {
        assert_eq!(from_file.lookup(t, n, v), fresh.lookup(t, n, v));
    }
    // The default layout's 61 × 61 flux grid: 47.8 KiB.
    assert!(img.header.layout.data_bytes() <= 48 * 1024);
    let mut bad = bin.clone();
    bad[200] ^= 0x10;
    assert!(lmc_core::image::FluxImage::parse(&bad).is_err());
    assert!(
        lmc_core::image::TableImage::parse(&bin).is_err(),
        "a constant-table reader refuses a flux-map image"
    );
    // table.h compiles as C.
    let c_src = dir.path().join("flux.c");
    std::fs::write(&c_src, format!("#include \"{}\"\nint main(void) {{ return (int)(lmc_flux_psi[0] * 0.0f) + LMC_FLUX_N_SPEED - LMC_FLUX_N_SPEED; }}\n", out.join("table.h").display())).unwrap();
    let exe = dir.path().join("flux");
    let cc = StdCommand::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(&c_src)
        .status()
        .unwrap();
    assert!(cc.success(), "the flux-map C header does not compile");
    // The same columns as a constant-parameter motor's table.
    let paper = dir.path().join("paper");
    run_ok(&[
        "--out",
        paper.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert_eq!(
        header_of(&out.join("table.csv")),
        header_of(&paper.join("table.csv"))
    );
    assert!(header_of(&out.join("crosscheck.csv")).contains(&"scan_verdict".to_string()));
    // The written motor file reads back (and makes the same table).
    let again = dir.path().join("again");
    run_ok(&[
        "--motor",
        out.join("motor.toml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert_eq!(
        std::fs::read(out.join("table.csv")).unwrap(),
        std::fs::read(again.join("table.csv")).unwrap()
    );
    // Torque at every node equals its command (the table is exact on the map).
    let text = std::fs::read_to_string(out.join("table.csv")).unwrap();
    let h = header_of(&out.join("table.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let peak: f64 = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .nth(col("torque_nm"))
                .unwrap()
                .parse::<f64>()
                .unwrap()
        })
        .fold(0.0, f64::max);
    assert!(peak > 250.0, "PM270L8 peak torque {peak}");
}

#[test]
fn a_bad_flux_map_is_refused_naming_the_file_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let src = lmc_testkit::pm270l8::dir();
    let csv = std::fs::read_to_string(src.join("pm270l8.csv")).unwrap();
    std::fs::write(
        dir.path().join("pm270l8.csv"),
        csv.replace("-160,0,-0.098935", "-160,0,inf"),
    )
    .unwrap();
    std::fs::copy(src.join("pm270l8.toml"), dir.path().join("m.toml")).unwrap();
    let out = dir.path().join("out");
    let (code, err) = run_err(&[
        "--motor",
        dir.path().join("m.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("pm270l8.csv") && err.contains("row 3") && err.contains("psi_d_wb"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn motor_file_reproduces_the_preset_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let toml = repo().join("motors/paper-fcev.toml");
    run_ok(&["--out", a.to_str().unwrap(), "--check", "none", "--quiet"]);
    run_ok(&[
        "--motor",
        toml.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert_eq!(
        std::fs::read(a.join("table.bin")).unwrap(),
        std::fs::read(b.join("table.bin")).unwrap()
    );
    // And the motor.toml written beside the table reads back to the same table.
    let c = dir.path().join("c");
    run_ok(&[
        "--motor",
        a.join("motor.toml").to_str().unwrap(),
        "--out",
        c.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert_eq!(
        std::fs::read(a.join("table.bin")).unwrap(),
        std::fs::read(c.join("table.bin")).unwrap()
    );
}

/// The binary, Rust and C exports hold bit-for-bit the numbers the core looks up.
#[test]
fn exports_round_trip_to_the_core_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    run_ok(&[
        "--out",
        out.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
        "--n-speed",
        "20",
        "--n-torque",
        "9",
    ]);
    // Reference: the core fills the same table itself.
    let motor = lmc_core::Motor::paper();
    let layout = lmc_core::TableLayout {
        n_speed: 20,
        n_torque: 9,
    };
    let mut tmax = vec![0.0f32; 20];
    let mut id = vec![0.0f32; 180];
    lmc_core::table::fill(&motor, layout, &mut tmax, &mut id).unwrap();
    let reference: Vec<u32> = tmax.iter().chain(&id).map(|v| v.to_bits()).collect();

    let bytes = std::fs::read(out.join("table.bin")).unwrap();
    let img = TableImage::parse(&bytes).unwrap();
    let (mut t2, mut i2) = (vec![0.0f32; 20], vec![0.0f32; 180]);
    img.copy_into(&mut t2, &mut i2).unwrap();
    let bin: Vec<u32> = t2.iter().chain(&i2).map(|v| v.to_bits()).collect();
    assert_eq!(bin, reference, "table.bin");
    assert_eq!(img.header, lmc_core::TableHeader::for_motor(&motor, layout));

    // Rust: parse the float literals of the two arrays.
    let rs = std::fs::read_to_string(out.join("table.rs")).unwrap();
    let array = |name: &str| -> Vec<u32> {
        let start = rs.find(&format!("{name}: [f32;")).unwrap();
        let body = &rs[start..];
        let body = &body[body.find("= [").unwrap() + 3..body.find("];").unwrap()];
        body.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f32>().unwrap().to_bits())
            .collect()
    };
    let mut rust_vals = array("TABLE_TMAX_NM");
    rust_vals.extend(array("TABLE_ID_A"));
    assert_eq!(rust_vals, reference, "table.rs");

    // C: compile a program that prints every float's bits.
    let c_src = dir.path().join("dump.c");
    std::fs::write(
        &c_src,
        format!(
            "#include <stdio.h>\n#include <string.h>\n#include <stdint.h>\n#include \"{}\"\n\
             static void p(float f) {{ uint32_t u; memcpy(&u, &f, 4); printf(\"%u\\n\", u); }}\n\
             int main(void) {{\n  for (int i = 0; i < LMC_N_SPEED; i++) {{ p(lmc_tmax_nm[i]); }}\n\
             for (int i = 0; i < LMC_N_SPEED * LMC_N_TORQUE; i++) {{ p(lmc_id_a[i]); }}\n  p(LMC_LQ_H);\n  return 0;\n}}\n",
            out.join("table.h").display()
        ),
    )
    .unwrap();
    let exe = dir.path().join("dump");
    let cc = StdCommand::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(&c_src)
        .status()
        .unwrap();
    assert!(cc.success(), "the C header does not compile");
    let printed = StdCommand::new(&exe).output().unwrap();
    let mut c_vals: Vec<u32> = String::from_utf8(printed.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    let lq = c_vals.pop().unwrap();
    assert_eq!(lq, (835e-6f64 as f32).to_bits());
    assert_eq!(c_vals, reference, "table.h");
}

#[test]
fn a_motor_run_beyond_its_top_speed_is_refused_naming_the_top_speed() {
    // ψm − Ld·Imax = 0.074 − 100e-6·400 = 0.034 Wb: the back-EMF at id = −Imax reaches
    // Vmax = 240/√3 V at ω = Vmax/0.034 rad/s, i.e. 12 972 rpm with 6 poles.
    let top_rpm = 240.0 / 3f64.sqrt() / 0.034 / (std::f64::consts::PI / 30.0 * 3.0);
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(repo().join("motors/paper-fcev.toml")).unwrap();
    let file = dir.path().join("fast.toml");
    let text = good
        .replace("ld = 375e-6", "ld = 100e-6")
        .replace("rpm_max = 11000.0", "rpm_max = 20000.0");
    assert_ne!(text, good.replace("ld = 375e-6", "ld = 100e-6"));
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let (code, err) = run_err(&[
        "--motor",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("top speed") && err.contains(&format!("{top_rpm:.1}")),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn bad_motor_files_name_the_key_and_file_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(repo().join("motors/paper-fcev.toml")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("missing", good.replace("lq = 835e-6", ""), "`lq`"),
        ("unknown", format!("{good}\nfoo = 1.0\n"), "`foo`"),
        (
            "negative",
            good.replace("ld = 375e-6", "ld = -375e-6"),
            "`ld`",
        ),
        (
            "reverse",
            good.replace("ld = 375e-6", "ld = 900e-6"),
            "`ld`",
        ),
        (
            "zero-poles",
            good.replace("poles = 6", "poles = 0"),
            "`poles`",
        ),
        (
            "wrong-type",
            good.replace("vdc = 240.0", "vdc = \"high\""),
            "vdc",
        ),
        (
            "syntax",
            good.replace("rs = 9.5e-3", "rs = = 9.5e-3"),
            "paper",
        ),
    ];
    for (name, text, needle) in cases {
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join(format!("out-{name}"));
        let (code, err) = run_err(&[
            "--motor",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains(needle) || name == "syntax", "{name}: {err}");
        assert!(
            err.contains(&format!("{name}.toml")),
            "{name}: error does not name the file: {err}"
        );
        assert!(!out.exists(), "{name}: output written despite the error");
    }
    let (code, err) = run_err(&[
        "--motor",
        dir.path().join("nope.toml").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("nope.toml") && err.contains("cannot read"),
        "{err}"
    );
    // An unreadable "file" (a directory).
    let (code, err) = run_err(&["--motor", dir.path().to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read"), "{err}");
    let (code, err) = run_err(&["--preset", "warp-drive", "--quiet"]);
    assert_eq!(code, 1);
    assert!(err.contains("warp-drive"), "{err}");
    let (code, _) = run_err(&[
        "--n-speed",
        "1",
        "--quiet",
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    let (code, _) = run_err(&["--check", "sometimes"]);
    assert_eq!(code, 2, "clap usage errors exit 2");
}

#[test]
fn a_failed_write_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    // A directory where table.csv should go makes its rename fail.
    std::fs::create_dir_all(out.join("table.csv")).unwrap();
    let (code, err) = run_err(&[
        "--out",
        out.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
        "--n-speed",
        "8",
        "--n-torque",
        "4",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("table.csv") && err.contains("cannot write"),
        "{err}"
    );
    let names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "temporary file left behind: {names:?}"
    );
    // An output folder that cannot be created.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"x").unwrap();
    let (code, err) = run_err(&[
        "--out",
        blocker.join("sub").to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot write"), "{err}");
}

/// `--report` for a flux-map motor: the same page through the same pipeline, with the map's
/// flux linkages and incremental inductances and the dense scan's margins (no KKT figure:
/// the certificate does not hold on a map).
#[test]
fn report_of_a_flux_map_motor_holds_the_map_and_the_scan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let toml = lmc_testkit::pm270l8::toml_path();
    run_ok(&[
        "--motor",
        toml.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--n-speed",
        "16",
        "--n-torque",
        "8",
        "--map-n-speed",
        "12",
        "--map-n-torque",
        "10",
        "--report",
        "--quiet",
    ]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>"))
        .expect("report.html is well-formed");
    let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
    assert_eq!(
        svgs, 11,
        "envelope, ratings, id, iq, efficiency, LMC-MTPA, 4 machine maps, scan"
    );
    let captions: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("figcaption"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    assert!(captions.iter().any(|c| c.contains("Scan")), "{captions:?}");
    assert!(!captions.iter().any(|c| c.contains("KKT")), "{captions:?}");
    assert!(
        captions
            .iter()
            .any(|c| c.contains("incremental inductance d"))
    );
    assert!(
        html.contains(">loss_ref_rpm<") && html.contains(">i_max<"),
        "parameter table"
    );
    // The per-tick table honours --n-speed/--n-torque for a flux map too.
    let bin = std::fs::read(out.join("table.bin")).unwrap();
    let img = lmc_core::image::FluxImage::parse(&bin).unwrap();
    assert_eq!(
        (img.header.layout.n_speed, img.header.layout.n_torque),
        (16, 8)
    );
}

#[test]
fn the_readme_synopsis_names_every_flag_of_the_help_and_no_other() {
    let help = |args: &[&str]| {
        let out = tablegen().args(args).output().unwrap();
        lmc_testkit::cli::long_flags(&String::from_utf8_lossy(&out.stdout))
    };
    let mut flags = help(&["--help"]);
    flags.extend(help(&["fit", "--help"]));
    flags.extend(help(&["synth", "--help"]));
    assert_eq!(
        lmc_testkit::cli::long_flags(
            &lmc_testkit::cli::readme_block("tablegen [")
                .expect("a synopsis of tablegen in README.md")
        ),
        flags,
        "README.md's tablegen synopsis against the --help of tablegen, its fit and its synth"
    );
}

/// `tablegen synth` writes the test kit's analytic machine: the motor it writes reads back, its
/// interpolant is the analytic flux off the nodes too (within the cubic interpolant's error),
/// its torque is the co-energy's, and a grid it cannot make is an error naming `--n`.
#[test]
fn synth_writes_the_analytic_saturated_machine_as_a_flux_map_motor() {
    use lmc_core::MachineModel as _;
    use lmc_testkit::saturated::Saturated;
    let dir = tempfile::tempdir().unwrap();
    for (strong, truth, name) in [
        (false, Saturated::MILD, "synthetic-saturated"),
        (true, Saturated::STRONG, "synthetic-strong"),
    ] {
        let out = dir.path().join(name);
        let mut args = vec!["synth", "--out", out.to_str().unwrap(), "--n", "41"];
        if strong {
            args.push("--strong");
        }
        run_ok(&args);
        let m = lmc_io::load_motor_spec(&out.join("synthetic.toml")).unwrap();
        assert_eq!(m.name(), name);
        let (mut worst_psi, mut worst_t) = (0.0f64, 0.0f64);
        for k in 0..200 {
            let (id, iq) = (
                -390.0 * (k as f64 * 0.37).fract(),
                780.0 * (k as f64 * 0.61).fract() - 390.0,
            );
            let (d, q) = m.flux_wb(id, iq);
            let (td, tq) = truth.flux(id, iq);
            worst_psi = worst_psi.max((d - td).abs().max((q - tq).abs()));
            worst_t = worst_t.max((m.torque_nm(id, iq) - truth.torque_nm(6, id, iq)).abs());
        }
        assert!(
            worst_psi < 2e-4,
            "{name}: flux off the analytic truth by {worst_psi} Wb"
        );
        assert!(
            worst_t < 0.2,
            "{name}: torque off the co-energy's by {worst_t} N·m"
        );
    }
    let (code, err) = run_err(&["synth", "--out", dir.path().to_str().unwrap(), "--n", "3"]);
    assert_eq!(code, 1);
    assert!(err.contains("--n 3"), "{err}");
}

/// The usage in a table set's `table.h` compiles as C against the C library's `lmc.h` (it
/// passed the image where `lmc_table_from_set` takes a set handle, and `sizeof work` in bytes
/// where it takes floats).
#[test]
fn the_usage_in_a_set_table_h_compiles_as_c() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("set");
    let stdout = run_ok(&[
        "--out",
        out.to_str().unwrap(),
        "--check",
        "none",
        "--magnet-temps",
        "-40,20,150",
        "--quiet",
    ]);
    // The summary gives one table.bin size, the file's (it printed a slice's beside it).
    let bin = std::fs::metadata(out.join("table.bin")).unwrap().len();
    let sizes = stdout
        .match_indices("table.bin ")
        .filter(|(i, _)| stdout[i + 10..].starts_with(|c: char| c.is_ascii_digit()));
    assert_eq!(sizes.count(), 1, "{stdout}");
    assert!(
        stdout.contains(&format!("table.bin {bin} bytes")),
        "{stdout}"
    );
    let header = std::fs::read_to_string(out.join("table.h")).unwrap();
    let usage: String = header
        .split(" * Usage")
        .nth(1)
        .and_then(|u| u.split(" * End of usage").next())
        .expect("a usage block in table.h")
        .lines()
        .skip(2) // the rest of the Usage line and its explanation
        .map(|l| l.trim_start_matches(" *").to_string() + "\n")
        .collect();
    assert!(usage.contains("lmc_set_from_image") && usage.contains("lmc_table_from_set"));
    let c_src = dir.path().join("usage.c");
    let include = repo().join("crates/lmc-c/include");
    std::fs::write(
        &c_src,
        format!(
            "#include \"lmc.h\"\n#include \"{}\"\nconst uint8_t lmc_table_image[LMC_TABLE_IMAGE_BYTES] = {{0}};\nconst lmc_table *make(float magnet_temp_c) {{\n{usage}    return table;\n}}\n",
            out.join("table.h").display()
        ),
    )
    .unwrap();
    let cc = StdCommand::new("cc")
        .args(["-std=c11", "-Wall", "-Werror", "-fsyntax-only", "-I"])
        .arg(&include)
        .arg(&c_src)
        .output()
        .unwrap();
    assert!(
        cc.status.success(),
        "table.h's usage does not compile:\n{usage}\n{}",
        String::from_utf8_lossy(&cc.stderr)
    );
}

/// `--magnet-temps` is checked before any work (it was refused only after every check had run,
/// as "temperature 1"), and a set whose slices cannot differ is warned about.
#[test]
fn magnet_temps_are_checked_before_any_work_and_pointless_sets_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let start = std::time::Instant::now();
    let (code, err) = run_err(&["--out", out.to_str().unwrap(), "--magnet-temps", "150,20"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--magnet-temps 150,20") && err.contains("20 °C does not follow 150 °C"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
    assert!(
        start.elapsed().as_secs_f64() < 5.0,
        "refused before the table was made"
    );
    let (_, err) = run_err(&["--out", out.to_str().unwrap(), "--magnet-temps", "20"]);
    assert!(err.contains("2 ..= 16 temperatures"), "{err}");
    // The paper motor has no psi_m_temp_coeff: every slice is the same table.
    let o = tablegen()
        .args([
            "--out",
            out.to_str().unwrap(),
            "--check",
            "none",
            "--magnet-temps",
            "-40,20,150",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("does not depend on the magnet temperature"),
        "{err}"
    );
}

/// The paper motor's loss coefficients copied to an 8-pole 12 000 rpm motor: the summary
/// prints the loss split and stderr says which term is absurd, by which rule, and what to do.
#[test]
fn copied_loss_coefficients_are_warned_about_with_the_split() {
    let dir = tempfile::tempdir().unwrap();
    let motor = dir.path().join("copied.toml");
    std::fs::write(
        &motor,
        "name = \"copied\"\nld = 0.18e-3\nlq = 0.45e-3\npsi_m = 0.06\nrs = 0.012\npoles = 8\ni_max = 600.0\nvdc = 400.0\nrpm_max = 12000.0\nc_fe = 2.1e-2\nc_str = 3.0e-8\ngamma = 1.5\n",
    )
    .unwrap();
    let out = tablegen()
        .args(["--motor", motor.to_str().unwrap(), "--out"])
        .arg(dir.path().join("t"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(out.status.success());
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        stdout.contains("loss split") && stdout.contains("top speed"),
        "{stdout}"
    );
    assert!(
        stderr.contains("warning: stray loss")
            && stderr.contains("c_str")
            && stderr.contains("tablegen fit"),
        "{stderr}"
    );
    // The paper's own motor: the split, no warning.
    let paper = tablegen()
        .args(["--out"])
        .arg(dir.path().join("p"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&paper.stdout).contains("loss split"));
    assert!(!String::from_utf8_lossy(&paper.stderr).contains("warning"));
}

/// A measured map with white noise on ψd (σ = 0.2 mWb) and both halves measured: before the
/// table, tablegen prints what it found — the noise level (estimated within 25 %), that ψd
/// was smoothed and ψq not, that the map is monotone as read, how much the halves differ and
/// how much of the current half disc was measured (an `extrapolated` column) — and still
/// makes the table, with both halves (`table.bin`, `table.h`, `table.rs`).
#[test]
fn a_measured_map_gets_its_findings_printed_before_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let sigma = 2e-4;
    let mut gauss = lmc_testkit::noise::gauss(11);
    // Nodes with |iq| > 120 A marked as extended from the measured hull (a resampled cloud).
    let mut csv = String::from("id_a,iq_a,psi_d_wb,psi_q_wb,extrapolated\n");
    let (mut in_disc, mut outside) = (0, 0);
    for q in (-30..=30).map(|k| 5.0 * f64::from(k)) {
        for d in (-30..=30).map(|k| 5.0 * f64::from(k)) {
            let pd = 0.04 + 2.5e-4 * d + sigma * gauss();
            let extrapolated = q.abs() > 120.0;
            if d <= 0.0 && d.hypot(q) <= 145.0 {
                in_disc += 1;
                outside += usize::from(extrapolated);
            }
            let e = u8::from(extrapolated);
            csv += &format!("{d},{q},{pd:?},{:?},{e}\n", 6e-4 * q);
        }
    }
    std::fs::write(dir.path().join("bench.csv"), csv).unwrap();
    let toml = "name = \"bench\"\nflux_map = \"bench.csv\"\nrs = 0.02\npoles = 10\ni_max = 145.0\nvdc = 400.0\nrpm_max = 9000.0\nc_fe = 0.0\ngamma = 1.5\n";
    std::fs::write(dir.path().join("bench.toml"), toml).unwrap();
    let motor = dir.path().join("bench.toml");
    let out = dir.path().join("t");
    let stdout = run_ok(&[
        "--motor",
        motor.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--check",
        "none",
        "--quiet",
    ]);
    let first = stdout.lines().next().unwrap();
    assert!(first.starts_with("flux map 61 x 61 nodes"), "{first}");
    let noise: f64 = first
        .split("psi_d ")
        .nth(1)
        .and_then(|r| r.split(" mWb").next())
        .and_then(|v| v.parse().ok())
        .expect("a noise figure");
    assert!((noise / 0.2 - 1.0).abs() < 0.25, "{first}");
    assert!(
        first.contains("monotone as read") && first.contains("measured halves differ"),
        "{first}"
    );
    assert!(
        first.contains("psi_d has measurement noise") && !first.contains("psi_q has"),
        "{first}"
    );
    let coverage = format!(
        "hull coverage: {:.1} % of the {in_disc} nodes in the current half disc measured",
        100.0 * (1.0 - outside as f64 / in_disc as f64)
    );
    assert!(first.contains(&coverage), "{first}\n{coverage}");
    // The halves differ (independent noise): the table has both, in every firmware file.
    let image = std::fs::read(out.join("table.bin")).unwrap();
    let img = lmc_core::image::FluxImage::parse(&image).unwrap();
    assert!(img.has_lower_half());
    let header = std::fs::read_to_string(out.join("table.h")).unwrap();
    assert!(header.contains("#define LMC_FLUX_N_ARRAYS 18"));
    assert!(header.contains("static const float lmc_flux_lower_psi["));
    let rust = std::fs::read_to_string(out.join("table.rs")).unwrap();
    assert!(rust.contains("pub static FLUX_LOWER_ARRAYS") && rust.contains("with_lower_half"));
}

/// A measured map with a ridge of ψd along iq = 0 that breaks monotonicity by noise: tablegen
/// reads it, warns what the fit changed, and `report.html` shows where, one square per moved
/// node; the same for where the map is not conservative.
#[test]
fn the_report_shows_where_a_measured_map_was_made_monotone() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("id_a,iq_a,psi_d_wb,psi_q_wb\n");
    for q in (-30..=30).map(|k| 5.0 * f64::from(k)) {
        for d in (-30..=30).map(|k| 5.0 * f64::from(k)) {
            let ridge = 0.006 * (-(q / 5.0f64).powi(2) - (d / 8.0f64).powi(2)).exp();
            csv += &format!("{d},{q},{:?},{:?}\n", 0.04 + 2.5e-4 * d + ridge, 6e-4 * q);
        }
    }
    std::fs::write(dir.path().join("bench.csv"), csv).unwrap();
    let toml = "name = \"bench\"\nflux_map = \"bench.csv\"\nrs = 0.02\npoles = 10\ni_max = 145.0\nvdc = 400.0\nrpm_max = 9000.0\nc_fe = 0.0\ngamma = 1.5\n";
    std::fs::write(dir.path().join("bench.toml"), toml).unwrap();
    let out = dir.path().join("t");
    let o = tablegen()
        .args(["--motor"])
        .arg(dir.path().join("bench.toml"))
        .arg("--out")
        .arg(&out)
        .args(["--check", "none", "--report", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("measurement noise"), "{stderr}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>")).unwrap();
    let figure = doc
        .descendants()
        .filter(|n| n.has_tag_name("figure"))
        .find(|f| {
            f.descendants().any(|n| {
                n.has_tag_name("figcaption")
                    && n.text().is_some_and(|t| t.contains("made monotone"))
            })
        })
        .expect("a figure of where the map was made monotone");
    assert!(figure.descendants().any(|n| n.has_tag_name("svg")));
    // The ridge varies along iq with nothing in ψq to match it: the map is not conservative,
    // warned about and drawn where.
    assert!(
        stderr.contains("not conservative beyond its noise"),
        "{stderr}"
    );
    let curl = doc
        .descendants()
        .filter(|n| n.has_tag_name("figure"))
        .find(|f| {
            f.descendants().any(|n| {
                n.has_tag_name("figcaption")
                    && n.text().is_some_and(|t| t.contains("not conservative"))
            })
        })
        .expect("a figure of where the map is not conservative");
    assert!(curl.descendants().any(|n| n.has_tag_name("svg")));
}

//! The `[inverter]` table of a motor file, either kind: defaults sized to the motor, values
//! read and written back, bad values errors naming the key.
use lmc_core::MachineModel;
use lmc_core::inverter::InverterModel;
use lmc_io::{AnyMotor, parse_motor_spec, preset};

fn paper_text() -> String {
    preset("paper").unwrap().to_toml()
}

fn pm270l8_text() -> String {
    std::fs::read_to_string(lmc_testkit::pm270l8::toml_path()).unwrap()
}

fn parse(text: &str) -> Result<AnyMotor, String> {
    let at = lmc_testkit::pm270l8::dir().join("m.toml");
    parse_motor_spec(text, &at).map_err(|e| e.to_string())
}

#[test]
fn defaults_are_the_old_simulator_constants_at_the_motors_own_rating() {
    for text in [paper_text(), pm270l8_text()] {
        let m = parse(&text).unwrap();
        let d = m.drive();
        let inv = d.inverter;
        assert_eq!(
            (inv.vce0_v, inv.r_on_ohm, inv.e_sw_j, inv.f_sw_hz),
            (1.5, 0.0, 4e-3, 8e3)
        );
        assert_eq!((inv.e_sw_ref_a, inv.e_sw_ref_v), (d.i_max, d.vdc));
        assert_eq!(inv.model, InverterModel::Averaged);
    }
}

#[test]
fn given_values_are_read_and_written_back_for_both_kinds() {
    let table = "\n[inverter]\nvce0_v = 0.0\nr_on_ohm = 1.2e-3\ne_sw_j = 6e-3\ne_sw_ref_a = 300\ne_sw_ref_v = 350.0\nf_sw_hz = 10000.0\nmodel = \"paper\"\n";
    for text in [paper_text(), pm270l8_text()] {
        let m = parse(&(text + table)).unwrap();
        let inv = m.drive().inverter;
        assert_eq!(
            (
                inv.vce0_v,
                inv.r_on_ohm,
                inv.e_sw_j,
                inv.e_sw_ref_a,
                inv.e_sw_ref_v,
                inv.f_sw_hz
            ),
            (0.0, 1.2e-3, 6e-3, 300.0, 350.0, 1e4)
        );
        assert_eq!(inv.model, InverterModel::Paper);
        let again = parse(
            &m.to_toml("flux_map.csv")
                .replace("flux_map.csv", "pm270l8.csv"),
        )
        .unwrap();
        assert_eq!(again.drive().inverter, inv);
    }
}

#[test]
fn bad_inverter_values_are_errors_naming_the_key() {
    for (entry, needle) in [
        ("vce0_v = -0.1", "vce0_v"),
        ("r_on_ohm = nan", "r_on_ohm"),
        ("e_sw_j = inf", "e_sw_j"),
        ("f_sw_hz = 0.0", "f_sw_hz"),
        ("e_sw_ref_a = -5.0", "e_sw_ref_a"),
        ("e_sw_ref_v = \"high\"", "e_sw_ref_v"),
        ("vce_on = 1.5", "unknown key `vce_on`"),
        ("model = \"ideal\"", "inverter model"),
    ] {
        for text in [paper_text(), pm270l8_text()] {
            let e = parse(&format!("{text}\n[inverter]\n{entry}\n")).unwrap_err();
            assert!(e.contains(needle), "{entry}: {e}");
        }
    }
}

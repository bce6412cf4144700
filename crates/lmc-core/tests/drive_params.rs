//! The drive keys are one table: both kinds' parameter tables defer to [`DriveParam`] for every
//! shared key (same name, unit, doc, rule and default), and the rules the issue asked to pick
//! (`gamma`, `c_str`) are the same for both kinds.
use lmc_core::drive::DriveParam;
use lmc_core::fluxmap::params::FluxMapParam;
use lmc_core::temperature::drive_at_winding;
use lmc_core::{AtTemperature as _, Motor, MotorParams};
use lmc_core::{DriveParams, Param, Temperatures};

#[test]
fn every_drive_key_is_a_key_of_both_kinds_with_the_same_table_row() {
    for &d in DriveParam::ALL {
        let c: Param = d.name().parse().expect("constant kind has the key");
        let f: FluxMapParam = d.name().parse().expect("flux-map kind has the key");
        assert_eq!(c.drive(), Some(d));
        assert_eq!(f.drive(), Some(d));
        assert_eq!(FluxMapParam::of_drive(d), f);
        assert_eq!(
            (c.unit(), c.doc(), c.rule(), c.default()),
            (d.unit(), d.doc(), d.rule(), d.default())
        );
        assert_eq!(
            (f.unit(), f.doc(), f.rule(), f.default()),
            (d.unit(), d.doc(), d.rule(), d.default())
        );
    }
    // And no kind key claims to be a drive key under another name.
    for &c in Param::ALL {
        assert_eq!(c.drive().map(|d| d.name()).unwrap_or(c.name()), c.name());
    }
    for &f in FluxMapParam::ALL {
        assert_eq!(f.drive().map(|d| d.name()).unwrap_or(f.name()), f.name());
    }
}

#[test]
fn gamma_and_c_str_follow_one_rule_for_both_kinds() {
    assert_eq!(Param::Gamma.rule(), FluxMapParam::Gamma.rule());
    assert!(!FluxMapParam::Gamma.rule().admits(9.0));
    assert!(FluxMapParam::Gamma.rule().admits(1.5));
    assert_eq!(Param::CStr.default(), Some(0.0));
    assert_eq!(FluxMapParam::CStr.default(), Some(0.0));
}

#[test]
fn get_and_set_round_trip_every_drive_key() {
    let mut d = DriveParams::PAPER;
    for (k, &p) in DriveParam::ALL.iter().enumerate() {
        let v = if p == DriveParam::Poles {
            8.0
        } else {
            0.125 + k as f64
        };
        assert!(d.set(p, v));
        assert_eq!(d.get(p), v, "{p}");
    }
    assert!(
        !d.set(DriveParam::Poles, 7.5),
        "a fractional pole count is refused"
    );
    assert_eq!(d.poles, 8);
}

#[test]
fn the_winding_rule_is_rs_linear_in_temperature_and_refuses_the_unphysical() {
    let d = DriveParams::PAPER;
    let hot = drive_at_winding(&d, d.temp_ref_c + 100.0).unwrap();
    let want = d.rs * (1.0 + d.rs_temp_coeff * 100.0);
    assert!(
        (hot.rs - want).abs() <= 1e-15 * want,
        "{} vs {want}",
        hot.rs
    );
    assert_eq!(DriveParams { rs: d.rs, ..hot }, d, "nothing but rs changes");
    assert!(drive_at_winding(&d, f64::NAN).is_err());
    assert!(drive_at_winding(&d, 400.0).is_err());
    // The constant kind's AtTemperature uses the same rule.
    let m = Motor::new(MotorParams::PAPER).unwrap();
    let at = m
        .at_temperature(Temperatures {
            magnet_c: 20.0,
            winding_c: 120.0,
        })
        .unwrap();
    assert_eq!(at.params().drive, hot);
}

#[test]
fn a_misspelt_key_gets_the_nearest_name_and_a_far_one_none() {
    use lmc_core::vocabulary::did_you_mean;
    assert_eq!(did_you_mean("psim", Param::NAMES), Some("psi_m"));
    assert_eq!(did_you_mean("i_mx", Param::NAMES), Some("i_max"));
    assert_eq!(did_you_mean("rpmmax", Param::NAMES), Some("rpm_max"));
    assert_eq!(did_you_mean("flux", Param::NAMES), None);
    // Equally near two names (ld and lq): no guess.
    assert_eq!(did_you_mean("l", Param::NAMES), None);
}

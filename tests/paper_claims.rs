//! The paper's qualitative claims about its motor, checked through the umbrella crate.
use lmc::core::MachineModel;
use lmc::core::constant::envelope::EnvelopeRegion;
use lmc::core::constant::quartic::mtpa_id;
use lmc::core::{ActiveConstraint, Motor, MotorParams};

/// Fig. 3: with rising speed the maximum-torque point goes MTPA-on-circle → circle ∩
/// ellipse → MTPV, each region one speed interval. Prints where the switches are.
#[test]
fn envelope_regions_come_in_the_order_of_fig3() {
    let motor = Motor::paper();
    let order = |r: EnvelopeRegion| match r {
        EnvelopeRegion::MtpaCircle => 0,
        EnvelopeRegion::CircleEllipse => 1,
        EnvelopeRegion::Mtpv => 2,
        EnvelopeRegion::Unreachable => 3,
    };
    let mut last = 0;
    let mut switches = Vec::new();
    for rpm in (0..=11_000).step_by(10) {
        let r = motor.max_torque(f64::from(rpm), 240.0).unwrap().region;
        assert!(order(r) >= last, "region went back at {rpm} rpm");
        if order(r) != last {
            switches.push((rpm, r));
        }
        last = order(r);
    }
    println!("paper motor at 240 V, envelope region switches: {switches:?}");
    assert_eq!(switches.len(), 2);
    assert_eq!(switches[1].1, EnvelopeRegion::Mtpv);
}

/// §3: "MTPA is independent of the frequency", while the loss-minimizing current moves
/// with speed — by a fraction of an ampere for Table 2's coefficients, visibly for the
/// iron loss the paper quotes from [10].
#[test]
fn loss_minimizing_current_departs_from_mtpa_with_speed() {
    for (params, min_shift) in [
        (MotorParams::PAPER, 0.05),
        (MotorParams::STRONG_IRON_LOSS, 10.0),
    ] {
        let motor = Motor::new(params).unwrap();
        let id_mtpa = mtpa_id(&motor.machine(), 60.0);
        let shift = |rpm: f64| {
            let op = motor.optimal_current(60.0, rpm, 240.0).unwrap();
            assert_eq!(op.constraint, ActiveConstraint::None);
            id_mtpa - op.id_a
        };
        let (slow, fast) = (shift(500.0), shift(3000.0));
        assert!(
            fast > slow && fast > min_shift,
            "shift {slow} A at 500 rpm, {fast} A at 3000 rpm"
        );
    }
}

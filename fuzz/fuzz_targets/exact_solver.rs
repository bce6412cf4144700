//! The exact solver with arbitrary finite inputs (and arbitrary valid motors): Ok with a
//! finite point within the limits, or a typed error; never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lmc_core::DriveParams;
use lmc_core::{MachineModel, Motor, MotorParams};

fuzz_target!(|data: [u8; 40]| {
    let f = |k: usize| {
        f64::from(f32::from_le_bytes([
            data[k],
            data[k + 1],
            data[k + 2],
            data[k + 3],
        ]))
    };
    let (t, s, v) = (f(0), f(4), f(8));
    let p = MotorParams {
        ld: 375e-6 * (1.0 + f(12).abs().min(1e3)).min(2.2),
        lq: 835e-6,
        psi_m: 0.01 + (f(16).abs() % 0.2),
        c_fe: f(24).abs() % 3.0,
        gamma: 1.0 + (f(28).abs() % 1.0),
        drive: DriveParams {
            i_max: 10.0 + (f(20).abs() % 1000.0),
            c_str: (f(32).abs() % 1.0) * 1e-7,
            ..MotorParams::PAPER.drive
        },
        ..MotorParams::PAPER
    };
    let Ok(motor) = Motor::new(p) else { return };
    if !(t.is_finite() && s.is_finite() && v.is_finite()) {
        assert!(motor.optimal_current(t, s, v).is_err());
        return;
    }
    if let Ok(op) = motor.optimal_current(t, s, v) {
        assert!(op.id_a.is_finite() && op.iq_a.is_finite() && op.loss.total_w.is_finite());
        assert!(op.current_a <= p.drive.i_max * (1.0 + 1e-9));
        // Within the voltage limit, to the f64 resolution of a zero flux (a Vdc of 1e-39 V
        // leaves only the zero-flux point; found by this target, see the regression test
        // `solver.rs::vanishing_vdc_gives_the_zero_flux_point`).
        assert!(
            op.voltage_v <= motor.vmax(v) * (1.0 + 1e-6) + 1e-9,
            "{op:?}"
        );
    }
});

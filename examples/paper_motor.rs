//! Print the loss-minimizing currents of the paper's motor at a few operating points,
//! beside MTPA, and its torque envelope.
//!
//! `cargo run --release --example paper_motor`
use lmc::core::MachineModel;
use lmc::core::constant::quartic::mtpa_id;
use lmc::core::{Motor, MotorParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (label, params) in [
        ("paper motor (Table 1/2, gamma = 1.5)", MotorParams::PAPER),
        (
            "strong iron loss (c_fe = 1.5, gamma = 1.6)",
            MotorParams::STRONG_IRON_LOSS,
        ),
    ] {
        let motor = Motor::new(params)?;
        let m = motor.machine();
        let vdc = params.drive.vdc;
        println!("{label}, Vdc = {vdc} V");
        println!(
            "{:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}  constraint",
            "rpm", "T_Nm", "id_A", "iq_A", "mtpa_id", "loss_W", "mtpa_W", "Tmax_Nm"
        );
        for speed_rpm in [1000.0, 2000.0, 3000.0, 6000.0, 11000.0] {
            let env = motor.max_torque(speed_rpm, vdc)?;
            for frac in [0.25, 0.5, 1.0] {
                let torque = frac * env.torque_nm;
                let op = motor.optimal_current(torque, speed_rpm, vdc)?;
                let id_mtpa = mtpa_id(&m, torque);
                let iq_mtpa = m.iq_for_torque(torque, id_mtpa);
                let omega = motor.omega(speed_rpm);
                // MTPA ignores the voltage limit: show its loss only where it is feasible.
                let mtpa_ok = motor.voltage_sq(id_mtpa, iq_mtpa, omega) <= motor.vmax(vdc).powi(2)
                    && id_mtpa.hypot(iq_mtpa) <= params.drive.i_max;
                let mtpa_loss = if mtpa_ok {
                    format!("{:9.1}", motor.loss(id_mtpa, iq_mtpa, omega).total_w)
                } else {
                    format!("{:>9}", "n/a")
                };
                println!(
                    "{speed_rpm:9.0} {torque:9.2} {:9.2} {:9.2} {id_mtpa:9.2} {:9.1} {mtpa_loss} {:9.2}  {}",
                    op.id_a,
                    op.iq_a,
                    op.loss.total_w,
                    env.torque_nm,
                    op.constraint.name()
                );
            }
        }
        println!();
    }
    Ok(())
}

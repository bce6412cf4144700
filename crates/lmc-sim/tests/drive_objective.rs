//! What the drive pays: on drive cycles, the table minimizing motor + inverter loss
//! (`lmc-drive`) uses no more DC-link energy than the table minimizing the motor's loss
//! (`lmc-motor`) or MTPA, for motors of both kinds, at the fuel-cell stack and at a stiff link —
//! the plant charging each strategy the inverter loss of the motor file's `[inverter]`.
use lmc_core::MachineModel as _;
use lmc_io::AnyMotor;
use lmc_sim::control::StrategyKind;
use lmc_sim::scenario::{self, ScenarioOptions};
use lmc_sim::sim::{Summary, run};

/// The 8-pole 150 kW motor of the issue (strong iron loss): the loss-minimizing table of the
/// motor alone cost the drive more DC energy than MTPA with the paper's inverter model.
const MY150B: &str = r#"
name = "my150b"
ld = 0.18e-3
lq = 0.45e-3
psi_m = 0.06
rs = 0.012
poles = 8
i_max = 600.0
vdc = 400.0
rpm_max = 12000.0
c_fe = 3.0
c_str = 1e-10
gamma = 1.5
"#;

fn motors() -> Vec<AnyMotor> {
    let at = lmc_testkit::cli::repo_root().join("motors/x.toml");
    let parse = |text: &str| lmc_io::parse_motor_spec(text, &at).unwrap();
    let paper_model = format!("{MY150B}\n[inverter]\nmodel = \"paper\"\n");
    vec![
        parse(MY150B),
        parse(&paper_model),
        lmc_testkit::pm270l8::any(),
    ]
}

/// `vdc`: `None` is the fuel-cell stack, else a stiff link at that voltage.
fn cycle(motor: &AnyMotor, kind: StrategyKind, vdc: Option<f64>) -> Summary {
    let o = ScenarioOptions {
        cycle: "udds",
        vdc,
        fuel_cell: vdc.is_none(),
        ..Default::default()
    };
    let mut cfg = scenario::drive_cycle(motor, kind, &o).unwrap();
    cfg.duration_s = 300.0;
    cfg.log_every = 0;
    run(&cfg, None).unwrap()
}

#[test]
fn lmc_drive_uses_no_more_dc_energy_than_lmc_motor_or_mtpa() {
    for motor in motors() {
        for vdc in [None, Some(motor.drive().vdc)] {
            let [drive, motor_only, mtpa] = [
                StrategyKind::LmcDrive,
                StrategyKind::LmcMotor,
                StrategyKind::Mtpa,
            ]
            .map(|k| cycle(&motor, k, vdc));
            let wh = |s: &Summary| s.dc_j / 3600.0;
            println!(
                "{} {} ({:?}): dc lmc-drive {:.3} Wh, lmc-motor {:.3} Wh, mtpa {:.3} Wh",
                motor.name(),
                motor.drive().inverter.model,
                vdc,
                wh(&drive),
                wh(&motor_only),
                wh(&mtpa)
            );
            for other in [&motor_only, &mtpa] {
                assert!(
                    drive.dc_j <= other.dc_j * (1.0 + 1e-4),
                    "{}: lmc-drive {} J vs {} J",
                    motor.name(),
                    drive.dc_j,
                    other.dc_j
                );
            }
            // The paper's measured loss closes on the model's (1.6e-5 on this 600 A motor: the
            // plant's period discretisation of its fast currents).
            let e = drive.energy_balance_error();
            assert!(e.abs() < 1e-4, "energy balance {e:e}");
        }
    }
}

//! The simulation loop: 8 kHz current control with a one-sample computation delay, torque
//! command refreshed every 1.25 ms (paper §4), exact plant integration, and the paper's
//! power accounting `P_t = Vdc·Idc − T·ω_r − P_inv` beside the model's loss breakdown.
//!
//! Iron and stray losses are not part of the dq circuit; they act on the shaft as a drag
//! torque `(P_fe + P_str)/ω_r`, so that the shaft torque a transducer would measure is
//! `T_shaft = T_em − (P_fe + P_str)/ω_r` and the paper's measured loss equals the model's
//! copper + iron + stray loss plus the change of stored magnetic energy — the energy
//! balance the tests check.
use lmc_core::AtTemperature as _;
use lmc_core::MachineModel;
use rand::SeedableRng as _;
use std::time::Instant;

use lmc_core::Flags;
use lmc_core::conventions::RPM_TO_RAD_S;
use lmc_io::AnyMotor;
use nalgebra::Vector2;

use crate::Error;
use crate::control::{CurrentController, References, Strategy, StrategyKind};
use crate::dclink::DcLink;
use crate::estimation::{Estimation, EstimatorKind};
use crate::inverter::Inverter;
use crate::log::{self, McapLog, Record};
use crate::plant::{Plant, PlantStep};
use crate::vehicle::VehicleSim;

/// Current-control sampling rate (Hz): 125 µs, the paper's.
pub const CONTROL_HZ: f64 = 8000.0;
/// Control ticks per torque-command refresh (1.25 ms).
pub const REFRESH_TICKS: u64 = 10;

/// What drives the shaft.
#[derive(Clone, Debug)]
pub enum Mechanics {
    /// A speed-controlled dynamo: speed (rpm) piecewise linear in time, torque command
    /// piecewise constant `(t_s, torque_nm)` (each value holds from its time on).
    Dynamo {
        /// `(t_s, rpm)` points.
        speed_rpm: Vec<(f64, f64)>,
        /// `(t_s, torque_nm)` steps.
        torque_nm: Vec<(f64, f64)>,
    },
    /// A vehicle driven along a cycle.
    Vehicle(Box<VehicleSim>),
}

/// A simulation set-up.
#[derive(Clone, Debug)]
pub struct Config {
    /// The motor (plant and strategies), of either kind.
    pub motor: AnyMotor,
    /// The reference strategy.
    pub strategy: StrategyKind,
    /// The DC link.
    pub dc_link: DcLink,
    /// The inverter.
    pub inverter: Inverter,
    /// The shaft.
    pub mechanics: Mechanics,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Current-loop bandwidth (Hz).
    pub bandwidth_hz: f64,
    /// Log every n-th control tick (0: no log).
    pub log_every: u64,
    /// Injected faults.
    pub faults: Faults,
    /// The current sensor.
    pub sensor: CurrentSensor,
    /// The plant's temperatures and the controller's view of them.
    pub temperature: TemperatureSetup,
}

/// Where the plant's magnet and winding temperatures come from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum PlantTemperature {
    /// The motor's reference temperature throughout (the motor as given).
    #[default]
    Reference,
    /// Fixed temperatures.
    Fixed(lmc_core::Temperatures),
    /// The lumped thermal network ([`lmc_core::thermal`]) heated by the plant's loss, every
    /// node starting at `initial_c`.
    Thermal {
        /// The network and coolant.
        spec: lmc_io::thermal_file::ThermalSpec,
        /// Initial temperature of every node (°C).
        initial_c: f64,
    },
}

/// Temperature in a run: the plant's, and what the controller's table knows of it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TemperatureSetup {
    /// The plant's temperatures.
    pub plant: PlantTemperature,
    /// Magnet temperatures (°C) of the controller's table set, blended at its estimate;
    /// `None`: one table at the motor's reference temperature.
    pub scheduled_c: Option<Vec<f64>>,
    /// Winding temperatures (°C) of the set's winding axis, blended at the controller's
    /// winding estimate; empty: none (the tables at the reference winding temperature).
    pub scheduled_winding_c: Vec<f64>,
    /// The controller's magnet-temperature estimate minus the plant's (°C; `truth` only).
    pub estimate_bias_c: f64,
    /// Where the controller's magnet temperature comes from.
    pub estimator: EstimatorKind,
    /// The controller's belief of the thermal network; `None`: the plant's.
    pub controller_thermal: Option<lmc_core::thermal::ThermalParams<f64>>,
    /// The estimator's starting temperature of every node (°C); `None`: the coolant's.
    pub estimator_initial_c: Option<f64>,
    /// Thermal derating of the torque command at the controller's winding and magnet
    /// estimates ([`lmc_core::derating`]), updated every thermal step; `None`: none.
    pub derating: Option<lmc_core::derating::ThermalDerating<f64>>,
}

/// The current sensor: `i_meas = (1 + gain_error)·i + n`, n white Gaussian of σ `noise_a`
/// per axis, seeded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CurrentSensor {
    /// Relative gain error.
    pub gain_error: f64,
    /// Noise σ (A).
    pub noise_a: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl CurrentSensor {
    /// A drive's sensor beside a real inverter: +0.5 % gain, σ = 0.1 % of `i_max_a`.
    pub fn real(i_max_a: f64) -> Self {
        CurrentSensor {
            gain_error: 0.005,
            noise_a: 1e-3 * i_max_a,
            seed: 0x5eed,
        }
    }
}

/// Control ticks per thermal-network step (0.1 s).
pub const THERMAL_TICKS: u64 = 800;
/// Control ticks between updates of the plant's and the controller's temperatures (1 s).
pub const RETEMPER_TICKS: u64 = 8000;

/// Faults injected into a run (for robustness tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Faults {
    /// From this time (s) on, the current sensor reads this constant `(id, iq)` (A).
    pub sensor_stuck: Option<(f64, f64, f64)>,
}

/// Energies (J) and other totals of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// Simulated time (s).
    pub simulated_s: f64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Energy drawn from the DC link, `∫Vdc·Idc dt` (J; regeneration counts negative).
    pub dc_j: f64,
    /// Shaft energy `∫T_shaft·ω_r dt` (J).
    pub shaft_j: f64,
    /// Model copper loss (J).
    pub copper_j: f64,
    /// Model iron loss (J).
    pub iron_j: f64,
    /// Model stray loss (J).
    pub stray_j: f64,
    /// Inverter loss (J).
    pub inverter_j: f64,
    /// Paper's measured motor loss `∫(Vdc·Idc − T_shaft·ω_r − P_inv) dt` (J).
    pub measured_loss_j: f64,
    /// Energy put into the magnetic field over the run, `∫1.5·i·dψ` (J; for constant
    /// parameters the change of `0.75·(Ld·id² + Lq·iq²)`).
    pub magnetic_j: f64,
    /// Energy not delivered because the demand was beyond the envelope (thermal derating is
    /// [`Summary::derated_s`]: a derated vehicle falls behind and catches up later),
    /// `(|T_demand| − |T_ref|)·|ω_r|` (J); the demand is the torque command on the dynamo and
    /// the torque the cycle's trace needs (without the driver's feedback) on a vehicle.
    pub clipped_j: f64,
    /// Time with the request beyond the envelope (s).
    pub clipped_s: f64,
    /// Friction-brake energy (J).
    pub brake_j: f64,
    /// RMS current-tracking error `|i_ref − i|` (A).
    pub rms_tracking_a: f64,
    /// Largest requested voltage over the limit `Vdc/√3` (ratio; > 1 means saturation).
    pub max_voltage_ratio: f64,
    /// Ticks with the inverter saturated.
    pub saturated_ticks: u64,
    /// Refreshes with VOLTAGE_LIMITED set.
    pub voltage_limited_refreshes: u64,
    /// Messages logged.
    pub messages: u64,
    /// Largest current magnitude of the plant over the run (A).
    pub max_current_a: f64,
    /// Lowest DC-link voltage of the run (V).
    pub min_vdc_v: f64,
    /// Highest DC-link voltage of the run (V).
    pub max_vdc_v: f64,
    /// Largest current-reference magnitude over the run (A).
    pub max_reference_a: f64,
    /// Largest applied voltage over the DC-link limit `Vdc/√3` (ratio, ≤ 1).
    pub max_applied_ratio: f64,
    /// Refreshes with any invalid-input flag set.
    pub invalid_input_refreshes: u64,
    /// Highest magnet temperature of the plant (°C).
    pub max_magnet_c: f64,
    /// Highest winding temperature of the plant (°C).
    pub max_winding_c: f64,
    /// Time with the torque command reduced by thermal derating (s).
    pub derated_s: f64,
    /// Magnet temperature at the end (°C).
    pub end_magnet_c: f64,
    /// Mean |torque − command| over the ticks where the command was within the envelope and
    /// had settled for 20 ms (N·m).
    pub mean_torque_error_nm: f64,
    /// The estimators' errors against the plant, fused, thermal, flux (all zero with the
    /// truth).
    pub estimates: [crate::estimation::EstimateError; 3],
    /// The plant's torque at the references against the command.
    pub reference_torque: ReferenceTorque,
}

/// The torque the plant makes at the references against the command, over the refreshes
/// whose command is reachable and at least [`JUDGED_TORQUE_SHARE`] of the peak torque.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReferenceTorque {
    /// Σ |T_plant(i_ref) − T_cmd| (N·m).
    pub abs_error_sum_nm: f64,
    /// Σ |T_cmd| (N·m).
    pub command_sum_nm: f64,
    /// Largest |T_plant(i_ref) − T_cmd|/|T_cmd|.
    pub max_relative: f64,
    /// Refreshes judged.
    pub refreshes: u64,
}

impl ReferenceTorque {
    /// Σ|error|/Σ|command|: the mean error relative to the mean command.
    pub fn mean_relative(&self) -> f64 {
        self.abs_error_sum_nm / self.command_sum_nm.max(1e-12)
    }
}

/// Commands below this share of the motor's peak torque are not judged for torque error.
pub const JUDGED_TORQUE_SHARE: f64 = 0.05;

impl Summary {
    /// Model motor loss copper + iron + stray (J).
    pub fn motor_loss_j(&self) -> f64 {
        self.copper_j + self.iron_j + self.stray_j
    }

    /// Relative energy-balance error: `(measured − model − ΔW)/|dc|`.
    pub fn energy_balance_error(&self) -> f64 {
        (self.measured_loss_j - self.motor_loss_j() - self.magnetic_j) / self.dc_j.abs().max(1e-9)
    }

    /// Share of the torque refreshes whose reference is on the voltage limit (0..=1).
    pub fn voltage_limited_share(&self) -> f64 {
        let refreshes = (self.simulated_s * CONTROL_HZ / REFRESH_TICKS as f64).max(1.0);
        self.voltage_limited_refreshes as f64 / refreshes
    }

    /// Simulated seconds per wall second.
    pub fn real_time_factor(&self) -> f64 {
        self.simulated_s / self.wall_s.max(1e-9)
    }
}

fn step_value(pts: &[(f64, f64)], t: f64) -> f64 {
    pts.iter()
        .rev()
        .find(|p| p.0 <= t)
        .or(pts.first())
        .map_or(0.0, |p| p.1)
}

/// Run `cfg`, logging to `log` if given.
pub fn run(cfg: &Config, mut log: Option<&mut McapLog>) -> Result<Summary, Error> {
    let wall = Instant::now();
    let motor = &cfg.motor;
    let dt = 1.0 / CONTROL_HZ;
    let temp = &cfg.temperature;
    let mut strategy = Strategy::new_over(
        cfg.strategy,
        motor,
        temp.scheduled_c.as_deref(),
        &temp.scheduled_winding_c,
    )?;
    let mut thermal = Thermal::new(cfg);
    let plant_motor = thermal.plant_motor(motor)?.into_owned();
    let mut estimation = estimation_of(cfg)?;
    let truth = |t: &Thermal| t.temps.magnet_c + temp.estimate_bias_c;
    // The winding estimate reaches the controller only for a set with a winding axis.
    let with_winding = !temp.scheduled_winding_c.is_empty();
    let winding =
        |e: &Estimation, t: &Thermal| with_winding.then(|| e.winding_c(t.temps.winding_c));
    strategy.set_temperatures(
        estimation.magnet_c(truth(&thermal)),
        winding(&estimation, &thermal),
    )?;
    let mut st = State {
        peak_torque_nm: motor.max_torque(0.0, motor.drive().vdc)?.torque_nm,
        theta_e: 0.0,
        rng: rand_chacha::ChaCha8Rng::seed_from_u64(cfg.sensor.seed),
        plant: Plant::new(&plant_motor, dt)?,
        plant_motor,
        ctrl: CurrentController::new(motor, dt, cfg.bandwidth_hz),
        mech: cfg.mechanics.clone(),
        vdc: cfg.dc_link.largest_voltage(),
        p_dc_prev: 0.0,
        refs: References::default(),
        t_cmd: 0.0,
        allowed: 1.0,

        duty_pending: Vector2::zeros(),
        believed_pending: Vector2::zeros(),
        saturated: false,
        err2: 0.0,
        p_dc_window: 0.0,
        torque_err_sum: 0.0,
        torque_err_ticks: 0,
        cmd_changed_at: 0,
        last_cmd: 0.0,
    };
    let ticks = (cfg.duration_s * CONTROL_HZ).round() as u64;
    let mut s = Summary {
        min_vdc_v: f64::INFINITY,
        max_vdc_v: f64::NEG_INFINITY,
        max_magnet_c: thermal.temps.magnet_c,
        max_winding_c: thermal.temps.winding_c,
        ..Summary::default()
    };
    for k in 0..ticks {
        let t = k as f64 * dt;
        let speed_rpm = st.speed_rpm(t);
        if k % REFRESH_TICKS == 0 {
            st.refresh_references(&strategy, temp.derating.as_ref(), &mut s, t, speed_rpm);
        }
        let tick = st.control_and_plant(cfg, &mut s, t, speed_rpm);
        let power = Power::account(cfg, &st.plant_motor, &tick, st.vdc);
        s.add(&power, dt);
        thermal.heat(&power, dt);
        estimation.tick(&tick.sample);
        if (k + 1).is_multiple_of(THERMAL_TICKS) {
            thermal.step();
            let plant = (thermal.temps.magnet_c, thermal.temps.winding_c);
            estimation.slow(THERMAL_TICKS as f64 * dt, t + dt, plant);
            if let Some(d) = &temp.derating {
                let winding = estimation.winding_c(thermal.temps.winding_c);
                st.allowed = d.allowed(winding, estimation.magnet_c(truth(&thermal)));
            }
        }
        if (k + 1).is_multiple_of(RETEMPER_TICKS) {
            if thermal.moved() {
                st.plant_motor = thermal.plant_motor(motor)?.into_owned();
                st.plant.retemper(&st.plant_motor, dt)?;
            }
            strategy.set_temperatures(
                estimation.magnet_c(truth(&thermal)),
                winding(&estimation, &thermal),
            )?;
        }
        s.track_temperatures(&thermal);
        st.track_torque_error(&power, k);
        st.account_clipping(&mut s, &power, tick.w_mech, dt);
        if let Some(log) = log.as_deref_mut() {
            if cfg.log_every > 0 && k % cfg.log_every == 0 {
                let estimate = estimation.magnet_c(truth(&thermal));
                log.write(
                    (t * 1e9).round() as u64,
                    &st.record(&tick, &power, &thermal, estimate),
                )?;
            }
        }
        st.update_dc_link(cfg, k, t + dt, power.p_dc);
    }
    s.simulated_s = ticks as f64 * dt;
    s.rms_tracking_a = (st.err2 / ticks.max(1) as f64).sqrt();
    s.mean_torque_error_nm = st.torque_err_sum / st.torque_err_ticks.max(1) as f64;
    s.estimates = estimation.errors;
    s.end_magnet_c = thermal.temps.magnet_c;
    s.messages = log.map_or(0, |l| l.messages);
    s.wall_s = wall.elapsed().as_secs_f64();
    Ok(s)
}

/// The estimators of `cfg`: the controller's belief of the network (the plant's unless
/// given), starting at the coolant (or the given temperature).
fn estimation_of(cfg: &Config) -> Result<Estimation, Error> {
    let temp = &cfg.temperature;
    let spec = match &temp.plant {
        PlantTemperature::Thermal { spec, .. } => *spec,
        _ => lmc_io::thermal_file::ThermalSpec::default(),
    };
    let belief = temp.controller_thermal.unwrap_or(spec.params);
    let initial = temp.estimator_initial_c.unwrap_or(spec.coolant_temp_c);
    Estimation::new(
        temp.estimator,
        &cfg.motor,
        &belief,
        initial,
        spec.coolant_temp_c,
    )
}

/// Everything that evolves from tick to tick.
struct State {
    /// The motor's peak torque at zero speed (N·m): the scale of the judged commands.
    peak_torque_nm: f64,
    /// Electrical angle of the rotor (rad), for the inverter's per-phase errors.
    theta_e: f64,
    /// The current sensor's noise.
    rng: rand_chacha::ChaCha8Rng,
    plant: Plant,
    /// The motor at the plant's temperatures (loss accounting, plant model).
    plant_motor: AnyMotor,
    /// Torque error accounting: |T − T_cmd| summed over settled, reachable ticks.
    torque_err_sum: f64,
    torque_err_ticks: u64,
    /// The tick the torque command last changed.
    cmd_changed_at: u64,
    last_cmd: f64,
    ctrl: CurrentController,
    mech: Mechanics,
    vdc: f64,
    /// Mean DC power of the last refresh window (W), which the DC link answers.
    p_dc_prev: f64,
    refs: References,
    t_cmd: f64,
    /// The share of the envelope thermal derating allows ([`lmc_core::derating`]; 1 without).
    allowed: f64,

    /// Duty (modulation) computed this tick, applied next (one-sample delay): the inverter
    /// applies duty × the DC-link voltage of the period it is applied in.
    duty_pending: Vector2<f64>,
    /// The voltage the controller believes reaches the motor in the period the pending duty
    /// is applied: that duty's command less its dead-time compensation (V).
    believed_pending: Vector2<f64>,
    saturated: bool,
    err2: f64,
    p_dc_window: f64,
}

/// What one tick of control and plant did.
struct Tick {
    speed_rpm: f64,
    omega: f64,
    /// Mechanical speed (rad/s).
    w_mech: f64,
    /// The voltage commanded for this period (V): what the drive logs.
    v_apply: Vector2<f64>,
    /// The voltage at the motor's terminals: the command less the inverter's errors (V).
    v_motor: Vector2<f64>,
    /// What the drive sees this tick: measured currents, the voltage it commanded for the
    /// period they were sampled in less its dead-time compensation, the speed.
    sample: lmc_core::estimator::observer::Sample,
    saturated: bool,
    /// The plant's step over the period.
    step: PlantStep,
}

/// The power accounting of one period (W; torques N·m). Iron and stray losses act as shaft
/// drag, so the paper's measured loss `Vdc·Idc − T·ω − P_inv` equals the model's loss plus
/// the change of stored magnetic energy.
struct Power {
    p_cu: f64,
    p_fe: f64,
    p_str: f64,
    p_inv: f64,
    p_dc: f64,
    p_meas: f64,
    t_em: f64,
    t_shaft: f64,
    w_mech: f64,
    /// Energy into the magnetic field over the period (J).
    field_j: f64,
}

impl Power {
    /// The period's powers: copper loss from the trapezoid of `|i|²`, iron and stray loss
    /// from the motor's loss model at the mean current, torque from the mean flux and current.
    fn account(cfg: &Config, motor: &AnyMotor, tick: &Tick, vdc: f64) -> Power {
        let step = &tick.step;
        let (i_mean, omega, w_mech) = (step.i_mean, tick.omega, tick.w_mech);
        let i2_mean = 0.5 * (step.i0.norm_squared() + step.i1.norm_squared());
        let p_elec = 1.5 * tick.v_motor.dot(&i_mean);
        let p_cu = 1.5 * motor.drive().rs * i2_mean;
        let loss = motor.model().loss(i_mean.x, i_mean.y, omega);
        let (p_fe, p_str) = (loss.iron_w, loss.stray_w);
        let t_em = step.torque_nm(motor.drive().poles);
        let t_shaft = if w_mech.abs() > 1e-3 {
            t_em - (p_fe + p_str) / w_mech
        } else {
            t_em
        };
        let p_inv = cfg.inverter.loss_w(i_mean.norm(), vdc);
        let p_dc = p_elec + p_inv;
        Power {
            p_cu,
            p_fe,
            p_str,
            p_inv,
            p_dc,
            p_meas: p_dc - t_shaft * w_mech - p_inv,
            t_em,
            t_shaft,
            w_mech,
            field_j: step.field_energy_j,
        }
    }
}

impl Summary {
    /// Integrate one period's powers over `dt`.
    fn add(&mut self, pw: &Power, dt: f64) {
        self.dc_j += pw.p_dc * dt;
        self.shaft_j += pw.t_shaft * pw.w_mech * dt;
        self.copper_j += pw.p_cu * dt;
        self.iron_j += pw.p_fe * dt;
        self.stray_j += pw.p_str * dt;
        self.inverter_j += pw.p_inv * dt;
        self.measured_loss_j += pw.p_meas * dt;
        self.magnetic_j += pw.field_j;
    }
}

impl State {
    fn speed_rpm(&self, t: f64) -> f64 {
        match &self.mech {
            Mechanics::Dynamo { speed_rpm, .. } => crate::dclink::interpolate(speed_rpm, t),
            Mechanics::Vehicle(v) => v.motor_rpm(),
        }
    }

    /// The torque the plant, at its own temperatures, makes at the references against the
    /// command (reachable commands of at least [`JUDGED_TORQUE_SHARE`] of the peak): what
    /// the table, blended at the controller's magnet temperature, leaves.
    fn judge_reference_torque(&mut self, s: &mut Summary) {
        let peak = self.peak_torque_nm;
        if self.refs.flags.contains(Flags::DERATED) || self.t_cmd.abs() < JUDGED_TORQUE_SHARE * peak
        {
            return;
        }
        let t = self.plant_motor.torque_nm(self.refs.id_a, self.refs.iq_a);
        let err = (t - self.t_cmd).abs();
        s.reference_torque.abs_error_sum_nm += err;
        s.reference_torque.command_sum_nm += self.t_cmd.abs();
        s.reference_torque.max_relative =
            s.reference_torque.max_relative.max(err / self.t_cmd.abs());
        s.reference_torque.refreshes += 1;
    }

    /// Every [`REFRESH_TICKS`]: a new torque command and its current references.
    fn refresh_references(
        &mut self,
        strategy: &Strategy,
        derating: Option<&lmc_core::derating::ThermalDerating<f64>>,
        s: &mut Summary,
        t: f64,
        speed_rpm: f64,
    ) {
        let window_s = REFRESH_TICKS as f64 / CONTROL_HZ;
        self.t_cmd = match &mut self.mech {
            Mechanics::Dynamo { torque_nm, .. } => step_value(torque_nm, t),
            Mechanics::Vehicle(v) => v.torque_command(t, window_s),
        };

        if let Some(d) = derating {
            self.derate(d, strategy, s, speed_rpm, window_s);
        }
        self.refs = strategy.references(self.t_cmd, speed_rpm, self.vdc);
        self.judge_reference_torque(s);
        self.ctrl
            .set_operating_point(Vector2::new(self.refs.id_a, self.refs.iq_a));
        let flags = self.refs.flags;
        if flags.contains(Flags::VOLTAGE_LIMITED) {
            s.voltage_limited_refreshes += 1;
        }
        if flags.intersects(
            Flags::TORQUE_INVALID
                | Flags::SPEED_INVALID
                | Flags::VDC_INVALID
                | Flags::SPEED_BEYOND_TABLE,
        ) {
            s.invalid_input_refreshes += 1;
        }
        s.max_reference_a = s.max_reference_a.max(self.refs.id_a.hypot(self.refs.iq_a));
    }

    /// Thermal derating of the command just refreshed: with less than the whole envelope
    /// allowed, the command is limited to that share of the envelope the controller knows
    /// at this speed and DC link ([`Strategy::envelope_nm`], as firmware would).
    fn derate(
        &mut self,
        d: &lmc_core::derating::ThermalDerating<f64>,
        strategy: &Strategy,
        s: &mut Summary,
        speed_rpm: f64,
        window_s: f64,
    ) {
        if self.allowed >= 1.0 {
            return;
        }
        let envelope = strategy.envelope_nm(speed_rpm, self.vdc);
        let limited = d.limit(self.t_cmd, envelope, self.allowed);
        if limited.derated {
            self.t_cmd = limited.torque_nm;
            s.derated_s += window_s;
        }
    }

    /// The current controller (its voltage applied next period), the inverter and one
    /// exact plant step.
    fn control_and_plant(&mut self, cfg: &Config, s: &mut Summary, t: f64, speed_rpm: f64) -> Tick {
        let omega = cfg.motor.omega(speed_rpm);
        let dt = 1.0 / CONTROL_HZ;
        let i_plant = self.plant.current();
        let i_meas = match cfg.faults.sensor_stuck {
            Some((t0, id, iq)) if t >= t0 => Vector2::new(id, iq),
            _ => self.sense(&cfg.sensor, i_plant),
        };
        let i_ref = Vector2::new(self.refs.id_a, self.refs.iq_a);
        self.err2 += (i_ref - i_meas).norm_squared();
        let vdc = self.vdc;
        let vmax_of = |vdc: f64| cfg.inverter.vmax(vdc);
        let v_apply = self.duty_pending * vdc;
        let v_believed = self.believed_pending;
        let theta_mid = self.theta_e + 0.5 * omega * dt;
        let (v_motor, compensation) = match &cfg.inverter.errors {
            Some(e) => {
                let p = &cfg.inverter.params;
                (
                    v_apply - e.loss_dq(p, i_plant, theta_mid, vdc),
                    e.compensation_dq(p, i_meas, theta_mid + omega * dt, vdc),
                )
            }
            None => (v_apply, Vector2::zeros()),
        };
        let v_req = self.ctrl.update(i_ref, i_meas, omega, self.saturated);
        s.max_voltage_ratio = s
            .max_voltage_ratio
            .max(v_req.norm() / vmax_of(vdc.max(1e-9)));
        let (v_cmd, sat) = cfg.inverter.apply(v_req + compensation, vdc);
        self.saturated = sat;
        s.saturated_ticks += u64::from(sat);
        self.duty_pending = if vdc > 0.0 {
            v_cmd / vdc
        } else {
            Vector2::zeros()
        };
        self.believed_pending = v_cmd - compensation;
        let step = self.plant.step(v_motor, omega);
        self.theta_e = (self.theta_e + omega * dt).rem_euclid(std::f64::consts::TAU);
        s.max_current_a = s.max_current_a.max(step.i1.norm());
        (s.min_vdc_v, s.max_vdc_v) = (s.min_vdc_v.min(vdc), s.max_vdc_v.max(vdc));
        if vdc > 0.0 {
            s.max_applied_ratio = s.max_applied_ratio.max(v_apply.norm() / vmax_of(vdc));
        }
        Tick {
            speed_rpm,
            omega,
            w_mech: speed_rpm * RPM_TO_RAD_S,
            v_apply,
            v_motor,
            sample: lmc_core::estimator::observer::Sample {
                id_a: i_meas.x as f32,
                iq_a: i_meas.y as f32,
                ud_v: v_believed.x as f32,
                uq_v: v_believed.y as f32,
                omega_rad_s: omega as f32,
            },
            saturated: sat,
            step,
        }
    }

    /// What the current sensor reads for plant currents `i` (A).
    fn sense(&mut self, sensor: &CurrentSensor, i: Vector2<f64>) -> Vector2<f64> {
        use rand_distr::Distribution as _;
        let mut noise = || {
            if sensor.noise_a > 0.0 {
                let z: f64 = rand_distr::StandardNormal.sample(&mut self.rng);
                sensor.noise_a * z
            } else {
                0.0
            }
        };
        let n = Vector2::new(noise(), noise());
        i * (1.0 + sensor.gain_error) + n
    }

    /// Torque demand the envelope could not deliver, and the vehicle's motion.
    fn account_clipping(&mut self, s: &mut Summary, pw: &Power, w_mech: f64, dt: f64) {
        if self.refs.flags.contains(Flags::DERATED) {
            let demand = match &self.mech {
                Mechanics::Vehicle(v) => v.trace_torque_nm,
                Mechanics::Dynamo { .. } => self.t_cmd,
            };
            s.clipped_s += dt;
            s.clipped_j += (demand.abs() - self.refs.torque_nm.abs()).max(0.0) * w_mech.abs() * dt;
        }
        if let Mechanics::Vehicle(v) = &mut self.mech {
            s.brake_j += v.step(pw.t_shaft, dt) * dt;
        }
    }

    /// The logged instant.
    fn record(&self, tick: &Tick, pw: &Power, thermal: &Thermal, estimate_c: f64) -> Record {
        let refs = &self.refs;
        Record {
            plant_current: log::PlantCurrent {
                id_a: tick.step.i1.x,
                iq_a: tick.step.i1.y,
            },
            current_ref: log::CurrentRef {
                id_a: refs.id_a,
                iq_a: refs.iq_a,
                flags: f64::from(refs.flags.bits()),
            },
            voltage: log::Voltage {
                vd_v: tick.v_apply.x,
                vq_v: tick.v_apply.y,
                saturated: f64::from(u8::from(tick.saturated)),
            },
            torque: log::Torque {
                command_nm: self.t_cmd,
                reference_nm: refs.torque_nm,
                electromagnetic_nm: pw.t_em,
                shaft_nm: pw.t_shaft,
            },
            speed: log::Speed {
                rpm: tick.speed_rpm,
            },
            dc_link: log::DcLink {
                vdc_v: self.vdc,
                idc_a: pw.p_dc / self.vdc.max(1e-9),
                power_w: pw.p_dc,
            },
            loss: log::Loss {
                copper_w: pw.p_cu,
                iron_w: pw.p_fe,
                stray_w: pw.p_str,
                inverter_w: pw.p_inv,
                model_w: pw.p_cu + pw.p_fe + pw.p_str,
                measured_w: pw.p_meas,
            },
            temperature: log::Temperature {
                magnet_c: thermal.temps.magnet_c,
                winding_c: thermal.temps.winding_c,
                housing_c: thermal.temps.housing_c,
                magnet_estimate_c: estimate_c,
            },
        }
    }

    /// Torque error over ticks whose command is reachable (not clipped) and settled (20 ms
    /// after its last change).
    fn track_torque_error(&mut self, pw: &Power, k: u64) {
        if self.t_cmd != self.last_cmd {
            (self.last_cmd, self.cmd_changed_at) = (self.t_cmd, k);
        }
        let settled = k >= self.cmd_changed_at + 160;
        let reachable = !self.refs.flags.contains(Flags::DERATED);
        if settled && reachable {
            self.torque_err_sum += (pw.t_em - self.t_cmd).abs();
            self.torque_err_ticks += 1;
        }
    }

    /// The DC link answers the mean power of each 1.25 ms refresh window (a fuel cell's
    /// voltage follows its load far more slowly than that); a voltage profile every tick.
    fn update_dc_link(&mut self, cfg: &Config, k: u64, t_next: f64, p_dc: f64) {
        self.p_dc_window += p_dc;
        if (k + 1).is_multiple_of(REFRESH_TICKS) {
            self.p_dc_prev = self.p_dc_window / REFRESH_TICKS as f64;
            self.p_dc_window = 0.0;
            self.vdc = cfg.dc_link.voltage(t_next, self.p_dc_prev, self.vdc);
        } else if let DcLink::Profile(_) = cfg.dc_link {
            self.vdc = cfg.dc_link.voltage(t_next, self.p_dc_prev, self.vdc);
        }
    }
}

/// The plant's temperatures over a run: fixed, or the thermal network heated by the loss.
struct Thermal {
    network: Option<(lmc_core::thermal::ThermalNetwork<f64>, f64)>,
    /// The temperatures now (°C).
    temps: lmc_core::thermal::NodeTemps<f64>,
    /// The temperatures the plant model was last made at.
    plant_at: (f64, f64),
    /// Heat over the current thermal step (J per node).
    heat_j: lmc_core::thermal::Heat<f64>,
    elapsed_s: f64,
}

impl Thermal {
    fn new(cfg: &Config) -> Thermal {
        use lmc_core::thermal::{Heat, NodeTemps, ThermalNetwork};
        let reference = cfg.motor.reference_magnet_temp_c();
        let (network, temps) = match &cfg.temperature.plant {
            PlantTemperature::Reference => (None, (reference, cfg.motor.drive().temp_ref_c)),
            PlantTemperature::Fixed(t) => (None, (t.magnet_c, t.winding_c)),
            PlantTemperature::Thermal { spec, initial_c } => (
                Some((
                    ThermalNetwork::new(spec.params, *initial_c),
                    spec.coolant_temp_c,
                )),
                (*initial_c, *initial_c),
            ),
        };
        let temps = NodeTemps {
            magnet_c: temps.0,
            winding_c: temps.1,
            housing_c: temps.1,
        };
        Thermal {
            network,
            temps,
            plant_at: (f64::NAN, f64::NAN),
            heat_j: Heat {
                winding_w: 0.0,
                magnet_w: 0.0,
                housing_w: 0.0,
            },
            elapsed_s: 0.0,
        }
    }

    /// The motor at the plant's temperatures now.
    fn plant_motor<'m>(
        &mut self,
        motor: &'m AnyMotor,
    ) -> Result<std::borrow::Cow<'m, AnyMotor>, Error> {
        self.plant_at = (self.temps.magnet_c, self.temps.winding_c);
        let (lo, hi) = motor.magnet_range_c();
        // A winding past the physical range (an overheated run without derating) keeps the
        // resistance of the range's edge.
        let (w_lo, w_hi) = lmc_core::temperature::PHYSICAL_RANGE_C;
        Ok(motor.at_temperatures(
            Some(self.temps.magnet_c.clamp(lo, hi)),
            Some(self.temps.winding_c.clamp(w_lo, w_hi)),
        )?)
    }

    fn heat(&mut self, pw: &Power, dt: f64) {
        let q = lmc_core::thermal::Heat::of(&lmc_core::LossBreakdown {
            copper_w: pw.p_cu,
            iron_w: pw.p_fe,
            stray_w: pw.p_str,
            total_w: pw.p_cu + pw.p_fe + pw.p_str,
        });
        self.heat_j.winding_w += q.winding_w * dt;
        self.heat_j.magnet_w += q.magnet_w * dt;
        self.heat_j.housing_w += q.housing_w * dt;
        self.elapsed_s += dt;
    }

    /// One step of the network with the mean heat since the last.
    fn step(&mut self) {
        let dt = self.elapsed_s;
        if let Some((net, coolant)) = &mut self.network {
            let mean = lmc_core::thermal::Heat {
                winding_w: self.heat_j.winding_w / dt,
                magnet_w: self.heat_j.magnet_w / dt,
                housing_w: self.heat_j.housing_w / dt,
            };
            self.temps = net.step(mean, *coolant, dt);
        }
        self.heat_j = lmc_core::thermal::Heat {
            winding_w: 0.0,
            magnet_w: 0.0,
            housing_w: 0.0,
        };
        self.elapsed_s = 0.0;
    }

    /// Whether the temperatures moved enough since the plant was made to make it again.
    fn moved(&self) -> bool {
        (self.temps.magnet_c - self.plant_at.0).abs() >= crate::control::REBLEND_C
            || (self.temps.winding_c - self.plant_at.1).abs() >= crate::control::REBLEND_C
    }
}

impl Summary {
    fn track_temperatures(&mut self, t: &Thermal) {
        self.max_magnet_c = self.max_magnet_c.max(t.temps.magnet_c);
        self.max_winding_c = self.max_winding_c.max(t.temps.winding_c);
    }
}

/// Print a summary.
pub fn print_summary(name: &str, s: &Summary) {
    let wh = |j: f64| j / 3600.0;
    println!("{name}:");
    println!(
        "  simulated {:.3} s in {:.3} s wall (real-time factor {:.0})",
        s.simulated_s,
        s.wall_s,
        s.real_time_factor()
    );
    println!(
        "  DC link {:.1}..{:.1} V; energy {:.3} Wh, shaft {:.3} Wh, friction brakes {:.3} Wh",
        s.min_vdc_v,
        s.max_vdc_v,
        wh(s.dc_j),
        wh(s.shaft_j),
        wh(s.brake_j)
    );
    println!(
        "  motor loss (model) {:.3} Wh = copper {:.3} + iron {:.3} + stray {:.3}; inverter {:.3} Wh",
        wh(s.motor_loss_j()),
        wh(s.copper_j),
        wh(s.iron_j),
        wh(s.stray_j),
        wh(s.inverter_j)
    );
    println!(
        "  paper's measured loss Vdc*Idc - T*w - P_inv: {:.3} Wh (energy balance error {:.2e})",
        wh(s.measured_loss_j),
        s.energy_balance_error()
    );
    println!(
        "  RMS current tracking error {:.3} A; max |v_req|/Vmax {:.3}; saturated {} ticks; beyond envelope {:.3} s ({:.3} Wh not delivered)",
        s.rms_tracking_a,
        s.max_voltage_ratio,
        s.saturated_ticks,
        s.clipped_s,
        wh(s.clipped_j)
    );
    println!(
        "  references on the voltage limit in {:.1} % of the torque refreshes",
        100.0 * s.voltage_limited_share()
    );
    println!(
        "  plant temperatures: magnet max {:.1} °C (end {:.1} °C), winding max {:.1} °C, derated {:.1} s; mean |torque − command| where settled and reachable {:.3} N·m",
        s.max_magnet_c, s.end_magnet_c, s.max_winding_c, s.derated_s, s.mean_torque_error_nm
    );
    let rt = &s.reference_torque;
    if rt.refreshes > 0 {
        println!(
            "  plant torque at the references vs command (reachable, >= {:.0} % of peak): mean {:.3} %, max {:.2} %",
            100.0 * JUDGED_TORQUE_SHARE,
            100.0 * rt.mean_relative(),
            100.0 * rt.max_relative
        );
    }
    for (mode, e) in lmc_core::estimator::EstimatorMode::ALL
        .iter()
        .zip(&s.estimates)
    {
        if e.steps > 0 {
            println!(
                "  estimator {:<7} magnet worst {:.2} K, RMS {:.2} K; winding worst {:.2} K (after the first {} s)",
                mode.name(),
                e.magnet_worst_k,
                e.magnet_rms_k,
                e.winding_worst_k,
                crate::estimation::JUDGED_AFTER_S
            );
        }
    }
}

/// The motor of `--motor` (either kind) or the paper's.
pub fn motor_of(path: Option<&std::path::Path>) -> Result<AnyMotor, Error> {
    Ok(match path {
        Some(p) => lmc_io::load_motor_spec(p)?,
        None => AnyMotor::from(lmc_io::preset("paper")?),
    })
}

//! The vehicle on a drive cycle: speed trace, road load, single-speed driveline, friction
//! brakes, and a driver (PI speed controller with feed-forward) that commands motor torque.
use std::path::Path;

use serde::Deserialize;

use crate::Error;
use crate::dclink::interpolate;

/// A speed trace: `(time_s, speed_m_s)` at the cycle's sample times.
#[derive(Clone, Debug)]
pub struct Cycle {
    /// Name (e.g. `wltc3b`).
    pub name: String,
    /// `(t_s, v_m_s)` points.
    pub points: Vec<(f64, f64)>,
}

#[derive(Deserialize)]
struct CycleRow {
    time_s: f64,
    speed_kmh: f64,
}

impl Cycle {
    /// The cycle driven `n` times back to back (`n ≥ 1`; the name gets `×n`): long enough to
    /// heat the motor.
    pub fn repeated(&self, n: usize) -> Cycle {
        let n = n.max(1);
        let period = self.points.last().map_or(0.0, |p| p.0);
        let mut points = Vec::with_capacity(self.points.len() * n);
        for k in 0..n {
            let shift = period * k as f64;
            let start = usize::from(k > 0); // the shared end/start point once
            points.extend(
                self.points[start.min(self.points.len())..]
                    .iter()
                    .map(|&(t, v)| (t + shift, v)),
            );
        }
        let name = if n > 1 {
            format!("{}x{n}", self.name)
        } else {
            self.name.clone()
        };
        Cycle { name, points }
    }

    /// Read a `time_s,speed_kmh` CSV.
    pub fn load(name: &str, path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.into(),
            source,
        })?;
        Cycle::parse(name, &text, path)
    }

    /// Parse `time_s,speed_kmh` CSV text; `origin` names it in errors.
    pub fn parse(name: &str, text: &str, origin: &Path) -> Result<Self, Error> {
        let bad = |message: String| Error::Data {
            path: origin.into(),
            message,
        };
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let mut points = Vec::new();
        for (k, row) in r.deserialize::<CycleRow>().enumerate() {
            let row = row.map_err(|e| bad(format!("line {}: {e}", k + 2)))?;
            if !(row.time_s.is_finite() && row.speed_kmh.is_finite() && row.speed_kmh >= 0.0) {
                return Err(bad(format!("line {}: bad values", k + 2)));
            }
            points.push((row.time_s, row.speed_kmh / 3.6));
        }
        if points.len() < 2 || points.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(bad("need at least 2 rows with increasing time".into()));
        }
        Ok(Cycle {
            name: name.into(),
            points,
        })
    }

    /// Duration (s).
    pub fn duration_s(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.0)
    }

    /// Reference speed (m/s) and acceleration (m/s²) at `t_s`.
    pub fn reference(&self, t_s: f64) -> (f64, f64) {
        let v = interpolate(&self.points, t_s);
        let k = self
            .points
            .partition_point(|p| p.0 <= t_s)
            .min(self.points.len() - 1)
            .max(1);
        let (a, b) = (self.points[k - 1], self.points[k]);
        (v, (b.1 - a.1) / (b.0 - a.0))
    }

    /// Distance (km) by the trapezoid rule.
    pub fn distance_km(&self) -> f64 {
        self.points
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum::<f64>()
            / 1000.0
    }
}

/// Vehicle parameters (`data/vehicle_fcev.toml`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle {
    /// Test mass (kg).
    pub mass_kg: f64,
    /// Rotating-inertia factor (effective mass = factor · mass).
    pub inertia_factor: f64,
    /// Road load `A + B·v + C·v²` (N, v in m/s).
    pub road_a_n: f64,
    /// B coefficient (N/(m/s)).
    pub road_b: f64,
    /// C coefficient (N/(m/s)²).
    pub road_c: f64,
    /// Gear ratio over wheel radius (1/m): motor rad/s per m/s.
    pub gear_over_radius: f64,
    /// Driveline efficiency.
    pub gear_efficiency: f64,
    /// Dynamic wheel radius (m), if the file gives it (needed to change the gear ratio).
    pub wheel_radius_m: Option<f64>,
}

#[derive(Deserialize)]
struct VehicleFile {
    vehicle: VehSec,
    road_load_epa: RoadSec,
    driveline: DriveSec,
}
#[derive(Deserialize)]
struct VehSec {
    test_mass_kg: f64,
    rot_inertia_factor: f64,
}
#[derive(Deserialize)]
#[allow(non_snake_case)]
struct RoadSec {
    A_N: f64,
    B_N_per_mps: f64,
    C_N_per_mps2: f64,
}
#[derive(Deserialize)]
struct DriveSec {
    gear_over_radius_per_m: f64,
    gear_efficiency: f64,
    wheel_radius_m: Option<f64>,
}

impl Vehicle {
    /// Read `vehicle_fcev.toml`.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.into(),
            source,
        })?;
        Vehicle::parse(&text, path)
    }

    /// Parse vehicle TOML text (the layout of `data/vehicle_fcev.toml`); `origin` names it
    /// in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let f: VehicleFile = toml::from_str(text).map_err(|e| Error::Data {
            path: origin.into(),
            message: e.to_string(),
        })?;
        Ok(Vehicle {
            mass_kg: f.vehicle.test_mass_kg,
            inertia_factor: f.vehicle.rot_inertia_factor,
            road_a_n: f.road_load_epa.A_N,
            road_b: f.road_load_epa.B_N_per_mps,
            road_c: f.road_load_epa.C_N_per_mps2,
            gear_over_radius: f.driveline.gear_over_radius_per_m,
            gear_efficiency: f.driveline.gear_efficiency,
            wheel_radius_m: f.driveline.wheel_radius_m,
        })
    }

    /// The same vehicle with the reducer's ratio `gear_ratio` (motor speed over wheel speed):
    /// `gear_over_radius = gear_ratio / wheel_radius_m`. An error when the ratio is not
    /// finite and positive or the vehicle file gives no `wheel_radius_m`.
    pub fn with_gear_ratio(self, gear_ratio: f64) -> Result<Self, Error> {
        if !(gear_ratio.is_finite() && gear_ratio > 0.0) {
            return Err(Error::Input {
                message: format!("`gear_ratio` must be finite and > 0 (got {gear_ratio})"),
            });
        }
        let r = self.wheel_radius_m.ok_or_else(|| Error::Input {
            message: "`gear_ratio` needs `wheel_radius_m` in the vehicle file's [driveline]".into(),
        })?;
        Ok(Vehicle {
            gear_over_radius: gear_ratio / r,
            ..self
        })
    }

    /// Road load (N) at speed `v` (m/s); zero at standstill.
    pub fn road_load_n(&self, v: f64) -> f64 {
        if v > 0.01 {
            self.road_a_n + self.road_b * v + self.road_c * v * v
        } else {
            0.0
        }
    }

    /// Motor torque (N·m) that gives wheel force `f_n`, through the driveline losses.
    pub fn motor_torque_for(&self, f_n: f64) -> f64 {
        let t = f_n / self.gear_over_radius;
        if t >= 0.0 {
            t / self.gear_efficiency
        } else {
            t * self.gear_efficiency
        }
    }

    /// Wheel force (N) from motor shaft torque `t_nm`.
    pub fn wheel_force(&self, t_nm: f64) -> f64 {
        let f = t_nm * self.gear_over_radius;
        if f >= 0.0 {
            f * self.gear_efficiency
        } else {
            f / self.gear_efficiency
        }
    }
}

/// The vehicle's state with its driver.
#[derive(Clone, Debug)]
pub struct VehicleSim {
    /// Parameters.
    pub vehicle: Vehicle,
    /// The trace.
    pub cycle: Cycle,
    /// Speed (m/s).
    pub speed_m_s: f64,
    integral: f64,
    /// Last wheel-force demand (N).
    pub force_demand_n: f64,
    /// Motor torque (N·m) the trace itself needs (feed-forward of its acceleration and road
    /// load, no feedback): the demand counted when it is beyond the envelope.
    pub trace_torque_nm: f64,
}

impl VehicleSim {
    /// At rest at the start of `cycle`.
    pub fn new(vehicle: Vehicle, cycle: Cycle) -> Self {
        VehicleSim {
            vehicle,
            cycle,
            speed_m_s: 0.0,
            integral: 0.0,
            force_demand_n: 0.0,
            trace_torque_nm: 0.0,
        }
    }

    /// Motor speed (rpm).
    pub fn motor_rpm(&self) -> f64 {
        self.speed_m_s * self.vehicle.gear_over_radius * 30.0 / std::f64::consts::PI
    }

    /// The driver: motor torque command (N·m) at `t_s` (feed-forward of the trace's
    /// acceleration and road load, PI on the speed error), updated every `dt_s`.
    pub fn torque_command(&mut self, t_s: f64, dt_s: f64) -> f64 {
        let (v_ref, a_ref) = self.cycle.reference(t_s);
        let m = self.vehicle.mass_kg * self.vehicle.inertia_factor;
        let e = v_ref - self.speed_m_s;
        self.integral = (self.integral + e * dt_s).clamp(-2.0, 2.0);
        let f_trace = m * a_ref + self.vehicle.road_load_n(v_ref);
        self.trace_torque_nm = if v_ref > 0.0 {
            self.vehicle.motor_torque_for(f_trace)
        } else {
            0.0
        };
        let f = f_trace + m * (2.0 * e + 0.5 * self.integral);
        self.force_demand_n = if v_ref <= 0.0 && self.speed_m_s < 0.05 {
            0.0
        } else {
            f
        };
        self.vehicle.motor_torque_for(self.force_demand_n)
    }

    /// Advance by `dt_s` under motor shaft torque `t_shaft_nm`; friction brakes supply any
    /// braking force demanded beyond the motor's. Returns the brake power (W, ≥ 0).
    pub fn step(&mut self, t_shaft_nm: f64, dt_s: f64) -> f64 {
        let f_motor = self.vehicle.wheel_force(t_shaft_nm);
        let brake = if self.force_demand_n < 0.0 {
            (self.force_demand_n - f_motor).min(0.0)
        } else {
            0.0
        };
        let m = self.vehicle.mass_kg * self.vehicle.inertia_factor;
        let f = f_motor + brake - self.vehicle.road_load_n(self.speed_m_s);
        self.speed_m_s = (self.speed_m_s + f / m * dt_s).max(0.0);
        -brake * self.speed_m_s
    }
}

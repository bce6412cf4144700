//! A motor described by a flux map ([`crate::fluxmap::FluxMap`]) plus the constants a map
//! does not hold: poles, winding resistance, current and voltage limits, speed range and the
//! iron-loss scaling. It is the second [`MachineModel`].
//!
//! Iron loss at mechanical speed n (rpm), interpolated over (id, iq):
//! * with loss maps at `loss_ref_rpm`:
//!   `p_hyst·(n/n_ref)^hyst_exponent + p_eddy·(n/n_ref)^eddy_exponent + p_magnet·(n/n_ref)^magnet_exponent`;
//! * without: eq. 7 on the map's flux, `c_fe·|ω|^γ·(ψd² + ψq²)`.
//!
//! Stray loss `c_str·ω²·|i|²` (eq. 8) and copper loss `1.5·rs·|i|²` as for the paper's motor.
use crate::conventions::{electrical_rad_s_per_rpm, electrical_speed_rad_s, vmax_from_vdc};
use crate::error::FluxMapError;
use crate::fluxmap::FluxMap;
use crate::loss::LossBreakdown;
use crate::model::MachineModel;
use crate::params::VoltageModel;
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// How the iron loss scales with speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IronLoss {
    /// The map's loss columns, measured at `ref_rpm`, each scaled by `(n/ref_rpm)^exponent`.
    Maps {
        /// Speed of the loss columns (rpm).
        ref_rpm: f64,
        /// Exponents of hysteresis, eddy-current and magnet loss.
        exponents: [f64; 3],
    },
    /// Eq. 7 on the map's flux: `c_fe·|ω|^γ·|ψ|²`.
    Steinmetz {
        /// Coefficient (W/(Wb²·(rad/s)^γ)).
        c_fe: f64,
        /// Speed exponent γ.
        gamma: f64,
    },
}

/// The constants of a flux-map motor (SI, peak amplitudes; see [`crate::conventions`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxMapParams {
    /// Number of poles.
    pub poles: u32,
    /// Phase resistance (Ω).
    pub rs: f64,
    /// Peak current limit (A).
    pub i_max: f64,
    /// Largest DC-link voltage (V).
    pub vdc: f64,
    /// Maximum mechanical speed (rpm).
    pub rpm_max: f64,
    /// Stray-loss coefficient (eq. 8).
    pub c_str: f64,
    /// Iron-loss model.
    pub iron: IronLoss,
    /// Voltage model of the voltage limit.
    pub voltage_model: VoltageModel,
}

/// A validated flux-map motor.
#[derive(Clone, Copy, Debug)]
pub struct FluxMapMotor<'a> {
    map: FluxMap<'a>,
    p: FluxMapParams,
}

fn positive(name: &'static str, value: f64) -> Result<(), FluxMapError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FluxMapError::BadParameter { name, value })
    }
}

impl<'a> FluxMapMotor<'a> {
    /// Validate: positive finite constants, an even pole count, a loss model that matches the
    /// map (loss maps need loss columns), and the control's half circle (id ∈ [−Imax, 0],
    /// iq ∈ [−Imax, Imax]) inside the map.
    pub fn new(map: FluxMap<'a>, p: FluxMapParams) -> Result<Self, FluxMapError> {
        if p.poles < 2 || !p.poles.is_multiple_of(2) {
            return Err(FluxMapError::BadParameter {
                name: "poles",
                value: f64::from(p.poles),
            });
        }
        for (name, v) in [
            ("rs", p.rs),
            ("i_max", p.i_max),
            ("vdc", p.vdc),
            ("rpm_max", p.rpm_max),
        ] {
            positive(name, v)?;
        }
        if !(p.c_str.is_finite() && p.c_str >= 0.0) {
            return Err(FluxMapError::BadParameter {
                name: "c_str",
                value: p.c_str,
            });
        }
        match p.iron {
            IronLoss::Maps { ref_rpm, exponents } => {
                positive("loss_ref_rpm", ref_rpm)?;
                for (name, e) in ["hyst_exponent", "eddy_exponent", "magnet_exponent"]
                    .into_iter()
                    .zip(exponents)
                {
                    positive(name, e)?;
                }
                if !map.has_losses() {
                    return Err(FluxMapError::BadParameter {
                        name: "loss_ref_rpm",
                        value: ref_rpm,
                    });
                }
            }
            IronLoss::Steinmetz { c_fe, gamma } => {
                if !(c_fe.is_finite() && c_fe >= 0.0) {
                    return Err(FluxMapError::BadParameter {
                        name: "c_fe",
                        value: c_fe,
                    });
                }
                positive("gamma", gamma)?;
            }
        }
        let (id, iq) = (map.id_axis(), map.iq_axis());
        let inside = id[0] <= -p.i_max
            && id[id.len() - 1] >= 0.0
            && iq[0] <= -p.i_max
            && iq[iq.len() - 1] >= p.i_max;
        if !inside {
            return Err(FluxMapError::CircleOutsideMap { i_max: p.i_max });
        }
        Ok(FluxMapMotor { map, p })
    }

    /// The constants.
    pub fn params(&self) -> &FluxMapParams {
        &self.p
    }

    /// The map.
    pub fn map(&self) -> &FluxMap<'a> {
        &self.map
    }

    /// Electrical speed (rad/s) at `speed_rpm`.
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        electrical_speed_rad_s(speed_rpm, self.p.poles)
    }

    /// Largest peak phase voltage `Vdc/√3` (V).
    pub fn vmax(&self, vdc: f64) -> f64 {
        vmax_from_vdc(vdc)
    }

    /// Torque constant `(3/2)·(p/2)` of `T = (3/2)(p/2)(ψd·iq − ψq·id)`.
    pub fn torque_const(&self) -> f64 {
        crate::conventions::torque_const(self.p.poles)
    }

    /// Torque (N·m) and `∂T/∂iq` at `(id, iq)`.
    pub fn torque_and_slope(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        let (d, q) = self.map.flux(id_a, iq_a);
        let k = self.torque_const();
        (
            k * (d.value * iq_a - q.value * id_a),
            k * (d.d_iq * iq_a + d.value - q.d_iq * id_a),
        )
    }

    /// `vd² + vq²` (V²) at electrical speed `omega`.
    pub fn voltage_sq(&self, id_a: f64, iq_a: f64, omega: f64) -> f64 {
        let (vd, vq) = self.voltage_v(id_a, iq_a, omega);
        vd * vd + vq * vq
    }
}

impl MachineModel for FluxMapMotor<'_> {
    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        let (d, q) = self.map.flux(id_a, iq_a);
        (d.value, q.value)
    }

    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64 {
        self.torque_and_slope(id_a, iq_a).0
    }

    fn voltage_v(&self, id_a: f64, iq_a: f64, omega: f64) -> (f64, f64) {
        let (d, q) = self.flux_wb(id_a, iq_a);
        let (mut vd, mut vq) = (-omega * q, omega * d);
        if self.p.voltage_model == VoltageModel::WithOhmicDrop {
            vd += self.p.rs * id_a;
            vq += self.p.rs * iq_a;
        }
        (vd, vq)
    }

    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        let i2 = id_a * id_a + iq_a * iq_a;
        let copper_w = 1.5 * self.p.rs * i2;
        let iron_w = match self.p.iron {
            IronLoss::Maps { ref_rpm, exponents } => {
                let n = omega.abs() / electrical_rad_s_per_rpm(self.p.poles);
                let ratio = n / ref_rpm;
                let maps = self.map.losses_w(id_a, iq_a);
                (0..3)
                    .map(|k| maps[k].max(0.0) * ratio.powf(exponents[k]))
                    .sum()
            }
            IronLoss::Steinmetz { c_fe, gamma } => {
                let (d, q) = self.flux_wb(id_a, iq_a);
                c_fe * omega.abs().powf(gamma) * (d * d + q * q)
            }
        };
        let stray_w = self.p.c_str * omega * omega * i2;
        LossBreakdown {
            copper_w,
            iron_w,
            stray_w,
            total_w: copper_w + iron_w + stray_w,
        }
    }

    fn i_max_a(&self) -> f64 {
        self.p.i_max
    }
}

//! A motor described by a flux map ([`crate::fluxmap::map::FluxMap`]) plus the constants a map
//! does not hold: poles, winding resistance, current and voltage limits, speed range and the
//! iron-loss scaling. It is the second [`crate::MachineModel`] (implemented with its solver,
//! [`crate::fluxmap::solver`]).
//!
//! Iron loss at mechanical speed n (rpm), interpolated over (id, iq):
//! * with loss maps at `loss_ref_rpm`:
//!   `p_hyst·(n/n_ref)^hyst_exponent + p_eddy·(n/n_ref)^eddy_exponent + p_magnet·(n/n_ref)^magnet_exponent`;
//! * without: eq. 7 on the map's flux, `c_fe·|ω|^γ·(ψd² + ψq²)`.
//!
//! Stray loss `c_str·ω²·|i|²` (eq. 8) and copper loss `1.5·rs·|i|²` as for the paper's motor.
use crate::conventions::electrical_rad_s_per_rpm;
use crate::error::FluxMapError;
use crate::fluxmap::map::FluxMap;
use crate::fluxmap::params::{FluxMapParam, FluxMapParams, IronLoss};
use crate::operating_point::LossBreakdown;
#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

/// A validated flux-map motor.
#[derive(Clone, Copy, Debug)]
pub struct FluxMapMotor<'a> {
    map: FluxMap<'a>,
    p: FluxMapParams,
    /// [`FluxMap::halves_mirror_images`], found once.
    mirrored_halves: bool,
}

impl<'a> FluxMapMotor<'a> {
    /// Validate: every parameter of [`FluxMapParam`] against its rule, a loss model that
    /// matches the map (loss maps need loss columns), and the control's half circle
    /// (id ∈ [−Imax, 0], iq ∈ [−Imax, Imax]) inside the map.
    pub fn new(map: FluxMap<'a>, p: FluxMapParams) -> Result<Self, FluxMapError> {
        for &param in FluxMapParam::ALL {
            if let Some(value) = p.get(param).filter(|&v| !param.rule().admits(v)) {
                return Err(FluxMapError::BadParameter {
                    name: param.name(),
                    value,
                    rule: param.rule(),
                });
            }
        }
        if matches!(p.iron, IronLoss::Maps { .. }) && !map.has_losses() {
            return Err(FluxMapError::ParameterNotForThisMap {
                name: "loss_ref_rpm",
                has_losses: false,
            });
        }
        let (id, iq) = (map.id_axis(), map.iq_axis());
        let inside = id[0] <= -p.drive.i_max
            && id[id.len() - 1] >= 0.0
            && iq[0] <= -p.drive.i_max
            && iq[iq.len() - 1] >= p.drive.i_max;
        if !inside {
            return Err(FluxMapError::CircleOutsideMap {
                i_max: p.drive.i_max,
            });
        }
        let mirrored_halves = map.halves_mirror_images();
        Ok(FluxMapMotor {
            map,
            p,
            mirrored_halves,
        })
    }

    /// Whether the map's `iq < 0` half is the mirror image of its `iq > 0` half; if not, the
    /// solver solves negative torques on the `iq < 0` half as measured.
    pub fn halves_mirrored(&self) -> bool {
        self.mirrored_halves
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
        self.p.drive.omega(speed_rpm)
    }

    /// Largest peak phase voltage `Vdc/√3` (V).
    pub fn vmax(&self, vdc: f64) -> f64 {
        self.p.drive.vmax(vdc)
    }

    /// Flux linkages `(ψd, ψq)` (Wb) of the map at `(id, iq)` (A).
    pub fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        let (d, q) = self.map.flux(id_a, iq_a);
        (d.value, q.value)
    }

    /// Steady-state dq voltages (V) at electrical speed `omega` ([`crate::DriveParams::voltage_v`]
    /// on the map's flux).
    pub fn voltage_v(&self, id_a: f64, iq_a: f64, omega: f64) -> (f64, f64) {
        self.p
            .drive
            .voltage_v(self.flux_wb(id_a, iq_a), id_a, iq_a, omega)
    }

    /// Loss breakdown (W) at electrical speed `omega` (rad/s): copper and stray as eqs. 6
    /// and 8, iron from the loss maps or eq. 7 on the map's flux (see the module doc).
    pub fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        let (copper_w, stray_w) = self.p.drive.copper_and_stray_w(id_a, iq_a, omega);
        let iron_w = match self.p.iron {
            IronLoss::Maps { ref_rpm, exponents } => {
                let n = omega.abs() / electrical_rad_s_per_rpm(self.p.drive.poles);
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
        LossBreakdown {
            copper_w,
            iron_w,
            stray_w,
            total_w: copper_w + iron_w + stray_w,
        }
    }

    /// Torque constant `(3/2)·(p/2)` of `T = (3/2)(p/2)(ψd·iq − ψq·id)`.
    pub fn torque_const(&self) -> f64 {
        crate::conventions::torque_const(self.p.drive.poles)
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

//! The two kinds of motor behind `lmc.Motor`: constant parameters (the paper's model) or a
//! flux map. Every solver call dispatches here, so the Python methods are the same for both.
use std::sync::Arc;

use lmc_core::envelope::EnvelopePoint;
use lmc_core::{LossBreakdown, MachineModel, Motor, OperatingPoint, SolveError, fluxmap_solver};
use lmc_io::NamedFluxMapMotor;

/// A motor of either kind (cheap to clone).
#[derive(Clone, Debug)]
pub enum Kind {
    /// Constant Ld, Lq, ψm.
    Constant(Motor),
    /// A flux map, shared.
    FluxMap(Arc<NamedFluxMapMotor>),
}

impl Kind {
    /// `"constant"` or `"flux-map"`.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Constant(_) => "constant",
            Kind::FluxMap(_) => "flux-map",
        }
    }

    /// The DC-link voltage the motor's tables are made for (V).
    pub fn vdc(&self) -> f64 {
        match self {
            Kind::Constant(m) => m.params().vdc,
            Kind::FluxMap(m) => m.params().vdc,
        }
    }

    /// Electrical speed (rad/s).
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        match self {
            Kind::Constant(m) => m.omega(speed_rpm),
            Kind::FluxMap(m) => m.motor().omega(speed_rpm),
        }
    }

    /// The loss-minimizing operating point.
    pub fn optimal_current(&self, t: f64, s: f64, v: f64) -> Result<OperatingPoint, SolveError> {
        match self {
            Kind::Constant(m) => m.optimal_current(t, s, v),
            Kind::FluxMap(m) => fluxmap_solver::optimal_current(m.motor(), t, s, v),
        }
    }

    /// The maximum-torque point.
    pub fn max_torque(&self, s: f64, v: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        match self {
            Kind::Constant(m) => m.max_torque(s, v),
            Kind::FluxMap(m) => fluxmap_solver::max_torque(m.motor(), s, v),
        }
    }

    /// Loss breakdown at `(id, iq)` and electrical speed `omega`.
    pub fn loss(&self, id: f64, iq: f64, omega: f64) -> LossBreakdown {
        match self {
            Kind::Constant(m) => m.loss(id, iq, omega),
            Kind::FluxMap(m) => MachineModel::loss(m.motor(), id, iq, omega),
        }
    }

    /// Flux linkages (Wb).
    pub fn flux_wb(&self, id: f64, iq: f64) -> (f64, f64) {
        match self {
            Kind::Constant(m) => m.flux_wb(id, iq),
            Kind::FluxMap(m) => m.motor().flux_wb(id, iq),
        }
    }

    /// Torque (N·m).
    pub fn torque_nm(&self, id: f64, iq: f64) -> f64 {
        match self {
            Kind::Constant(m) => m.torque_nm(id, iq),
            Kind::FluxMap(m) => m.motor().torque_nm(id, iq),
        }
    }

    /// MTPA with exact field weakening: the least-current point of the torque curve within
    /// both limits, if any.
    pub fn mtpa_field_weakening(&self, t: f64, s: f64, v: f64) -> Option<(f64, f64)> {
        match self {
            Kind::Constant(m) => {
                let copper = Motor::new(lmc_core::MotorParams {
                    c_fe: 0.0,
                    c_str: 0.0,
                    ..*m.params()
                })
                .ok()?;
                let op = copper.optimal_current(t, s, v).ok()?;
                (!op.derated).then_some((op.id_a, op.iq_a))
            }
            Kind::FluxMap(m) => fluxmap_solver::mtpa_field_weakening(m.motor(), t, s, v),
        }
    }

    /// MTPA `(id, iq)` for `torque_nm`, if within the current limit.
    pub fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)> {
        match self {
            Kind::Constant(m) => {
                let mach = m.machine();
                let id = lmc_core::quartic::mtpa_id(&mach, torque_nm);
                Some((id, mach.iq_for_torque(torque_nm, id)))
            }
            Kind::FluxMap(m) => fluxmap_solver::mtpa(m.motor(), torque_nm),
        }
    }
}

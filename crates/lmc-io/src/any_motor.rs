//! A motor of either kind — constant parameters (the paper's model) or a flux map — behind
//! one set of solver calls, so `lmc.Motor` and the simulator treat both the same.
use std::sync::Arc;

use crate::{Error, MotorSpec, NamedFluxMapMotor};
use lmc_core::envelope::EnvelopePoint;
use lmc_core::{LossBreakdown, MachineModel, Motor, OperatingPoint, SolveError, fluxmap_solver};

/// A motor of either kind (cheap to clone).
#[derive(Clone, Debug)]
pub enum AnyMotor {
    /// Constant Ld, Lq, ψm.
    Constant(Motor),
    /// A flux map, shared.
    FluxMap(Arc<NamedFluxMapMotor>),
}

/// `(ψd, ψq)` (Wb) and the incremental inductances `∂ψ/∂i` (H), row-major
/// `[[∂ψd/∂id, ∂ψd/∂iq], [∂ψq/∂id, ∂ψq/∂iq]]`.
pub type FluxAndInductance = ([f64; 2], [[f64; 2]; 2]);

impl From<MotorSpec> for AnyMotor {
    fn from(spec: MotorSpec) -> Self {
        match spec {
            MotorSpec::Constant(m) => AnyMotor::Constant(m.motor),
            MotorSpec::FluxMap(m) => AnyMotor::FluxMap(Arc::new(m)),
        }
    }
}

impl AnyMotor {
    /// Number of poles.
    pub fn poles(&self) -> u32 {
        match self {
            AnyMotor::Constant(m) => m.params().poles,
            AnyMotor::FluxMap(m) => m.params().poles,
        }
    }

    /// Phase resistance (Ω).
    pub fn rs(&self) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.params().rs,
            AnyMotor::FluxMap(m) => m.params().rs,
        }
    }

    /// Peak current limit (A).
    pub fn i_max(&self) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.params().i_max,
            AnyMotor::FluxMap(m) => m.params().i_max,
        }
    }

    /// Maximum mechanical speed (rpm).
    pub fn rpm_max(&self) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.params().rpm_max,
            AnyMotor::FluxMap(m) => m.params().rpm_max,
        }
    }

    /// The same motor made for the largest DC-link voltage `vdc` (V).
    pub fn with_vdc(&self, vdc: f64) -> Result<AnyMotor, Error> {
        self.with_params(|c| c.vdc = vdc, |f| f.vdc = vdc)
    }

    /// The same motor without iron and stray loss: its loss-minimizing table is MTPA with
    /// exact field weakening (least current within both limits).
    pub fn copper_only(&self) -> Result<AnyMotor, Error> {
        self.with_params(
            |c| {
                c.c_fe = 0.0;
                c.c_str = 0.0;
            },
            |f| {
                f.c_str = 0.0;
                f.iron = lmc_core::fluxmap_motor::IronLoss::Steinmetz {
                    c_fe: 0.0,
                    gamma: 1.0,
                };
            },
        )
    }

    fn with_params(
        &self,
        constant: impl FnOnce(&mut lmc_core::MotorParams),
        flux_map: impl FnOnce(&mut lmc_core::fluxmap_motor::FluxMapParams),
    ) -> Result<AnyMotor, Error> {
        Ok(match self {
            AnyMotor::Constant(m) => {
                let mut p = *m.params();
                constant(&mut p);
                AnyMotor::Constant(Motor::new(p).map_err(|source| Error::Param {
                    path: "<motor>".into(),
                    source,
                })?)
            }
            AnyMotor::FluxMap(m) => {
                let mut p = m.params();
                flux_map(&mut p);
                AnyMotor::FluxMap(Arc::new(NamedFluxMapMotor::new(
                    m.name.clone(),
                    m.csv_path.clone(),
                    m.map().clone(),
                    p,
                )?))
            }
        })
    }

    /// Flux linkages and incremental inductances at `(id, iq)`; constant `Ld`, `Lq` for the
    /// paper's model.
    pub fn flux_and_inductance(&self, id: f64, iq: f64) -> FluxAndInductance {
        match self {
            AnyMotor::Constant(m) => {
                let p = m.params();
                let (d, q) = m.flux_wb(id, iq);
                ([d, q], [[p.ld, 0.0], [0.0, p.lq]])
            }
            AnyMotor::FluxMap(m) => {
                let (d, q) = m.motor().map().flux(id, iq);
                ([d.value, q.value], [[d.d_id, d.d_iq], [q.d_id, q.d_iq]])
            }
        }
    }

    /// The machine model (flux, torque, voltage, loss).
    pub fn model(&self) -> &dyn MachineModel {
        match self {
            AnyMotor::Constant(m) => m,
            AnyMotor::FluxMap(m) => m.motor(),
        }
    }

    /// `"constant"` or `"flux-map"`.
    pub fn name(&self) -> &'static str {
        match self {
            AnyMotor::Constant(_) => "constant",
            AnyMotor::FluxMap(_) => "flux-map",
        }
    }

    /// The DC-link voltage the motor's tables are made for (V).
    pub fn vdc(&self) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.params().vdc,
            AnyMotor::FluxMap(m) => m.params().vdc,
        }
    }

    /// Electrical speed (rad/s).
    pub fn omega(&self, speed_rpm: f64) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.omega(speed_rpm),
            AnyMotor::FluxMap(m) => m.motor().omega(speed_rpm),
        }
    }

    /// The loss-minimizing operating point.
    pub fn optimal_current(&self, t: f64, s: f64, v: f64) -> Result<OperatingPoint, SolveError> {
        match self {
            AnyMotor::Constant(m) => m.optimal_current(t, s, v),
            AnyMotor::FluxMap(m) => fluxmap_solver::optimal_current(m.motor(), t, s, v),
        }
    }

    /// The maximum-torque point.
    pub fn max_torque(&self, s: f64, v: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        match self {
            AnyMotor::Constant(m) => m.max_torque(s, v),
            AnyMotor::FluxMap(m) => fluxmap_solver::max_torque(m.motor(), s, v),
        }
    }

    /// Loss breakdown at `(id, iq)` and electrical speed `omega`.
    pub fn loss(&self, id: f64, iq: f64, omega: f64) -> LossBreakdown {
        match self {
            AnyMotor::Constant(m) => m.loss(id, iq, omega),
            AnyMotor::FluxMap(m) => MachineModel::loss(m.motor(), id, iq, omega),
        }
    }

    /// Flux linkages (Wb).
    pub fn flux_wb(&self, id: f64, iq: f64) -> (f64, f64) {
        match self {
            AnyMotor::Constant(m) => m.flux_wb(id, iq),
            AnyMotor::FluxMap(m) => m.motor().flux_wb(id, iq),
        }
    }

    /// Torque (N·m).
    pub fn torque_nm(&self, id: f64, iq: f64) -> f64 {
        match self {
            AnyMotor::Constant(m) => m.torque_nm(id, iq),
            AnyMotor::FluxMap(m) => m.motor().torque_nm(id, iq),
        }
    }

    /// MTPA with exact field weakening: the least-current point of the torque curve within
    /// both limits, if any.
    pub fn mtpa_field_weakening(&self, t: f64, s: f64, v: f64) -> Option<(f64, f64)> {
        match self {
            AnyMotor::Constant(_) => {
                let op = self.copper_only().ok()?.optimal_current(t, s, v).ok()?;
                (!op.derated).then_some((op.id_a, op.iq_a))
            }
            AnyMotor::FluxMap(m) => fluxmap_solver::mtpa_field_weakening(m.motor(), t, s, v),
        }
    }

    /// MTPA `(id, iq)` for `torque_nm`, if within the current limit.
    pub fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)> {
        match self {
            AnyMotor::Constant(m) => {
                let mach = m.machine();
                let id = lmc_core::quartic::mtpa_id(&mach, torque_nm);
                Some((id, mach.iq_for_torque(torque_nm, id)))
            }
            AnyMotor::FluxMap(m) => fluxmap_solver::mtpa(m.motor(), torque_nm),
        }
    }
}

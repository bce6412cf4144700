//! A motor of either kind — constant parameters (the paper's model) or a flux map — behind
//! one set of solver calls, so `lmc.Motor` and the simulator treat both the same.
use std::sync::Arc;

use crate::{Error, MotorSpec, NamedFluxMapMotor};
use lmc_core::model::FluxAndInductance;
use lmc_core::operating_point::{EnvelopePoint, OperatingPoint};
use lmc_core::{DriveParams, LossBreakdown, MachineModel, Motor, SolveError};

/// A motor of either kind (cheap to clone). It is a [`MachineModel`] itself:
/// `motor.optimal_current(..)`, `motor.drive().vdc`, … whatever the kind.
#[derive(Clone, Debug)]
pub enum AnyMotor {
    /// Constant Ld, Lq, ψm.
    Constant(Motor),
    /// A flux map, shared.
    FluxMap(Arc<NamedFluxMapMotor>),
}

impl From<MotorSpec> for AnyMotor {
    fn from(spec: MotorSpec) -> Self {
        match spec {
            MotorSpec::Constant(m) => AnyMotor::Constant(m.motor),
            MotorSpec::FluxMap(m) => AnyMotor::FluxMap(Arc::new(m)),
        }
    }
}

impl AnyMotor {
    /// The same motor made for the largest DC-link voltage `vdc` (V).
    pub fn with_vdc(&self, vdc: f64) -> Result<AnyMotor, Error> {
        self.with_params(|c| c.drive.vdc = vdc, |f| f.drive.vdc = vdc)
    }

    /// The same motor without iron and stray loss: its loss-minimizing table is MTPA with
    /// exact field weakening (least current within both limits).
    pub fn copper_only(&self) -> Result<AnyMotor, Error> {
        self.with_params(
            |c| {
                c.c_fe = 0.0;
                c.drive.c_str = 0.0;
            },
            |f| {
                f.drive.c_str = 0.0;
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

    /// The machine (its drive constants, physics and solvers) behind the seam.
    pub fn model(&self) -> &dyn MachineModel {
        match self {
            AnyMotor::Constant(m) => m,
            AnyMotor::FluxMap(m) => m.motor(),
        }
    }

    /// `"constant"` or `"flux-map"`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            AnyMotor::Constant(_) => "constant",
            AnyMotor::FluxMap(_) => "flux-map",
        }
    }
}

/// Either kind through the seam: every call goes to the machine behind [`AnyMotor::model`].
impl MachineModel for AnyMotor {
    fn drive(&self) -> &DriveParams {
        self.model().drive()
    }

    fn flux_wb(&self, id_a: f64, iq_a: f64) -> (f64, f64) {
        self.model().flux_wb(id_a, iq_a)
    }

    fn flux_and_inductance(&self, id_a: f64, iq_a: f64) -> FluxAndInductance {
        self.model().flux_and_inductance(id_a, iq_a)
    }

    fn torque_nm(&self, id_a: f64, iq_a: f64) -> f64 {
        self.model().torque_nm(id_a, iq_a)
    }

    fn loss(&self, id_a: f64, iq_a: f64, omega: f64) -> LossBreakdown {
        self.model().loss(id_a, iq_a, omega)
    }

    fn optimal_current(
        &self,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<OperatingPoint, SolveError> {
        self.model().optimal_current(torque_nm, speed_rpm, vdc)
    }

    fn max_torque(&self, speed_rpm: f64, vdc: f64) -> Result<EnvelopePoint<f64>, SolveError> {
        self.model().max_torque(speed_rpm, vdc)
    }

    fn mtpa(&self, torque_nm: f64) -> Option<(f64, f64)> {
        self.model().mtpa(torque_nm)
    }

    fn mtpa_field_weakening(&self, torque_nm: f64, speed_rpm: f64, vdc: f64) -> Option<(f64, f64)> {
        self.model().mtpa_field_weakening(torque_nm, speed_rpm, vdc)
    }
}

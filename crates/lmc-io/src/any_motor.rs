//! A motor of either kind — constant parameters (the paper's model) or a flux map — with its
//! name, behind the machine seam, so `tablegen`, the simulator and `lmc.Motor` treat both the
//! same; what a motor file of either kind reads into.
use std::sync::Arc;

use crate::{Error, NamedFluxMapMotor, NamedMotor};
use lmc_core::model::FluxAndInductance;
use lmc_core::operating_point::{EnvelopePoint, OperatingPoint};
use lmc_core::{AtTemperature, DriveParams, LossBreakdown, MachineModel, Motor, SolveError};

/// A motor of either kind (cheap to clone). It is a [`MachineModel`] itself:
/// `motor.optimal_current(..)`, `motor.drive().vdc`, … whatever the kind.
#[derive(Clone, Debug)]
pub enum AnyMotor {
    /// Constant Ld, Lq, ψm, with its name (boxed: the flux-map variant is a pointer).
    Constant(Box<NamedMotor>),
    /// A flux map with its name, shared.
    FluxMap(Arc<NamedFluxMapMotor>),
}

/// An unnamed constant-parameter motor (named `custom`).
impl From<Motor> for AnyMotor {
    fn from(motor: Motor) -> Self {
        AnyMotor::Constant(Box::new(NamedMotor {
            name: "custom".into(),
            motor,
            thermal: None,
        }))
    }
}

impl From<NamedMotor> for AnyMotor {
    fn from(m: NamedMotor) -> Self {
        AnyMotor::Constant(Box::new(m))
    }
}

impl AnyMotor {
    /// Whether the motor's flux depends on the magnet temperature (a constant motor with
    /// `psi_m_temp_coeff`, a flux-map motor with maps at several temperatures): a table set
    /// over magnet temperature of a motor that does not has identical slices.
    pub fn depends_on_magnet_temperature(&self) -> bool {
        match self {
            AnyMotor::Constant(m) => m.motor.params().psi_m_temp_coeff != 0.0,
            AnyMotor::FluxMap(m) => m.temperature_maps.is_some(),
        }
    }

    /// The same motor made for the largest DC-link voltage `vdc` (V).
    pub fn with_vdc(&self, vdc: f64) -> Result<AnyMotor, Error> {
        self.with_params(|c| c.drive.vdc = vdc, |f| f.drive.vdc = vdc)
    }

    /// The same motor with the current controller's voltage reserve `r` (`0 ≤ r < 0.5`; an
    /// error outside).
    pub fn with_voltage_reserve(&self, r: f64) -> Result<AnyMotor, Error> {
        self.with_params(
            |c| c.drive.voltage_reserve = r,
            |f| f.drive.voltage_reserve = r,
        )
    }

    /// The same motor minimizing `objective` ([`lmc_core::drive::Objective`]).
    pub fn with_objective(&self, objective: lmc_core::drive::Objective) -> Result<AnyMotor, Error> {
        self.with_params(
            |c| c.drive.objective = objective,
            |f| f.drive.objective = objective,
        )
    }

    /// The same motor with inverter `inverter` (its values checked; an error names a bad one).
    pub fn with_inverter(
        &self,
        inverter: lmc_core::inverter::InverterParams,
    ) -> Result<AnyMotor, Error> {
        crate::inverter_file::check(&inverter).map_err(|message| Error::MotorFile {
            path: "<inverter>".into(),
            message,
        })?;
        self.with_params(
            |c| c.drive.inverter = inverter,
            |f| f.drive.inverter = inverter,
        )
    }

    /// The motor's `[thermal]` table, if it has one.
    pub fn thermal(&self) -> Option<&crate::thermal_file::ThermalSpec> {
        match self {
            AnyMotor::Constant(m) => m.thermal.as_ref(),
            AnyMotor::FluxMap(m) => m.thermal.as_ref(),
        }
    }

    /// The same motor with the `[thermal]` table `thermal` (`None`: without one).
    pub fn with_thermal(
        &self,
        thermal: Option<crate::thermal_file::ThermalSpec>,
    ) -> Result<AnyMotor, Error> {
        let mut changed = self.with_params(|_| {}, |_| {})?;
        match &mut changed {
            AnyMotor::Constant(m) => m.thermal = thermal,
            AnyMotor::FluxMap(m) => {
                // Just made by `with_params`: the only handle.
                if let Some(m) = Arc::get_mut(m) {
                    m.thermal = thermal;
                }
            }
        }
        Ok(changed)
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
                f.iron = lmc_core::fluxmap::params::IronLoss::Steinmetz {
                    c_fe: 0.0,
                    gamma: 1.0,
                };
            },
        )
    }

    fn with_params(
        &self,
        constant: impl FnOnce(&mut lmc_core::MotorParams),
        flux_map: impl FnOnce(&mut lmc_core::fluxmap::params::FluxMapParams),
    ) -> Result<AnyMotor, Error> {
        Ok(match self {
            AnyMotor::Constant(m) => {
                let mut p = *m.motor.params();
                constant(&mut p);
                AnyMotor::Constant(Box::new(NamedMotor {
                    name: m.name.clone(),
                    motor: Motor::new(p).map_err(|source| Error::Param {
                        path: "<motor>".into(),
                        source,
                    })?,
                    thermal: m.thermal,
                }))
            }
            AnyMotor::FluxMap(m) => {
                let mut p = m.params();
                flux_map(&mut p);
                let mut changed =
                    NamedFluxMapMotor::new(m.name.clone(), m.csv_path.clone(), m.map().clone(), p)?;
                changed.temperature_maps = m.temperature_maps.clone();
                changed.thermal = m.thermal;
                AnyMotor::FluxMap(Arc::new(changed))
            }
        })
    }

    /// The machine (its drive constants, physics and solvers) behind the seam.
    pub fn model(&self) -> &dyn MachineModel {
        match self {
            AnyMotor::Constant(m) => &m.motor,
            AnyMotor::FluxMap(m) => m.motor(),
        }
    }

    /// The motor's name (from its file, or `custom`).
    pub fn name(&self) -> &str {
        match self {
            AnyMotor::Constant(m) => &m.name,
            AnyMotor::FluxMap(m) => &m.name,
        }
    }

    /// The motor as TOML text; a flux-map motor's names its map `csv_name`.
    pub fn to_toml(&self, csv_name: &str) -> String {
        match self {
            AnyMotor::Constant(m) => m.to_toml(),
            AnyMotor::FluxMap(m) => m.to_toml(csv_name),
        }
    }

    /// `(name, value, unit, meaning)` of every parameter of the motor's kind
    /// ([`lmc_core::Param`] or [`lmc_core::fluxmap::params::FluxMapParam`], those that apply).
    pub fn parameters(&self) -> Vec<(&'static str, f64, &'static str, &'static str)> {
        use lmc_core::fluxmap::params::FluxMapParam;
        match self {
            AnyMotor::Constant(m) => lmc_core::Param::ALL
                .iter()
                .map(|&p| (p.name(), m.motor.params().get(p), p.unit(), p.doc()))
                .collect(),
            AnyMotor::FluxMap(m) => FluxMapParam::ALL
                .iter()
                .filter_map(|&p| Some((p.name(), m.params().get(p)?, p.unit(), p.doc())))
                .collect(),
        }
    }

    /// Non-fatal findings of reading the motor (e.g. a flux map's FEA torque disagreeing
    /// with its fluxes).
    pub fn warnings(&self) -> &[String] {
        match self {
            AnyMotor::Constant(_) => &[],
            AnyMotor::FluxMap(m) => &m.warnings,
        }
    }

    /// The motor as files, `(name, text)`: the motor TOML as `toml_name` and the data files
    /// it names (a flux map's CSV as `flux_map.csv`; maps at several magnet temperatures as
    /// `flux_map_<T>c.csv`).
    pub fn files(&self, toml_name: &str) -> Vec<(String, String)> {
        let map_name = "flux_map.csv";
        let mut files = vec![(toml_name.to_string(), self.to_toml(map_name))];
        if let AnyMotor::FluxMap(m) = self {
            files.extend(m.map_file_names(map_name).into_iter().zip(m.map_csvs()));
        }
        files
    }

    /// The magnet temperature (°C) of the motor as it is: `temp_ref_c`, for maps at several
    /// temperatures clamped into their range (the temperature of the motor's own map).
    pub fn reference_magnet_temp_c(&self) -> f64 {
        let (lo, hi) = self.magnet_range_c();
        self.drive().temp_ref_c.clamp(lo, hi)
    }

    /// The same motor at the given temperatures, `None` meaning the reference temperature
    /// (`temp_ref_c`); `self` unchanged when both are `None`.
    pub fn at_temperatures(
        &self,
        magnet_temp_c: Option<f64>,
        winding_temp_c: Option<f64>,
    ) -> Result<std::borrow::Cow<'_, AnyMotor>, Error> {
        if magnet_temp_c.is_none() && winding_temp_c.is_none() {
            return Ok(std::borrow::Cow::Borrowed(self));
        }
        let t = lmc_core::Temperatures {
            magnet_c: magnet_temp_c.unwrap_or(self.reference_magnet_temp_c()),
            winding_c: winding_temp_c.unwrap_or(self.drive().temp_ref_c),
        };
        self.at_temperature(t).map(std::borrow::Cow::Owned)
    }

    /// The parameter `name` of the motor's kind, `(value, is_count)`, if it has one.
    pub fn parameter(&self, name: &str) -> Option<(f64, bool)> {
        use lmc_core::fluxmap::params::FluxMapParam;
        match self {
            AnyMotor::Constant(m) => {
                let p: lmc_core::Param = name.parse().ok()?;
                Some((m.motor.params().get(p), p.is_count()))
            }
            AnyMotor::FluxMap(m) => {
                let p: FluxMapParam = name.parse().ok()?;
                Some((m.params().get(p)?, p.is_count()))
            }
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

/// Either kind at temperature: ψm (or the maps) at the magnet temperature, rs at the winding
/// temperature ([`lmc_core::temperature`]).
impl AtTemperature for AnyMotor {
    type Model = AnyMotor;
    type Error = Error;

    /// Its maps' range (one map: any), or where a constant motor's ψm coefficient stays
    /// physical.
    fn magnet_range_c(&self) -> (f64, f64) {
        match self {
            AnyMotor::Constant(m) => m.motor.magnet_range_c(),
            AnyMotor::FluxMap(m) => m.magnet_range_c(),
        }
    }

    /// An error names a temperature that is not finite or outside the motor's range.
    fn at_temperature(&self, t: lmc_core::Temperatures) -> Result<AnyMotor, Error> {
        Ok(match self {
            AnyMotor::Constant(m) => AnyMotor::from(NamedMotor {
                name: m.name.clone(),
                motor: m.motor.at_temperature(t)?,
                thermal: m.thermal,
            }),
            AnyMotor::FluxMap(m) => AnyMotor::FluxMap(Arc::new(m.at_temperature(t)?)),
        })
    }
}

//! The flux-map CSV reader with arbitrary text: a map or an error naming the file, never a
//! panic; a map that reads gives finite interpolated fluxes and a valid motor or a typed error.
#![no_main]
use libfuzzer_sys::fuzz_target;
use lmc_core::VoltageModel;
use lmc_core::fluxmap::motor::FluxMapMotor;
use lmc_core::fluxmap::params::{FluxMapParams, IronLoss};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(owned) = lmc_io::OwnedFluxMap::parse(text, std::path::Path::new("fuzz.csv")) else {
        return;
    };
    let Ok(map) = owned.map() else { return };
    let params = FluxMapParams {
        iron: IronLoss::Steinmetz {
            c_fe: 0.0,
            gamma: 1.5,
        },
        drive: lmc_core::DriveParams {
            poles: 8,
            rs: 0.02,
            i_max: 1.0,
            vdc: 400.0,
            rpm_max: 1000.0,
            c_str: 0.0,
            voltage_model: VoltageModel::NoOhmicDrop,
            modulation_limit: 1.0,
            voltage_reserve: 0.0,
            temp_ref_c: lmc_core::drive::DEFAULT_TEMP_REF_C,
            rs_temp_coeff: lmc_core::drive::COPPER_RS_TEMP_COEFF,
        },
    };
    if let Ok(m) = FluxMapMotor::new(map, params) {
        let (d, q) = m.flux_wb(-0.5, 0.5);
        assert!(d.is_finite() && q.is_finite());
        let _ = lmc_core::fluxmap::solver::optimal_current(&m, 0.1, 500.0, 400.0);
    }
});

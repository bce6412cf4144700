//! The PM270L8 FEA flux-map motor (`data/flux-maps/pm270l8`: 8 poles, 200 A, 400 V, a 6 × 11
//! map with loss columns), loaded once per test binary.
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use lmc_io::{AnyMotor, NamedFluxMapMotor, load_motor_spec};

/// Its folder.
pub fn dir() -> PathBuf {
    crate::cli::repo_root().join("data/flux-maps/pm270l8")
}

/// Its motor file.
pub fn toml_path() -> PathBuf {
    dir().join("pm270l8.toml")
}

/// The motor (loaded on first use; panics if the committed files do not load — a test kit's
/// precondition, not a result).
pub fn motor() -> Arc<NamedFluxMapMotor> {
    static MOTOR: OnceLock<Arc<NamedFluxMapMotor>> = OnceLock::new();
    MOTOR
        .get_or_init(|| match load_motor_spec(&toml_path()) {
            Ok(AnyMotor::FluxMap(m)) => m,
            Ok(AnyMotor::Constant(_)) => panic!("pm270l8.toml is a flux-map motor"),
            Err(e) => panic!("the committed PM270L8 files load: {e}"),
        })
        .clone()
}

/// The motor as either kind.
pub fn any() -> AnyMotor {
    AnyMotor::FluxMap(motor())
}

//! # lmc-sim
//!
//! Simulation of an IPMSM drive — constant parameters or flux maps — under current control, for checking loss-minimizing tables
//! before they are flashed: the paper's dynamo-bench experiments (Figs. 9–11, the Vdc sag of
//! Fig. 2) and real drive cycles on a stiff or a fuel-cell DC link, logged to MCAP.
//!
//! | module | content |
//! |---|---|
//! | [`plant`] | dq electrical dynamics of either kind: eqs. 1–2 discretised exactly ([`plant::linear`]), the flux-map plant with flux linkages as the state ([`plant::flux`]) and its inverted map ([`plant::inverse_map`]) (nalgebra) |
//! | [`inverter`] | voltage limit, loss, and a real inverter's voltage errors (dead time, device drop) with the controller's compensation |
//! | [`control`] | PI current control (gains from the incremental inductances), flux feed-forward; reference strategies |
//! | [`data`] | the drive cycles, vehicle and fuel-cell stack of `data/`, built in |
//! | [`estimation`] | the controller's magnet temperature: the truth, or the estimators fed what a drive sees, judged against the plant |
//! | [`dclink`] | constant, scripted, or fuel-cell (Larminie–Dicks) DC link |
//! | [`vehicle`] | drive cycles, road load, driveline, driver |
//! | [`sim`] | the loop: timing, power accounting, summary |
//! | [`offline`] | `lmc-sim estimate`: the estimator on a drive's CSV log, its estimates written beside the samples |
//! | [`log`] | MCAP logs (ROS 2 CDR, Foxglove-ready): writing and reading back |
//! | [`scenario`] | the named scenarios of the CLI |
//! | [`estimator_scenario`] | the estimator scenario: heated drives × thermal-mismatch corners on a real inverter |
//! | [`simulation`] | [`simulation::Simulation`]: what one run is asked (CLI and Python alike), and its run |
pub mod control;
pub mod data;
pub mod dclink;
pub mod estimation;
pub mod estimator_scenario;
pub mod inverter;
pub mod log;
pub mod offline;
pub mod plant;
pub mod scenario;
pub mod sim;
pub mod simulation;
pub mod vehicle;

/// Errors of the simulator.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A data file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A scenario was asked for without what it needs.
    #[error("{message}")]
    Input {
        /// What is missing.
        message: String,
    },
    /// A data file is malformed.
    #[error("{}: {message}", path.display())]
    Data {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The log could not be written (nothing partial is left).
    #[error("{}: cannot write log: {message}", path.display())]
    Log {
        /// The file.
        path: std::path::PathBuf,
        /// What failed.
        message: String,
    },
    /// A log could not be read.
    #[error("{}: cannot read log: {message}", path.display())]
    ReadLog {
        /// The file.
        path: std::path::PathBuf,
        /// What failed.
        message: String,
    },
    /// A motor file, an owned table or a file write failed.
    #[error(transparent)]
    Io(#[from] lmc_io::Error),
    /// A table was rejected.
    #[error("table: {0}")]
    Table(#[from] lmc_core::TableError),
    /// The solver rejected an input.
    #[error("solver: {0}")]
    Solve(#[from] lmc_core::SolveError),
}

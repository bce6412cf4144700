//! Errors of the table generator, each naming the file or input at fault.
use std::path::PathBuf;

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A motor file, a table write or an owned table failed (see [`lmc_io::Error`]).
    #[error(transparent)]
    Io(#[from] lmc_io::Error),
    /// A measurement file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A measurement CSV is malformed.
    #[error("{}: {message}", path.display())]
    Data {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the line.
        message: String,
    },
    /// The fit could not be made or gave non-physical coefficients.
    #[error("fit failed: {0}")]
    Fit(String),
    /// The report could not be drawn.
    #[error("{0}")]
    Report(String),
    /// A command-line value is malformed (the message names the option).
    #[error("{0}")]
    Usage(String),
    /// The table layout or data was rejected by the core.
    #[error("table: {0}")]
    Table(#[from] lmc_core::TableError),
    /// A table image could not be written or read.
    #[error("{0}")]
    Image(#[from] lmc_core::image::ImageError),
    /// The exact solver rejected an operating point.
    #[error("solver: {0}")]
    Solve(#[from] lmc_core::SolveError),
}

//! Errors of the std layer, each naming the file at fault.
use std::path::PathBuf;

/// What went wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A file could not be written (nothing partial is left behind).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A motor TOML file is malformed (syntax, missing or unknown key, wrong type) or
    /// names a non-physical motor.
    #[error("{}: {message}", path.display())]
    MotorFile {
        /// The file (or `<preset>` / `<string>`).
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// No such preset.
    #[error("unknown preset `{0}` (known: paper, strong-iron)")]
    UnknownPreset(String),
    /// The table layout or data was rejected by the core.
    #[error("table: {0}")]
    Table(#[from] lmc_core::TableError),
}

impl Error {
    /// Whether this is an operating-system error (reading or writing a file), as opposed to
    /// bad content.
    pub fn is_os_error(&self) -> bool {
        matches!(self, Error::Read { .. } | Error::Write { .. })
    }
}

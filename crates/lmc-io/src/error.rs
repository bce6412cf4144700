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
    /// A motor TOML file is malformed: syntax, a missing or unknown key, a wrong type.
    #[error("{}: {message}", path.display())]
    MotorFile {
        /// The file (or `<string>`).
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A constant-parameter motor is not physical (a parameter out of its rule).
    #[error("{}: {source}", path.display())]
    Param {
        /// The file (or `<preset>`, `<string>`, `<motor>`).
        path: PathBuf,
        /// The parameter, its value and its rule.
        source: lmc_core::ParamError,
    },
    /// A flux-map CSV file is malformed: a column, a row, a grid point, a value.
    #[error("{}: {message}", path.display())]
    FluxMapFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the row and column where there is one.
        message: String,
    },
    /// A flux map and its constants do not make a valid motor.
    #[error("{}: {source}", path.display())]
    FluxMapMotor {
        /// The map's file.
        path: PathBuf,
        /// The constant or map property at fault, with its value.
        source: lmc_core::FluxMapError,
    },
    /// A flux-map table's data were rejected.
    #[error("flux-map table: {0}")]
    FluxTable(#[from] lmc_core::table::fluxmap::FluxTableError),
    /// No such preset.
    #[error("unknown preset `{0}` (known: paper, strong-iron)")]
    UnknownPreset(String),
    /// A table image (or table set) was rejected.
    #[error("{0}")]
    Image(lmc_core::image::ImageError),
    /// A temperature the motor does not cover (NaN, or outside its maps' range).
    #[error("{0}")]
    Temperature(#[from] lmc_core::TemperatureError),
    /// A rating's input was refused (a duration, a limit, the coolant, the DC link).
    #[error("{0}")]
    Rating(#[from] lmc_core::rating::RatingError),
    /// The table layout or data was rejected by the core.
    #[error("table: {0}")]
    Table(#[from] lmc_core::TableError),
    /// An argument the caller gave is out of its range (the message names it).
    #[error("{message}")]
    Input {
        /// What is wrong, naming the argument.
        message: String,
    },
}

impl From<lmc_core::image::SetError> for Error {
    fn from(e: lmc_core::image::SetError) -> Self {
        Error::Image(e.into())
    }
}

impl Error {
    /// Whether this is an operating-system error (reading or writing a file), as opposed to
    /// bad content.
    pub fn is_os_error(&self) -> bool {
        matches!(self, Error::Read { .. } | Error::Write { .. })
    }
}

/// One message for several problems found in one file: the first alone, or their count and
/// one indented line each.
pub(crate) fn joined(problems: Vec<String>) -> String {
    match problems.len() {
        1 => problems.into_iter().next().unwrap_or_default(),
        n => format!("{n} problems:\n  {}", problems.join("\n  ")),
    }
}

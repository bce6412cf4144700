//! Typed errors of the API edge. The per-tick path never errors: it flags (see
//! [`crate::table::Flags`]).
use core::fmt;

use crate::params::Param;

/// What is wrong with a motor parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamProblem {
    /// NaN or ±∞.
    NotFinite,
    /// Must be > 0.
    NotPositive,
    /// Must be ≥ 0.
    Negative,
    /// The pole count must be even and ≥ 2.
    NotEvenPoleCount,
    /// Outside the accepted range `[min, max]`.
    OutOfRange {
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// Outside the accepted range `[min, max)`.
    OutOfHalfOpenRange {
        /// Smallest accepted value.
        min: f64,
        /// The bound it must stay below.
        max: f64,
    },
    /// `Ld > Lq` (reverse saliency) is not supported: the physical-branch analysis of the
    /// quartic assumes `Ld ≤ Lq` (IPMSM, or surface PM with `Ld = Lq`).
    LdGreaterThanLq {
        /// The q-axis inductance it was compared with (H).
        lq: f64,
    },
}

/// A motor parameter was rejected by [`crate::Motor::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Which parameter (its TOML / Python keyword name is [`Param::name`]).
    pub param: Param,
    /// The value given.
    pub value: f64,
    /// Why it was rejected.
    pub problem: ParamProblem,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.param.name();
        let unit = self.param.unit();
        let v = self.value;
        match self.problem {
            ParamProblem::NotFinite => {
                write!(f, "motor parameter `{name}` must be finite (got {v})")
            }
            ParamProblem::NotPositive => {
                write!(f, "motor parameter `{name}` must be > 0 {unit} (got {v})")
            }
            ParamProblem::Negative => {
                write!(f, "motor parameter `{name}` must be >= 0 {unit} (got {v})")
            }
            ParamProblem::NotEvenPoleCount => write!(
                f,
                "motor parameter `{name}` is the number of poles (not pole pairs) and must be even and >= 2 (got {v})"
            ),
            ParamProblem::OutOfRange { min, max } => write!(
                f,
                "motor parameter `{name}` must lie in [{min}, {max}] {unit} (got {v})"
            ),
            ParamProblem::OutOfHalfOpenRange { min, max } => write!(
                f,
                "motor parameter `{name}` must lie in [{min}, {max}) {unit} (got {v})"
            ),
            ParamProblem::LdGreaterThanLq { lq } => write!(
                f,
                "motor parameter `{name}` = {v} H exceeds lq = {lq} H: reverse-saliency machines (Ld > Lq) are not supported"
            ),
        }
    }
}

impl core::error::Error for ParamError {}

/// An operating point given to the exact solver was rejected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolveError {
    /// An input was NaN or ±∞.
    NonFinite {
        /// `"torque_nm"`, `"speed_rpm"` or `"vdc"`.
        input: &'static str,
    },
    /// The DC-link voltage must be > 0 V.
    VdcNotPositive {
        /// The value given (V).
        vdc: f64,
    },
    /// `|speed_rpm|` exceeds the motor's `rpm_max`.
    SpeedBeyondMax {
        /// The value given (rpm).
        speed_rpm: f64,
        /// The motor's limit (rpm).
        rpm_max: f64,
    },
    /// No current inside the current circle satisfies the voltage limit at this speed
    /// (only possible when `ψm/Ld > Imax`, i.e. a finite maximum speed).
    NoFeasiblePoint {
        /// The speed asked for (rpm).
        speed_rpm: f64,
        /// The DC-link voltage asked for (V).
        vdc: f64,
    },
    /// A table up to `rpm_max` was asked for, but the motor's finite top speed at `vdc`
    /// ([`crate::constant::solver::top_speed_rpm`]) is lower.
    BeyondTopSpeed {
        /// The motor's `rpm_max` (rpm).
        rpm_max: f64,
        /// The top speed (rpm).
        top_speed_rpm: f64,
        /// The DC-link voltage (V).
        vdc: f64,
    },
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SolveError::NonFinite { input } => write!(f, "`{input}` must be finite"),
            SolveError::VdcNotPositive { vdc } => write!(f, "`vdc` must be > 0 V (got {vdc})"),
            SolveError::SpeedBeyondMax { speed_rpm, rpm_max } => write!(
                f,
                "`speed_rpm` = {speed_rpm} is beyond the motor's rpm_max = {rpm_max}"
            ),
            SolveError::NoFeasiblePoint { speed_rpm, vdc } => write!(
                f,
                "no current within the current limit meets the voltage limit at {speed_rpm} rpm and {vdc} V"
            ),
            SolveError::BeyondTopSpeed {
                rpm_max,
                top_speed_rpm,
                vdc,
            } => write!(
                f,
                "`rpm_max` = {rpm_max} rpm is beyond the motor's top speed of {top_speed_rpm:.1} rpm at {vdc} V (there the back-EMF exceeds the voltage limit even with all the current in field weakening, id = -i_max): lower rpm_max below {top_speed_rpm:.1}, or raise vdc or i_max"
            ),
        }
    }
}

impl core::error::Error for SolveError {}

/// A table (its layout or its data) was rejected (its image: [`crate::image::ImageError`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TableError {
    /// Each axis needs at least 2 points, the speed axis at most
    /// [`crate::table::MAX_SPEED_NODES`], the torque axis at most
    /// [`crate::table::MAX_TORQUE_NODES`].
    BadLayout {
        /// Speed-axis points.
        n_speed: usize,
        /// Torque-axis points.
        n_torque: usize,
        /// Most speed-axis points supported.
        max_speed: usize,
        /// Most torque-axis points supported.
        max_torque: usize,
    },
    /// A data slice has the wrong length.
    LengthMismatch {
        /// `"tmax_nm"` or `"id_a"`.
        what: &'static str,
        /// Length the layout needs.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A value is NaN/∞ or outside its physical range.
    BadValue {
        /// `"tmax_nm"`, `"id_a"` or a header field name.
        what: &'static str,
        /// Index into that slice (0 for header fields).
        index: usize,
    },
    /// Filling the table failed: the solver rejected a grid point.
    Solve(SolveError),
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            TableError::BadLayout {
                n_speed,
                n_torque,
                max_speed,
                max_torque,
            } => write!(
                f,
                "table layout {n_speed}x{n_torque} is not supported: speed axis 2..={max_speed}, torque axis 2..={max_torque} points"
            ),
            TableError::LengthMismatch {
                what,
                expected,
                got,
            } => {
                write!(
                    f,
                    "table data `{what}` has {got} values, the layout needs {expected}"
                )
            }
            TableError::BadValue { what, index } => {
                write!(
                    f,
                    "table value `{what}`[{index}] is not finite or out of range"
                )
            }
            TableError::Solve(e) => write!(f, "filling the table failed: {e}"),
        }
    }
}

impl core::error::Error for TableError {}

impl From<SolveError> for TableError {
    fn from(e: SolveError) -> Self {
        TableError::Solve(e)
    }
}

/// A flux map was rejected by [`crate::fluxmap::map::FluxMap::new`] or
/// [`crate::fluxmap::motor::FluxMapMotor::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FluxMapError {
    /// An axis has fewer than 2 points, is not strictly ascending or not finite.
    BadAxis {
        /// `"id_a"` or `"iq_a"`.
        axis: &'static str,
    },
    /// A value column has the wrong length for the grid.
    LengthMismatch {
        /// The column.
        column: &'static str,
        /// Values the grid needs.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A value is NaN or ±∞.
    NotFinite {
        /// The column.
        column: &'static str,
        /// Index into the column (iq-major).
        index: usize,
    },
    /// The half of the current circle the control uses (id ≤ 0, both signs of iq) reaches
    /// outside the map.
    CircleOutsideMap {
        /// The current limit (A).
        i_max: f64,
    },
    /// A motor parameter of the flux-map motor is not finite or not positive.
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it accepts.
        rule: crate::rule::Rule,
    },
    /// A required parameter is not given.
    MissingParameter {
        /// The parameter's name.
        name: &'static str,
        /// Whether the map has loss columns.
        has_losses: bool,
    },
    /// A parameter of the other iron-loss model is given (loss-column exponents for a map
    /// without loss columns, eq. 7's `c_fe`, `gamma` for one with them).
    ParameterNotForThisMap {
        /// The parameter's name.
        name: &'static str,
        /// Whether the map has loss columns.
        has_losses: bool,
    },
}

impl fmt::Display for FluxMapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FluxMapError::BadAxis { axis } => write!(
                f,
                "flux map axis `{axis}` needs at least 2 finite, strictly ascending points"
            ),
            FluxMapError::LengthMismatch {
                column,
                expected,
                got,
            } => write!(
                f,
                "flux map column `{column}` has {got} values, the grid needs {expected}"
            ),
            FluxMapError::NotFinite { column, index } => {
                write!(f, "flux map column `{column}`[{index}] is not finite")
            }
            FluxMapError::CircleOutsideMap { i_max } => write!(
                f,
                "the current circle of i_max = {i_max} A (id <= 0, both signs of iq) reaches outside the flux map"
            ),
            FluxMapError::BadParameter { name, value, rule } => write!(
                f,
                "flux-map motor parameter `{name}` is out of its range (got {value}): {}",
                crate::rule::Rule::describe(rule)
            ),
            FluxMapError::MissingParameter { name, has_losses } => {
                write!(f, "missing key `{name}`")?;
                match (name, has_losses) {
                    ("loss_ref_rpm", true) => {
                        f.write_str(": the map has loss columns, at which speed (rpm)?")
                    }
                    (_, false) if name == "c_fe" || name == "gamma" => f.write_str(
                        " (a map without loss columns takes eq. 7 on its flux: c_fe and gamma)",
                    ),
                    _ => Ok(()),
                }
            }
            FluxMapError::ParameterNotForThisMap { name, has_losses } => {
                if has_losses {
                    write!(
                        f,
                        "`{name}` is for maps without loss columns; this map has loss columns (p_hyst_w, p_eddy_w, p_magnet_w)"
                    )
                } else {
                    write!(
                        f,
                        "`{name}` needs loss columns (p_hyst_w, p_eddy_w, p_magnet_w) in the map"
                    )
                }
            }
        }
    }
}

impl core::error::Error for FluxMapError {}

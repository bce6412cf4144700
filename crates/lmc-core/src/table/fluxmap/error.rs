//! Why a flux-map table's data were rejected.
use super::FluxTableLayout;

/// Why a table's data was rejected (each variant with the values that were wrong).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FluxTableError {
    /// A grid size out of 2 ..= 256.
    BadLayout {
        /// The layout given.
        layout: FluxTableLayout,
    },
    /// An array has the wrong length.
    LengthMismatch {
        /// Its name (of [`ARRAY_NAMES`](super::ARRAY_NAMES)).
        array: &'static str,
        /// The length the layout needs.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A value of an array is NaN or ±∞.
    NonFiniteValue {
        /// The array's name (of [`ARRAY_NAMES`](super::ARRAY_NAMES)).
        array: &'static str,
        /// Index of the first such value.
        index: usize,
        /// The value.
        value: f32,
    },
    /// A header constant is not finite and positive.
    BadConstant {
        /// Its name (a [`FluxTableHeader`](super::FluxTableHeader) field).
        name: &'static str,
        /// The value.
        value: f32,
    },
    /// The `iq < 0` half of a table has another layout, other drive limits or another
    /// equivalent-speed axis than the `iq ≥ 0` half.
    HalvesDiffer,
    /// A value of `flux_margin_eq` outside `0 ..= ` the header's `flux_margin` (the largest).
    BadMargin {
        /// Its index (equivalent-speed node).
        index: usize,
        /// The value.
        value: f32,
        /// The header's `flux_margin`.
        most: f32,
    },
}

impl core::fmt::Display for FluxTableError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            FluxTableError::BadLayout { layout: l } => write!(
                f,
                "flux-map table layout n_speed {}, n_torque {}, n_eq {}, n_fd {}, n_fq {}: every axis needs 2 ..= 256 nodes",
                l.n_speed, l.n_torque, l.n_eq, l.n_fd, l.n_fq
            ),
            FluxTableError::LengthMismatch {
                array,
                expected,
                got,
            } => write!(
                f,
                "flux-map table array `{array}` has {got} values, its layout needs {expected}"
            ),
            FluxTableError::NonFiniteValue {
                array,
                index,
                value,
            } => write!(
                f,
                "flux-map table array `{array}` has the non-finite value {value} at index {index}"
            ),
            FluxTableError::BadConstant { name, value } => write!(
                f,
                "flux-map table constant `{name}` is out of its range (got {value})"
            ),
            FluxTableError::HalvesDiffer => write!(
                f,
                "flux-map table: the iq < 0 half's layout, drive limits or equivalent-speed axis differ from the iq >= 0 half's"
            ),
            FluxTableError::BadMargin { index, value, most } => write!(
                f,
                "flux-map table array `flux_margin_eq` has {value} at index {index}, outside 0 ..= the header's flux_margin {most}"
            ),
        }
    }
}

impl core::error::Error for FluxTableError {}

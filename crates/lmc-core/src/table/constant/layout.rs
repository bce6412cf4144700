//! The table's grid ([`TableLayout`], with its limits) and the constants its lookup needs
//! ([`TableHeader`]).
use crate::constant::machine::Machine;
use crate::constant::motor::Motor;
use crate::error::TableError;
use crate::table::TickLimits;

/// Most speed nodes a table may have (the per-tick path keeps one f32 per node in RAM).
pub const MAX_SPEED_NODES: usize = 128;
/// Most torque nodes a table may have (a row is filled in a fixed buffer of this size).
pub const MAX_TORQUE_NODES: usize = 512;

/// Grid size of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TableLayout {
    /// Points on the speed axis (`0 ..= rpm_max`), ≥ 2.
    pub n_speed: usize,
    /// Points on the normalised torque axis (`0 ..= 1`), ≥ 2.
    pub n_torque: usize,
}

impl TableLayout {
    /// 64 speeds × 32 torques: 8448 bytes of data for any motor.
    pub const DEFAULT: TableLayout = TableLayout {
        n_speed: 64,
        n_torque: 32,
    };

    /// The one layout rule: 2 ..= [`MAX_SPEED_NODES`] speeds and 2 ..= [`MAX_TORQUE_NODES`]
    /// torques (tested at and past each limit in `tests/table.rs` and from Python).
    pub fn validate(&self) -> Result<(), TableError> {
        let speeds_ok = (2..=MAX_SPEED_NODES).contains(&self.n_speed);
        let torques_ok = (2..=MAX_TORQUE_NODES).contains(&self.n_torque);
        if speeds_ok && torques_ok {
            Ok(())
        } else {
            Err(TableError::BadLayout {
                n_speed: self.n_speed,
                n_torque: self.n_torque,
                max_speed: MAX_SPEED_NODES,
                max_torque: MAX_TORQUE_NODES,
            })
        }
    }

    /// Check that data slices of lengths `tmax_len` and `id_len` fit this layout.
    pub fn check_lengths(&self, tmax_len: usize, id_len: usize) -> Result<(), TableError> {
        if tmax_len != self.n_speed {
            return Err(TableError::LengthMismatch {
                what: "tmax_nm",
                expected: self.n_speed,
                got: tmax_len,
            });
        }
        if id_len != self.id_len() {
            return Err(TableError::LengthMismatch {
                what: "id_a",
                expected: self.id_len(),
                got: id_len,
            });
        }
        Ok(())
    }

    /// Number of `id_a` values (`n_speed × n_torque`).
    pub fn id_len(&self) -> usize {
        self.n_speed * self.n_torque
    }

    /// Bytes of f32 data (`tmax_nm` + `id_a`).
    pub fn data_bytes(&self) -> usize {
        4 * (self.n_speed + self.id_len())
    }

    /// Speed (rpm) of speed node `i`.
    /// (Never above `rpm_max`: the last node is `rpm_max` itself, not a rounding above it.)
    pub fn speed_rpm(&self, rpm_max: f64, i: usize) -> f64 {
        (rpm_max * i as f64 / (self.n_speed - 1) as f64).min(rpm_max)
    }

    /// Normalised torque τ of torque node `j`.
    pub fn tau(&self, j: usize) -> f64 {
        j as f64 / (self.n_torque - 1) as f64
    }
}

/// The constants a table's lookup needs (f32, as stored in flash): the drive's limits and the
/// machine's electrical constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableHeader {
    /// The drive limits every kind carries (current limit, torque constant, Vdc, speeds,
    /// voltage factors).
    pub limits: TickLimits,
    /// Magnet flux linkage ψm (Wb).
    pub psi_m: f32,
    /// d-axis inductance Ld (H).
    pub ld: f32,
    /// q-axis inductance Lq (H).
    pub lq: f32,
    /// Grid size.
    pub layout: TableLayout,
}

impl TableHeader {
    /// The header for `motor`'s table at its `vdc` and `rpm_max`.
    pub fn for_motor(motor: &Motor, layout: TableLayout) -> TableHeader {
        let m = motor.machine().to_f32();
        TableHeader {
            limits: TickLimits {
                torque_const: m.torque_const,
                i_max: m.i_max,
                ..TickLimits::for_drive(&motor.params().drive, 0.0)
            },
            psi_m: m.psi_m,
            ld: m.ld,
            lq: m.lq,
            layout,
        }
    }

    /// The electrical constants with the true current limit (eqs. 1–5).
    pub fn machine(&self) -> Machine<f32> {
        Machine {
            torque_const: self.limits.torque_const,
            psi_m: self.psi_m,
            ld: self.ld,
            lq: self.lq,
            i_max: self.limits.i_max,
        }
    }

    /// `(1 − r)·m` in f32: the share of `Vdc/√3` the lookup may use
    /// ([`TickLimits::voltage_factor`]).
    pub fn voltage_factor(&self) -> f32 {
        self.limits.voltage_factor()
    }
}

/// The stored arrays of a table, for value checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stored {
    /// `tmax_nm`: finite and ≥ 0 (N·m).
    TmaxNm,
    /// `id_a`: finite in `[−1.001·Imax, 0]` (A).
    IdA,
}

impl Stored {
    /// The array's name, as in errors and exports.
    pub const fn name(self) -> &'static str {
        match self {
            Stored::TmaxNm => "tmax_nm",
            Stored::IdA => "id_a",
        }
    }

    /// The one value rule of a table's data, used by [`crate::Table::new`] and
    /// [`crate::image::TableImage::parse`].
    pub fn accepts(self, v: f32, i_max: f32) -> bool {
        match self {
            Stored::TmaxNm => v.is_finite() && v >= 0.0,
            Stored::IdA => v.is_finite() && v <= 0.0 && v >= -i_max * 1.001,
        }
    }

    /// The index of the first value of `values` this array does not accept.
    pub fn first_rejected(self, values: impl Iterator<Item = f32>, i_max: f32) -> Option<usize> {
        values
            .enumerate()
            .find(|&(_, v)| !self.accepts(v, i_max))
            .map(|(k, _)| k)
    }

    /// [`Self::first_rejected`] as a [`TableError::BadValue`].
    pub fn check(self, values: impl Iterator<Item = f32>, i_max: f32) -> Result<(), TableError> {
        match self.first_rejected(values, i_max) {
            Some(index) => Err(TableError::BadValue {
                what: self.name(),
                index,
            }),
            None => Ok(()),
        }
    }
}

//! The DC link: constant, scripted, or a PEM fuel-cell stack whose voltage sags with its
//! current (Larminie–Dicks polarisation curve, `data/fuel_cell_stack.toml`).
use std::path::Path;

use serde::Deserialize;

use crate::Error;

/// A fuel-cell stack, exponential mass-transport form of Larminie & Dicks:
/// `V_cell(i) = E_oc − r·i − A·ln(i + i_n) − m·exp(n·i)`, `i` in mA/cm²,
/// `V_stack = N_cells·V_cell(I/area)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FuelCell {
    /// Open-circuit constant E_oc (V).
    pub e_oc_v: f64,
    /// Area-specific resistance (V per mA/cm²).
    pub r: f64,
    /// Tafel constant (V).
    pub a_v: f64,
    /// Mass-transport constant m (V).
    pub m_v: f64,
    /// Mass-transport exponent n (cm²/mA).
    pub n: f64,
    /// Internal current density i_n (mA/cm²).
    pub i_n: f64,
    /// Cells in series.
    pub cells: f64,
    /// Active area (cm²).
    pub area_cm2: f64,
}

#[derive(Deserialize)]
struct StackFile {
    cell_exp: CellExp,
    stack: StackSec,
}

#[derive(Deserialize)]
#[allow(non_snake_case)] // the data file's key names
struct CellExp {
    #[serde(rename = "E_oc_V")]
    e_oc: f64,
    r_V_per_mA_cm2: f64,
    #[serde(rename = "A_V")]
    a: f64,
    m_V: f64,
    n_cm2_per_mA: f64,
    i_n_mA_cm2: f64,
}

#[derive(Deserialize)]
struct StackSec {
    n_cells: f64,
    active_area_cm2: f64,
}

/// Largest current density of the model's rising power branch (mA/cm², per the data file).
pub const MAX_CURRENT_DENSITY: f64 = 940.0;

impl FuelCell {
    /// Read `fuel_cell_stack.toml`.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.into(),
            source,
        })?;
        FuelCell::parse(&text, path)
    }

    /// Parse stack TOML text (the layout of `data/fuel_cell_stack.toml`); `origin` names it
    /// in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let f: StackFile = toml::from_str(text).map_err(|e| Error::Data {
            path: origin.into(),
            message: e.to_string(),
        })?;
        Ok(FuelCell {
            e_oc_v: f.cell_exp.e_oc,
            r: f.cell_exp.r_V_per_mA_cm2,
            a_v: f.cell_exp.a,
            m_v: f.cell_exp.m_V,
            n: f.cell_exp.n_cm2_per_mA,
            i_n: f.cell_exp.i_n_mA_cm2,
            cells: f.stack.n_cells,
            area_cm2: f.stack.active_area_cm2,
        })
    }

    /// Stack voltage (V) at stack current `i_a` (A, clamped to 0 ..= the power maximum).
    pub fn voltage(&self, i_a: f64) -> f64 {
        let i = (i_a.max(0.0) * 1000.0 / self.area_cm2).min(MAX_CURRENT_DENSITY);
        self.cells
            * (self.e_oc_v
                - self.r * i
                - self.a_v * (i + self.i_n).ln()
                - self.m_v * (self.n * i).exp())
    }

    /// Open-circuit stack voltage (V), the largest.
    pub fn open_circuit_voltage(&self) -> f64 {
        self.voltage(0.0)
    }

    /// The voltage at which the stack delivers `power_w` (fixed point of `V = f(P/V)`, a
    /// few iterations from `v_guess`); negative power (regeneration) is not absorbed by the
    /// stack and gives the open-circuit voltage.
    pub fn voltage_at_power(&self, power_w: f64, v_guess: f64) -> f64 {
        let mut v = v_guess.max(0.5 * self.open_circuit_voltage());
        for _ in 0..4 {
            v = self.voltage(power_w.max(0.0) / v.max(1.0));
        }
        v
    }
}

/// The DC-link source.
#[derive(Clone, Debug)]
pub enum DcLink {
    /// A stiff source (V).
    Constant(f64),
    /// Piecewise-linear voltage over time: `(t_s, vdc)` points.
    Profile(Vec<(f64, f64)>),
    /// A fuel-cell stack.
    FuelCell(FuelCell),
}

impl DcLink {
    /// Voltage (V) at time `t_s` for the power `power_w` drawn in the previous step.
    pub fn voltage(&self, t_s: f64, power_w: f64, previous_v: f64) -> f64 {
        match self {
            DcLink::Constant(v) => *v,
            DcLink::Profile(pts) => interpolate(pts, t_s),
            DcLink::FuelCell(fc) => fc.voltage_at_power(power_w, previous_v),
        }
    }

    /// The largest voltage the link delivers (the table's Vdc).
    pub fn largest_voltage(&self) -> f64 {
        match self {
            DcLink::Constant(v) => *v,
            DcLink::Profile(pts) => pts.iter().map(|p| p.1).fold(0.0, f64::max),
            DcLink::FuelCell(fc) => fc.open_circuit_voltage(),
        }
    }
}

/// Linear interpolation of `(x, y)` points (clamped at the ends).
pub fn interpolate(pts: &[(f64, f64)], x: f64) -> f64 {
    // The first point after `x` (the points ascend in x; binary search).
    match pts.partition_point(|p| p.0 <= x) {
        k if k == pts.len() => pts.last().map_or(0.0, |p| p.1),
        0 => pts[0].1,
        k => {
            let (a, b) = (pts[k - 1], pts[k]);
            a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
        }
    }
}

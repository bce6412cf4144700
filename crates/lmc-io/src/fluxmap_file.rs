//! Flux-map CSV files: one row per grid point, `id_a, iq_a, psi_d_wb, psi_q_wb` required
//! (peak A, peak Wb, d axis on the magnet), `torque_nm, p_hyst_w, p_eddy_w, p_magnet_w`
//! optional (losses at the motor file's `loss_ref_rpm`; a loss column left out is zero). The points form a full rectangular
//! grid in any row order, unequal spacing allowed. A map of `iq ≥ 0` only is mirrored (ψd
//! even and ψq odd in iq, losses even). Every error names the file, and the row and column
//! where there is one (rows counted from 1 at the header, as an editor shows them).
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lmc_core::fluxmap::map::FluxMap;

use crate::Error;

/// The columns of a flux-map CSV: (name, required).
pub const COLUMNS: [(&str, bool); 9] = [
    ("id_a", true),
    ("iq_a", true),
    ("psi_d_wb", true),
    ("psi_q_wb", true),
    ("torque_nm", false),
    ("p_hyst_w", false),
    ("p_eddy_w", false),
    ("p_magnet_w", false),
    ("extrapolated", false),
];

/// `map` reflected in iq (`iq → −iq`; ψd and the losses even, ψq odd): its `iq ≥ 0` half is
/// `map`'s `iq ≤ 0` half, so a negative torque of `map` is a positive one of the reflection
/// (the per-tick table's `iq < 0` half is the reflection's table).
pub fn reflected(map: &lmc_core::fluxmap::map::FluxMap<'_>) -> OwnedFluxMap {
    let (id, iq) = (map.id_axis(), map.iq_axis());
    let n_id = id.len();
    let flip = |v: &[f64], parity: f64| -> Vec<f64> {
        if v.is_empty() {
            return Vec::new();
        }
        v.chunks(n_id)
            .rev()
            .flat_map(|row| row.iter().map(move |x| parity * x))
            .collect()
    };
    let [psi_d, psi_q, hyst, eddy, magnet] = map.columns();
    OwnedFluxMap {
        id_a: id.to_vec(),
        iq_a: iq.iter().rev().map(|q| -q).collect(),
        psi_d_wb: flip(psi_d, 1.0),
        psi_q_wb: flip(psi_q, -1.0),
        torque_nm: None,
        losses_w: [flip(hyst, 1.0), flip(eddy, 1.0), flip(magnet, 1.0)],
        mirrored: false,
        regularized: Vec::new(),
        smoothed: Vec::new(),
        extrapolated: None,
    }
}

/// `values` (iq-major, rows of `n_id`, on an iq axis symmetric about 0) made exactly even
/// (`parity` 1) or odd (−1) in iq: each pair of mirror rows replaced by its mean.
fn symmetrize(values: &mut [f64], n_id: usize, parity: f64) {
    let n_iq = values.len() / n_id;
    for j in 0..n_iq.div_ceil(2) {
        let m = n_iq - 1 - j;
        for i in 0..n_id {
            let (a, b) = (values[j * n_id + i], values[m * n_id + i]);
            let mean = 0.5 * (a * parity + b);
            values[m * n_id + i] = mean;
            values[j * n_id + i] = if j == m && parity < 0.0 {
                0.0
            } else {
                parity * mean
            };
        }
    }
}

/// The loss columns, in the order of [`OwnedFluxMap::losses_w`]: each optional; once one
/// is there, a missing one is zero loss of that component.
pub const LOSS_COLUMNS: [&str; 3] = ["p_hyst_w", "p_eddy_w", "p_magnet_w"];

/// A flux map owning its grid (iq-major, see [`lmc_core::fluxmap::map`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OwnedFluxMap {
    /// d-current axis (A), ascending.
    pub id_a: Vec<f64>,
    /// q-current axis (A), ascending.
    pub iq_a: Vec<f64>,
    /// ψd (Wb).
    pub psi_d_wb: Vec<f64>,
    /// ψq (Wb).
    pub psi_q_wb: Vec<f64>,
    /// The FEA torque (N·m), if the file has it.
    pub torque_nm: Option<Vec<f64>>,
    /// Hysteresis, eddy and magnet loss (W), empty without loss columns.
    pub losses_w: [Vec<f64>; 3],
    /// Whether the `iq < 0` half was made by mirroring.
    pub mirrored: bool,
    /// What making the map monotone changed, per axis (empty: nothing; [`crate::monotone`]).
    pub regularized: Vec<crate::monotone::Regularization>,
    /// What smoothing its measurement noise changed, per flux (empty: nothing;
    /// [`crate::smooth`]).
    pub smoothed: Vec<crate::smooth::Smoothing>,
    /// Which nodes were not measured but extended from the measured points' hull (the
    /// optional `extrapolated` column, 1 or 0, as `lmc.FluxMap.to_csv` writes it for a
    /// resampled cloud); `None` without the column.
    pub extrapolated: Option<Vec<bool>>,
}

struct Rows {
    header: Vec<String>,
    values: Vec<Vec<f64>>,
}

fn bad(path: &Path, message: String) -> Error {
    Error::FluxMapFile {
        path: path.to_path_buf(),
        message,
    }
}

fn read_rows(text: &str, path: &Path) -> Result<Rows, Error> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(|e| bad(path, format!("header: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    for h in &header {
        if !COLUMNS.iter().any(|(c, _)| c == h) {
            let known: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
            return Err(bad(
                path,
                format!("unknown column `{h}` (known: {})", known.join(", ")),
            ));
        }
    }
    for (c, required) in COLUMNS {
        if required && !header.iter().any(|h| h == c) {
            return Err(bad(path, format!("missing column `{c}`")));
        }
    }
    let mut values = Vec::new();
    for (k, rec) in r.records().enumerate() {
        let row = k + 2;
        let rec = rec.map_err(|e| bad(path, format!("row {row}: {e}")))?;
        let mut v = Vec::with_capacity(header.len());
        for (field, name) in rec.iter().zip(&header) {
            let x: f64 = field.parse().map_err(|_| {
                bad(
                    path,
                    format!("row {row}, column `{name}`: `{field}` is not a number"),
                )
            })?;
            if !x.is_finite() {
                return Err(bad(
                    path,
                    format!("row {row}, column `{name}`: {x} is not finite"),
                ));
            }
            v.push(x);
        }
        values.push(v);
    }
    Ok(Rows { header, values })
}

impl Rows {
    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Sorted distinct values of a column.
fn axis(rows: &Rows, c: usize) -> Vec<f64> {
    let mut a: Vec<f64> = rows.values.iter().map(|r| r[c]).collect();
    a.sort_by(f64::total_cmp);
    a.dedup();
    a
}

impl OwnedFluxMap {
    /// Read a flux-map CSV file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parse flux-map CSV text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        let rows = read_rows(text, path)?;
        let (ci, cq) = (
            rows.column("id_a").unwrap_or(0),
            rows.column("iq_a").unwrap_or(1),
        );
        let (id_a, iq_a) = (axis(&rows, ci), axis(&rows, cq));
        let n = id_a.len() * iq_a.len();
        // Grid position of every row; duplicates and holes named.
        let mut at: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for (k, r) in rows.values.iter().enumerate() {
            let i = id_a.partition_point(|&x| x < r[ci]);
            let j = iq_a.partition_point(|&x| x < r[cq]);
            if let Some(first) = at.insert((i, j), k) {
                return Err(bad(
                    path,
                    format!(
                        "row {} repeats the grid point (id {}, iq {}) of row {}",
                        k + 2,
                        r[ci],
                        r[cq],
                        first + 2
                    ),
                ));
            }
        }
        if at.len() != n || id_a.len() < 2 || iq_a.len() < 2 {
            let missing = (0..iq_a.len())
                .flat_map(|j| (0..id_a.len()).map(move |i| (i, j)))
                .find(|p| !at.contains_key(p));
            let what = missing.map_or(
                "the grid needs at least 2 values of id and of iq".to_string(),
                |(i, j)| format!("the grid point (id {}, iq {}) is missing", id_a[i], iq_a[j]),
            );
            return Err(bad(path, format!("not a full rectangular grid: {what}")));
        }
        let grid_column = |name: &str| {
            rows.column(name).map(|c| {
                let mut v = vec![0.0; n];
                for (&(i, j), &k) in &at {
                    v[j * id_a.len() + i] = rows.values[k][c];
                }
                v
            })
        };
        // Each loss column is optional; once one is there, a missing one is zero loss.
        let losses = LOSS_COLUMNS.map(grid_column);
        let any = losses.iter().any(Option::is_some);
        let extrapolated =
            grid_column("extrapolated").map(|v| v.iter().map(|&x| x != 0.0).collect());
        let mut map = OwnedFluxMap {
            psi_d_wb: grid_column("psi_d_wb").unwrap_or_default(),
            psi_q_wb: grid_column("psi_q_wb").unwrap_or_default(),
            torque_nm: grid_column("torque_nm"),
            losses_w: losses.map(|l| match l {
                Some(v) => v,
                None if any => vec![0.0; n],
                None => Vec::new(),
            }),
            id_a,
            iq_a,
            mirrored: false,
            regularized: Vec::new(),
            smoothed: Vec::new(),
            extrapolated,
        };
        if map.iq_a[0] == 0.0 {
            map.mirror();
        }
        map.smooth_noise();
        map.regularize_noise();
        map.check_monotone(path, &rows, &at, (ci, cq))?;
        Ok(map)
    }

    /// Add the `iq < 0` half: ψd, the losses and `iq`-even; ψq and the torque odd.
    fn mirror(&mut self) {
        let n_id = self.id_a.len();
        let n_iq = self.iq_a.len();
        let rows_neg: Vec<usize> = (1..n_iq).rev().collect();
        let even = |v: &[f64]| -> Vec<f64> {
            rows_neg
                .iter()
                .flat_map(|&j| v[j * n_id..(j + 1) * n_id].iter().copied())
                .chain(v.iter().copied())
                .collect()
        };
        let odd = |v: &[f64]| -> Vec<f64> {
            rows_neg
                .iter()
                .flat_map(|&j| v[j * n_id..(j + 1) * n_id].iter().map(|x| -x))
                .chain(v.iter().copied())
                .collect()
        };
        self.iq_a = rows_neg
            .iter()
            .map(|&j| -self.iq_a[j])
            .chain(self.iq_a.iter().copied())
            .collect();
        self.psi_d_wb = even(&self.psi_d_wb);
        self.psi_q_wb = odd(&self.psi_q_wb);
        self.torque_nm = self.torque_nm.as_deref().map(odd);
        self.extrapolated = self.extrapolated.as_ref().map(|e| {
            let as_f: Vec<f64> = e.iter().map(|&b| f64::from(u8::from(b))).collect();
            even(&as_f).iter().map(|&x| x != 0.0).collect()
        });
        if !self.losses_w[0].is_empty() {
            self.losses_w = [0, 1, 2].map(|k| even(&self.losses_w[k]));
        }
        self.mirrored = true;
    }

    /// Smooth ψd and ψq where cross-validation finds measurement noise ([`crate::smooth`]),
    /// recording what changed; a mirrored map stays mirrored (ψd even, ψq odd in iq).
    fn smooth_noise(&mut self) {
        let psi_max = self
            .psi_d_wb
            .iter()
            .chain(&self.psi_q_wb)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let axes = (self.id_a.as_slice(), self.iq_a.as_slice());
        let d = crate::smooth::smooth(&self.psi_d_wb, axes, psi_max, "psi_d");
        let q = crate::smooth::smooth(&self.psi_q_wb, axes, psi_max, "psi_q");
        let mirrored = self.mirrored;
        let n_id = self.id_a.len();
        for ((values, parity), found) in [(&mut self.psi_d_wb, 1.0), (&mut self.psi_q_wb, -1.0)]
            .into_iter()
            .zip([d, q])
        {
            let Some((mut smoothed, report)) = found else {
                continue;
            };
            if mirrored {
                symmetrize(&mut smoothed, n_id, parity);
            }
            *values = smoothed;
            self.smoothed.push(report);
        }
    }

    /// Make ψd increase along id and ψq along iq where they fail by no more than measurement
    /// noise ([`crate::monotone`]), recording what changed; a map that fails by more is left
    /// as it is for [`Self::check_monotone`] to refuse.
    fn regularize_noise(&mut self) {
        use crate::monotone::{Axis, regularize};
        let (n_id, n_iq) = (self.id_a.len(), self.iq_a.len());
        let psi_max = self
            .psi_d_wb
            .iter()
            .chain(&self.psi_q_wb)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let (ids, iqs) = (self.id_a.clone(), self.iq_a.clone());
        let at = |k: usize| (ids[k % n_id], iqs[k / n_id]);
        let along_id = |j: usize, i: usize| j * n_id + i;
        let along_iq = |i: usize, j: usize| j * n_id + i;
        let d = Axis {
            name: "psi_d along id",
            x: &ids,
            lines: n_iq,
            index: &along_id,
            at: &at,
        };
        let q = Axis {
            name: "psi_q along iq",
            x: &iqs,
            lines: n_id,
            index: &along_iq,
            at: &at,
        };
        let (Some((psi_d, fd)), Some((psi_q, fq))) = (
            regularize(&self.psi_d_wb, &d, psi_max),
            regularize(&self.psi_q_wb, &q, psi_max),
        ) else {
            return;
        };
        self.psi_d_wb = psi_d;
        self.psi_q_wb = psi_q;
        self.regularized = fd.into_iter().chain(fq).collect();
    }

    /// ψd must increase along id and ψq along iq everywhere; errors name the file rows of the
    /// two neighbouring grid points.
    fn check_monotone(
        &self,
        path: &Path,
        rows: &Rows,
        at: &BTreeMap<(usize, usize), usize>,
        (ci, cq): (usize, usize),
    ) -> Result<(), Error> {
        let n_id = self.id_a.len();
        let row_of = |i: usize, j: usize| {
            let (id, iq) = (self.id_a[i], self.iq_a[j]);
            // The file row of this point (its mirror image for mirrored points).
            at.iter()
                .find(|&(_, &k)| {
                    let q = rows.values[k][cq];
                    rows.values[k][ci] == id && (q == iq || (self.mirrored && q == -iq))
                })
                .map_or(0, |(_, &k)| k + 2)
        };
        for j in 0..self.iq_a.len() {
            for i in 0..n_id - 1 {
                let (a, b) = (self.psi_d_wb[j * n_id + i], self.psi_d_wb[j * n_id + i + 1]);
                if b <= a {
                    return Err(bad(
                        path,
                        format!(
                            "rows {} and {}, column `psi_d_wb`: psi_d does not increase along id (d psi_d/d id <= 0 between id {} and {} at iq {})",
                            row_of(i, j),
                            row_of(i + 1, j),
                            self.id_a[i],
                            self.id_a[i + 1],
                            self.iq_a[j]
                        ),
                    ));
                }
            }
        }
        for j in 0..self.iq_a.len() - 1 {
            for i in 0..n_id {
                let (a, b) = (
                    self.psi_q_wb[j * n_id + i],
                    self.psi_q_wb[(j + 1) * n_id + i],
                );
                if b <= a {
                    return Err(bad(
                        path,
                        format!(
                            "rows {} and {}, column `psi_q_wb`: psi_q does not increase along iq (d psi_q/d iq <= 0 between iq {} and {} at id {}{})",
                            row_of(i, j),
                            row_of(i, j + 1),
                            self.iq_a[j],
                            self.iq_a[j + 1],
                            self.id_a[i],
                            if self.mirrored {
                                "; a row of iq < 0 is named by its mirror image's"
                            } else {
                                ""
                            }
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The borrowed map.
    pub fn map(&self) -> Result<FluxMap<'_>, lmc_core::FluxMapError> {
        FluxMap::new(
            &self.id_a,
            &self.iq_a,
            &self.psi_d_wb,
            &self.psi_q_wb,
            [&self.losses_w[0], &self.losses_w[1], &self.losses_w[2]],
        )
    }

    /// Whether `other` has the same current grid and the same columns.
    pub fn same_grid(&self, other: &OwnedFluxMap) -> bool {
        self.id_a == other.id_a
            && self.iq_a == other.iq_a
            && self.has_losses() == other.has_losses()
            && self.torque_nm.is_some() == other.torque_nm.is_some()
    }

    /// `(1 − w)·self + w·other`, value by value (fluxes, torque, loss columns): the map
    /// between two magnet temperatures. Both on the same grid ([`Self::same_grid`]).
    pub fn blend(&self, other: &OwnedFluxMap, w: f64) -> OwnedFluxMap {
        let mix = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + w * (y - x)).collect()
        };
        OwnedFluxMap {
            id_a: self.id_a.clone(),
            iq_a: self.iq_a.clone(),
            psi_d_wb: mix(&self.psi_d_wb, &other.psi_d_wb),
            psi_q_wb: mix(&self.psi_q_wb, &other.psi_q_wb),
            torque_nm: match (&self.torque_nm, &other.torque_nm) {
                (Some(a), Some(b)) => Some(mix(a, b)),
                _ => None,
            },
            losses_w: std::array::from_fn(|k| mix(&self.losses_w[k], &other.losses_w[k])),
            mirrored: self.mirrored,
            // A blend of two increasing maps increases: nothing more to regularise.
            regularized: Vec::new(),
            smoothed: Vec::new(),
            extrapolated: match (&self.extrapolated, &other.extrapolated) {
                (Some(a), Some(b)) => Some(a.iter().zip(b).map(|(x, y)| *x || *y).collect()),
                (a, b) => a.clone().or_else(|| b.clone()),
            },
        }
    }

    /// Whether the map has loss columns.
    pub fn has_losses(&self) -> bool {
        !self.losses_w[0].is_empty()
    }

    /// The map as CSV text (all grid points, both iq signs; the columns it has).
    pub fn to_csv(&self) -> String {
        let mut header = vec!["id_a", "iq_a", "psi_d_wb", "psi_q_wb"];
        if self.torque_nm.is_some() {
            header.push("torque_nm");
        }
        if self.has_losses() {
            header.extend(LOSS_COLUMNS);
        }
        if self.extrapolated.is_some() {
            header.push("extrapolated");
        }
        let mut s = header.join(",") + "\n";
        let n_id = self.id_a.len();
        for (j, iq) in self.iq_a.iter().enumerate() {
            for (i, id) in self.id_a.iter().enumerate() {
                let k = j * n_id + i;
                let mut v = vec![*id, *iq, self.psi_d_wb[k], self.psi_q_wb[k]];
                if let Some(t) = &self.torque_nm {
                    v.push(t[k]);
                }
                if self.has_losses() {
                    v.extend(self.losses_w.iter().map(|l| l[k]));
                }
                if let Some(e) = &self.extrapolated {
                    v.push(f64::from(u8::from(e[k])));
                }
                let row: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
                s.push_str(&row.join(","));
                s.push('\n');
            }
        }
        s
    }

    /// Where the FEA torque differs from `(3/2)(p/2)(ψd·iq − ψq·id)` by more than 1 % of the
    /// map's largest torque: `(id, iq, fea, computed)` of the worst point.
    pub fn torque_mismatch(&self, poles: u32) -> Option<(f64, f64, f64, f64)> {
        let t = self.torque_nm.as_ref()?;
        let k = lmc_core::conventions::torque_const(poles);
        let n_id = self.id_a.len();
        let peak = t.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let mut worst = None;
        let mut worst_d = 0.01 * peak;
        for (j, &iq) in self.iq_a.iter().enumerate() {
            for (i, &id) in self.id_a.iter().enumerate() {
                let m = j * n_id + i;
                let computed = k * (self.psi_d_wb[m] * iq - self.psi_q_wb[m] * id);
                if (computed - t[m]).abs() > worst_d {
                    worst_d = (computed - t[m]).abs();
                    worst = Some((id, iq, t[m], computed));
                }
            }
        }
        worst
    }
}

/// `path` relative to the folder of `toml_path` (absolute paths stay).
pub fn beside(toml_path: &Path, path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        toml_path.parent().unwrap_or(Path::new(".")).join(p)
    }
}

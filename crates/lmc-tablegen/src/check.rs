//! The cross-checks of a generated table, run over every grid point in parallel, and the
//! summaries (verdicts) the CLI prints. The table fails only on a real disagreement: a
//! point that is infeasible, or one that a feasible point beats by more than the
//! certificate's gap ([`crate::certificate`], [`crate::scan`]).
use indicatif::{ParallelProgressIterator, ProgressBar};
use lmc_io::AnyMotor;
use rayon::prelude::*;

use crate::certificate::{Certificate, Verdict, certify};
use crate::generate::{Generated, GridPoint};
use crate::scan::{ScanRow, ScanVerdict, scan_point};

/// Run `check` on every grid point in parallel, advancing `progress`.
fn each_point<T: Send>(
    g: &Generated,
    progress: &ProgressBar,
    check: impl Fn(&GridPoint) -> T + Sync + Send,
) -> Vec<T> {
    progress.set_length(g.points.len() as u64);
    g.points
        .par_iter()
        .progress_with(progress.clone())
        .map(check)
        .collect()
}

/// The constant-parameter motor, where the KKT certificate and the paper's scan hold (the
/// loss is a convex quadratic in the currents there).
fn convex(g: &Generated) -> Option<&lmc_core::Motor> {
    match &g.motor {
        AnyMotor::Constant(m) => Some(&m.motor),
        AnyMotor::FluxMap(_) => None,
    }
}

/// Certify every grid point of `g` at the table's Vdc; `None` where the certificate does
/// not hold (a non-convex loss: any kind but constant parameters).
pub fn certify_table(g: &Generated, progress: &ProgressBar) -> Option<Vec<Certificate>> {
    let motor = convex(g)?;
    let vdc = motor.params().drive.vdc;
    Some(each_point(g, progress, |p| {
        certify(motor, p.torque_nm, p.speed_rpm, vdc, (p.op.id_a, p.op.iq_a))
    }))
}

/// Scan every grid point of `g` at the table's Vdc: the paper's scanning method for
/// constant parameters, the dense two-level scan ([`crate::dense_scan`]) for any other kind.
pub fn scan_table(g: &Generated, progress: &ProgressBar) -> Vec<ScanRow> {
    let Some(motor) = convex(g) else {
        return crate::dense_scan::scan_grid(g, progress);
    };
    let vdc = motor.params().drive.vdc;
    each_point(g, progress, |p| {
        scan_point(motor, p.torque_nm, p.speed_rpm, vdc, (p.op.id_a, p.op.iq_a))
    })
}

/// What the KKT certificate found over a table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KktSummary {
    /// Points checked.
    pub points: usize,
    /// Points certified.
    pub certified: usize,
    /// Points left uncertified (clarabel's failure, not the table's).
    pub uncertified: usize,
    /// Points infeasible beyond the tolerance.
    pub infeasible: usize,
    /// Points beaten by a feasible clarabel point.
    pub beaten: usize,
    /// Points that needed more than one clarabel solve.
    pub resolved: usize,
    /// Largest `(loss − bound)/loss` over certified points with a loss above the gap
    /// floor (relative).
    pub worst_gap_rel: f64,
    /// Largest `(loss − bound)/allowed gap` over certified points (≤ 1).
    pub worst_gap_fraction: f64,
    /// Largest `max(|Δid|, |Δiq|)` to clarabel's point (A), reported only.
    pub worst_current_diff_a: f64,
    /// Points whose current differs beyond the tolerance where the valley is steep.
    pub current_disagreements: usize,
    /// Points where clarabel's solution has the voltage limit active.
    pub voltage_active: usize,
    /// Points where clarabel's solution has the current limit active.
    pub current_active: usize,
}

impl KktSummary {
    /// Summarise `certs`.
    pub fn of(certs: &[Certificate]) -> KktSummary {
        let mut s = KktSummary {
            points: certs.len(),
            ..KktSummary::default()
        };
        for c in certs {
            match c.verdict {
                Verdict::Certified => {
                    s.certified += 1;
                    if c.loss_w > c.allowed_gap_w {
                        s.worst_gap_rel = s.worst_gap_rel.max(c.gap_rel());
                    }
                    s.worst_gap_fraction = s.worst_gap_fraction.max(c.gap_w() / c.allowed_gap_w);
                }
                Verdict::Uncertified => s.uncertified += 1,
                Verdict::Infeasible => s.infeasible += 1,
                Verdict::Beaten => s.beaten += 1,
            }
            s.resolved += usize::from(c.attempts > 1);
            if c.current_diff_a().is_finite() {
                s.worst_current_diff_a = s.worst_current_diff_a.max(c.current_diff_a());
            }
            s.current_disagreements += usize::from(c.current_disagrees());
            s.voltage_active += usize::from(c.kkt.voltage_active);
            s.current_active += usize::from(c.kkt.current_active);
        }
        s
    }

    /// Whether the table passes: no infeasible and no beaten point.
    pub fn passed(&self) -> bool {
        self.infeasible == 0 && self.beaten == 0
    }
}

/// What the scan found over a table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScanSummary {
    /// Points checked.
    pub points: usize,
    /// Points with at least one feasible mesh point.
    pub scanned: usize,
    /// Points a mesh point beat beyond the gap.
    pub beaten: usize,
    /// Largest `|id_scan − id|` (A), reported only.
    pub worst_id_diff_a: f64,
    /// Largest `(loss − loss_scan)/loss_scan` (≤ 0: the mesh never beat the table).
    pub worst_gain_rel: f64,
    /// The mesh step (A).
    pub step_a: f64,
}

impl ScanSummary {
    /// Summarise `rows`.
    pub fn of(rows: &[ScanRow]) -> ScanSummary {
        let mut s = ScanSummary {
            points: rows.len(),
            worst_gain_rel: f64::NEG_INFINITY,
            step_a: rows.first().map_or(f64::NAN, |r| r.step_a),
            ..ScanSummary::default()
        };
        for r in rows.iter().filter(|r| r.verdict != ScanVerdict::Unscanned) {
            s.scanned += 1;
            s.beaten += usize::from(r.verdict == ScanVerdict::Beaten);
            s.worst_id_diff_a = s.worst_id_diff_a.max((r.id_scan_a - r.id_a).abs());
            s.worst_gain_rel = s.worst_gain_rel.max(r.gain_rel());
        }
        s
    }

    /// Whether the table passes: no mesh point beat it.
    pub fn passed(&self) -> bool {
        self.beaten == 0
    }
}

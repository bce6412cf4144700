//! `report.html`: one self-contained page (inline SVG drawn with plotters, no network, no
//! JavaScript) for a motor of either kind: the envelope and its regions, the table's id and
//! iq surfaces, the efficiency map, the LMC − MTPA loss difference, the machine's flux
//! linkages and incremental inductances over the current plane, the cross-check residuals
//! (KKT certificate gaps where it holds, scan margins) and the motor's parameters. The page is well-formed XML (polyglot HTML), so any XML parser reads it.
use std::fmt::Write as _;

use lmc_core::MachineModel;
use lmc_core::constant::envelope::EnvelopeRegion;
use lmc_core::model::FluxAndInductance;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::certificate::{Certificate, Verdict};
use crate::efficiency::MapPoint;
use crate::generate::Generated;
use crate::ratings::Ratings;
use crate::scan::{ScanRow, ScanVerdict};
use crate::temperature_check::TemperatureRow;
use crate::tick_check::TickStats;

/// Pixel size of each plot.
const SIZE: (u32, u32) = (640, 420);
/// Axis label text.
const LABELS: (&str, u32) = ("sans-serif", 14);

/// A plot failed to draw (plotters' error, as text).
#[derive(Debug, thiserror::Error)]
#[error("report: drawing {what} failed: {message}")]
pub struct DrawError {
    /// Which plot.
    pub what: &'static str,
    /// plotters' message.
    pub message: String,
}

fn draw_err<E: std::fmt::Debug>(what: &'static str) -> impl Fn(E) -> DrawError {
    move |e| DrawError {
        what,
        message: format!("{e:?}"),
    }
}

/// The axes of the operating plane: speed and torque.
pub const OPERATING_AXES: (&str, &str) = ("speed (rpm)", "torque (N·m)");
/// The axes of the current plane.
pub const CURRENT_AXES: (&str, &str) = ("id (A)", "iq (A)");

/// One cell of a map: the four corners in the map's axes and its value.
pub struct Cell {
    /// Corners, in order around the cell.
    pub corners: [(f64, f64); 4],
    /// The value the cell is coloured by.
    pub value: f64,
}

/// Colour of `v` in `[lo, hi]` (viridis).
fn colour(v: f64, lo: f64, hi: f64) -> RGBColor {
    let f = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    ViridisRGB::get_color(f.clamp(0.0, 1.0) as f32)
}

/// A filled map of `cells` on `axes` (x and y labels) with a colour bar; `unit` labels the
/// bar. The colour range is that of the values, its lower end raised to `floor` if given
/// (values below take the lowest colour). Axes span the cells (from 0 where all are ≥ 0).
pub fn map_svg(
    title: &str,
    unit: &str,
    axes: (&str, &str),
    cells: &[Cell],
    floor: Option<f64>,
) -> Result<String, DrawError> {
    let what = "a map";
    let finite = cells.iter().map(|c| c.value).filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 1.0) };
    let lo = floor.map_or(lo, |f| f.max(lo).min(hi));
    let corners = cells.iter().flat_map(|c| c.corners);
    let (xmin, xmax, ymin, ymax) = corners.fold((0.0f64, 1e-9f64, 0.0f64, 1e-9f64), |r, (a, b)| {
        (r.0.min(a), r.1.max(a), r.2.min(b), r.3.max(b))
    });
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err(what))?;
        let (main, bar) = root.split_horizontally(SIZE.0 - 110);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d(xmin..xmax, ymin..ymax * 1.02)
            .map_err(draw_err(what))?;
        chart
            .configure_mesh()
            .x_desc(axes.0)
            .y_desc(axes.1)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style(LABELS)
            .draw()
            .map_err(draw_err(what))?;
        chart
            .draw_series(
                cells
                    .iter()
                    .filter(|c| c.value.is_finite())
                    .map(|c| Polygon::new(c.corners.to_vec(), colour(c.value, lo, hi).filled())),
            )
            .map_err(draw_err(what))?;
        colour_bar(&bar, unit, lo, hi).map_err(draw_err(what))?;
        root.present().map_err(draw_err(what))?;
    }
    Ok(svg)
}

/// A tick label with as many decimals as a range of `span` needs.
fn tick(v: f64, span: f64) -> String {
    let decimals = (2.0 - span.abs().max(1e-12).log10()).clamp(0.0, 6.0) as usize;
    format!("{v:.decimals$}")
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    unit: &str,
    lo: f64,
    hi: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut bar = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(44)
        .margin_right(8)
        .y_label_area_size(62)
        .build_cartesian_2d(0.0..1.0, lo..lo + span)?;
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc(unit)
        .y_label_formatter(&|v| tick(*v, span))
        .label_style(LABELS)
        .draw()?;
    let steps = 64;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (
            lo + span * k as f64 / steps as f64,
            lo + span * (k + 1) as f64 / steps as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            colour(0.5 * (a + b), lo, lo + span).filled(),
        )
    }))?;
    Ok(())
}

/// The envelope: maximum torque against speed, each speed node marked by its region.
pub fn envelope_svg(g: &Generated) -> Result<String, DrawError> {
    let what = "the envelope";
    let l = g.layout;
    let rpm_max = g.motor.drive().rpm_max;
    let pts: Vec<(f64, f64, EnvelopeRegion)> = g
        .envelope
        .iter()
        .enumerate()
        .map(|(i, e)| (l.speed_rpm(rpm_max, i), e.torque_nm, e.region))
        .collect();
    let tmax = pts.iter().map(|p| p.1).fold(1e-9, f64::max);
    let axes = ("Envelope at the table's Vdc", "maximum torque (N·m)");
    speed_torque_svg(what, axes, (rpm_max, tmax), |chart| {
        chart
            .draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), &BLACK))
            .map_err(draw_err(what))?;
        let palette = [&BLUE, &RED, &GREEN, &MAGENTA];
        for (k, &region) in EnvelopeRegion::ALL.iter().enumerate() {
            let c = palette[k % palette.len()];
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| p.2 == region)
                        .map(|p| Circle::new((p.0, p.1), 4, c.filled())),
                )
                .map_err(draw_err(what))?
                .label(region.name())
                .legend(move |(x, y)| Circle::new((x, y), 4, c.filled()));
        }
        Ok(())
    })
}

/// The chart of [`speed_torque_svg`]: torque against speed.
type SpeedTorqueChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One SVG of torque (N·m, 0 … 1.05·`tmax`) against speed (rpm, 0 … `rpm_max`) titled
/// `caption`, the y axis `y_desc`: axes and mesh, the series `draw` adds, their legend.
fn speed_torque_svg(
    what: &'static str,
    (caption, y_desc): (&str, &str),
    (rpm_max, tmax): (f64, f64),
    draw: impl FnOnce(&mut SpeedTorqueChart<'_, '_>) -> Result<(), DrawError>,
) -> Result<String, DrawError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err(what))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d(0.0..rpm_max, 0.0..tmax * 1.05)
            .map_err(draw_err(what))?;
        chart
            .configure_mesh()
            .x_desc("speed (rpm)")
            .y_desc(y_desc)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style(LABELS)
            .draw()
            .map_err(draw_err(what))?;
        draw(&mut chart)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(draw_err(what))?;
        root.present().map_err(draw_err(what))?;
    }
    Ok(svg)
}

/// A histogram of `log10(values)` (values ≤ 0 counted in the lowest bin).
pub fn log_histogram_svg(title: &str, x_desc: &str, values: &[f64]) -> Result<String, DrawError> {
    let what = "a histogram";
    let (lo, hi) = (-16i32, 0i32);
    let mut counts = vec![0u32; (hi - lo) as usize];
    for &v in values {
        let b = if v > 0.0 {
            v.log10().floor() as i32
        } else {
            lo
        };
        counts[(b.clamp(lo, hi - 1) - lo) as usize] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err(what))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d(lo..hi, 0u32..top + top / 10 + 1)
            .map_err(draw_err(what))?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("points")
            .label_style(LABELS)
            .draw()
            .map_err(draw_err(what))?;
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &n)| {
                let x = lo + k as i32;
                Rectangle::new([(x, 0), (x + 1, n)], BLUE.mix(0.7).filled())
            }))
            .map_err(draw_err(what))?;
        root.present().map_err(draw_err(what))?;
    }
    Ok(svg)
}

/// The cells of the table grid (speed × τ) coloured by `value` of each grid point (the
/// mean of the cell's four corners).
fn table_cells(g: &Generated, value: impl Fn(usize) -> f64) -> Vec<Cell> {
    let l = g.layout;
    let at = |i: usize, j: usize| {
        let p = &g.points[i * l.n_torque + j];
        (p.speed_rpm, p.torque_nm)
    };
    let mut cells = Vec::new();
    for i in 0..l.n_speed - 1 {
        for j in 0..l.n_torque - 1 {
            let k = |i: usize, j: usize| value(i * l.n_torque + j);
            cells.push(Cell {
                corners: [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)],
                value: 0.25 * (k(i, j) + k(i + 1, j) + k(i + 1, j + 1) + k(i, j + 1)),
            });
        }
    }
    cells
}

/// The cells of the efficiency-map grid coloured by `value` (NaN beyond the envelope).
fn map_cells(map: &[MapPoint], value: impl Fn(&MapPoint) -> Option<f64>) -> Vec<Cell> {
    let nt = map
        .iter()
        .take_while(|p| p.speed_rpm == map[0].speed_rpm)
        .count();
    if nt < 2 || map.len() < 2 * nt {
        return Vec::new();
    }
    let ns = map.len() / nt;
    let mut cells = Vec::new();
    for i in 0..ns - 1 {
        for j in 0..nt - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let vals: Vec<Option<f64>> = corners
                .iter()
                .map(|&(a, b)| value(&map[a * nt + b]))
                .collect();
            let v = if vals.iter().all(Option::is_some) {
                vals.iter().flatten().sum::<f64>() / 4.0
            } else {
                f64::NAN
            };
            let c = corners.map(|(a, b)| (map[a * nt + b].speed_rpm, map[a * nt + b].torque_nm));
            cells.push(Cell {
                corners: c,
                value: v,
            });
        }
    }
    cells
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The parameters as an HTML table.
fn parameter_table(g: &Generated) -> String {
    let mut t = String::from(
        "<table><tr><th>parameter</th><th>value</th><th>unit</th><th>meaning</th></tr>",
    );
    for (name, value, unit, doc) in g.motor.parameters() {
        let _ = write!(
            t,
            "<tr><td>{name}</td><td>{value}</td><td>{}</td><td>{}</td></tr>",
            escape(unit),
            escape(doc)
        );
    }
    let _ = write!(
        t,
        "<tr><td>voltage_model</td><td>{}</td><td></td><td>voltage limit model</td></tr></table>",
        g.motor.drive().voltage_model.name()
    );
    t
}

/// Nodes per axis of the machine's flux and inductance maps.
const MACHINE_NODES: usize = 25;

/// Cells over the current plane `id ∈ [−Imax, 0]`, `iq ∈ [0, Imax]` coloured by `value` of
/// the machine's flux and incremental inductances there ([`MachineModel::flux_and_inductance`]).
fn machine_cells(g: &Generated, value: impl Fn(&FluxAndInductance) -> f64) -> Vec<Cell> {
    let i_max = g.motor.drive().i_max;
    let n = MACHINE_NODES;
    let at = |i: usize, j: usize| {
        let (id, iq) = (
            -i_max + i_max * i as f64 / (n - 1) as f64,
            i_max * j as f64 / (n - 1) as f64,
        );
        ((id, iq), value(&g.motor.flux_and_inductance(id, iq)))
    };
    let mut cells = Vec::with_capacity((n - 1) * (n - 1));
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let c = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            cells.push(Cell {
                corners: c.map(|p| p.0),
                value: c.iter().map(|p| p.1).sum::<f64>() / 4.0,
            });
        }
    }
    cells
}

/// One machine map: caption, title, unit and the value it shows.
type MachineMap = (
    &'static str,
    &'static str,
    &'static str,
    fn(&FluxAndInductance) -> f64,
);

/// The machine: flux linkages and incremental inductances over the current plane (for a
/// flux map, its interpolant; for constant parameters, flat `Ld`, `Lq`).
fn machine_figures(g: &Generated) -> Result<Vec<(String, String)>, DrawError> {
    let maps: [MachineMap; 4] = [
        ("Machine: d-axis flux linkage", "psi_d (Wb)", "Wb", |f| {
            f.0[0]
        }),
        ("Machine: q-axis flux linkage", "psi_q (Wb)", "Wb", |f| {
            f.0[1]
        }),
        (
            "Machine: incremental inductance d",
            "dpsi_d/did (mH)",
            "mH",
            |f| 1e3 * f.1[0][0],
        ),
        (
            "Machine: incremental inductance q",
            "dpsi_q/diq (mH)",
            "mH",
            |f| 1e3 * f.1[1][1],
        ),
    ];
    maps.iter()
        .map(|(caption, title, unit, v)| {
            let svg = map_svg(title, unit, CURRENT_AXES, &machine_cells(g, v), None)?;
            Ok((caption.to_string(), svg))
        })
        .collect()
}

/// A square of the map's least node spacing around each `(id, iq, value)`.
fn node_squares(
    map: &lmc_io::OwnedFluxMap,
    nodes: impl Iterator<Item = (f64, f64, f64)>,
) -> Vec<Cell> {
    let step = |a: &[f64]| {
        a.windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
    };
    let (hd, hq) = (0.5 * step(&map.id_a), 0.5 * step(&map.iq_a));
    nodes
        .map(|(id, iq, value)| Cell {
            corners: [
                (id - hd, iq - hq),
                (id + hd, iq - hq),
                (id + hd, iq + hq),
                (id - hd, iq + hq),
            ],
            value,
        })
        .collect()
}

/// Where a measured map was made monotone ([`lmc_io::monotone`]): a square per changed node,
/// its colour the change (mWb); `None` for a map read as it was.
fn regularization_figure(g: &Generated) -> Result<Option<(String, String)>, DrawError> {
    let lmc_io::AnyMotor::FluxMap(m) = &g.motor else {
        return Ok(None);
    };
    let map = m.map();
    if map.regularized.is_empty() {
        return Ok(None);
    }
    let changed = map.regularized.iter().flat_map(|r| r.changed.iter());
    let cells = node_squares(map, changed.map(|&(id, iq, w)| (id, iq, 1e3 * w)));
    let what: Vec<String> = map.regularized.iter().map(|r| r.to_string()).collect();
    let caption = format!(
        "Measured map made monotone where it was not (measurement noise): {}",
        what.join("; ")
    );
    let svg = map_svg(
        "|change| of the flux (mWb) at the nodes the fit moved",
        "mWb",
        CURRENT_AXES,
        &cells,
        None,
    )?;
    Ok(Some((caption, svg)))
}

/// Where a measured map is not conservative beyond its noise
/// ([`lmc_io::map_findings::reciprocity`]): a square per inner node, its colour
/// `|∂ψd/∂iq − ∂ψq/∂id|` (mH); `None` for a map conservative within its noise.
fn reciprocity_figure(g: &Generated) -> Result<Option<(String, String)>, DrawError> {
    let lmc_io::AnyMotor::FluxMap(m) = &g.motor else {
        return Ok(None);
    };
    let map = m.map();
    let Some(r) = lmc_io::map_findings::reciprocity(map).filter(|r| r.beyond_noise) else {
        return Ok(None);
    };
    let (gaps, _) = lmc_io::map_findings::reciprocity_gaps(map);
    let cells = node_squares(map, gaps.iter().map(|n| (n.at.0, n.at.1, 1e3 * n.gap_h)));
    let caption = format!("Measured map {r}");
    let svg = map_svg(
        "|dpsi_d/diq - dpsi_q/did| (mH) at the inner nodes",
        "mH",
        CURRENT_AXES,
        &cells,
        None,
    )?;
    Ok(Some((caption, svg)))
}

/// The ratings on one speed axis: the electrical envelope and the S1 and short-time
/// envelopes limited by the winding and magnet temperatures ([`crate::ratings`]).
pub fn ratings_svg(r: &Ratings) -> Result<String, DrawError> {
    let what = "the ratings";
    let rpm_max = r.speeds_rpm.last().copied().unwrap_or(1.0).max(1.0);
    let tmax = r.electrical_nm.iter().copied().fold(1e-9, f64::max);
    let axes = ("Electrical and thermal envelopes", "torque held (N·m)");
    speed_torque_svg(what, axes, (rpm_max, tmax), |chart| {
        let electrical = r
            .speeds_rpm
            .iter()
            .copied()
            .zip(r.electrical_nm.iter().copied());
        chart
            .draw_series(LineSeries::new(electrical, BLACK.stroke_width(2)))
            .map_err(draw_err(what))?
            .label("electrical")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK));
        let palette = [&RED, &MAGENTA, &GREEN, &BLUE];
        for (k, (duration, torques)) in r.curves.iter().enumerate() {
            let c = palette[k % palette.len()];
            let name = duration.map_or("S1 (continuous)".to_string(), |d| format!("{d} s"));
            let pts = r.speeds_rpm.iter().copied().zip(torques.iter().copied());
            chart
                .draw_series(LineSeries::new(pts, c))
                .map_err(draw_err(what))?
                .label(name)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], c));
        }
        Ok(())
    })
}

/// The whole page.
pub fn report_html(
    g: &Generated,
    map: &[MapPoint],
    kkt: Option<&[Certificate]>,
    scan: Option<&[ScanRow]>,
    temperatures: Option<&[TemperatureRow]>,
    tick: Option<&TickStats>,
    ratings: Option<&Ratings>,
) -> Result<String, DrawError> {
    let mut figures: Vec<(String, String)> =
        vec![("Envelope and regions".into(), envelope_svg(g)?)];
    if let Some(r) = ratings.filter(|r| r.curves.len() > 1) {
        figures.push((
            "Ratings: S1, 60 s, 30 s and 10 s from the zero-torque steady state (winding and magnet limits of [thermal]) and the electrical envelope".into(),
            ratings_svg(r)?,
        ));
    }
    figures.extend([
        (
            "Table: d current of the loss-minimizing point".into(),
            map_svg(
                "id (A) at the table's Vdc",
                "id (A)",
                OPERATING_AXES,
                &table_cells(g, |k| g.points[k].op.id_a),
                None,
            )?,
        ),
        (
            "Table: q current".into(),
            map_svg(
                "iq (A) at the table's Vdc",
                "iq (A)",
                OPERATING_AXES,
                &table_cells(g, |k| g.points[k].op.iq_a),
                None,
            )?,
        ),
        (
            "Efficiency map under LMC (paper Fig. 12)".into(),
            map_svg(
                "motor efficiency (below 0.8 darkest)",
                "efficiency",
                OPERATING_AXES,
                &map_cells(map, |p| p.efficiency()),
                Some(0.8),
            )?,
        ),
        (
            "LMC loss − MTPA loss (negative: LMC saves), against MTPA with exact field weakening"
                .into(),
            map_svg(
                "LMC loss − MTPA loss (W; negative: LMC saves)",
                "W",
                OPERATING_AXES,
                &map_cells(map, MapPoint::lmc_minus_mtpa_w),
                None,
            )?,
        ),
    ]);
    figures.extend(machine_figures(g)?);
    figures.extend(regularization_figure(g)?);
    figures.extend(reciprocity_figure(g)?);
    if let Some(certs) = kkt {
        let gaps: Vec<f64> = certs
            .iter()
            .filter(|c| c.verdict == Verdict::Certified)
            .map(|c| c.gap_rel().max(0.0))
            .collect();
        figures.push((
            format!(
                "KKT certificate: {} of {} points certified",
                gaps.len(),
                certs.len()
            ),
            log_histogram_svg(
                "certified gap (loss − lower bound)/loss",
                "log10 gap",
                &gaps,
            )?,
        ));
    }
    if let Some(rows) = scan {
        let excess: Vec<f64> = rows
            .iter()
            .filter(|r| r.verdict != ScanVerdict::Unscanned)
            .map(|r| -r.gain_rel())
            .collect();
        figures.push((
            format!("Scan check: {} points scanned", excess.len()),
            log_histogram_svg(
                "best mesh loss above the table's (relative)",
                "log10 excess",
                &excess,
            )?,
        ));
    }
    let mut body = String::new();
    for (k, (title, svg)) in figures.iter().enumerate() {
        // Drop plotters' XML declaration: the page carries the namespace.
        let svg = svg.trim_start_matches(|c| c != '<');
        let svg = match svg.strip_prefix("<?xml") {
            Some(rest) => rest.split_once("?>").map_or(rest, |(_, r)| r),
            None => svg,
        };
        let _ = write!(
            body,
            "<figure id=\"plot-{k}\"><figcaption>{}</figcaption>{svg}</figure>",
            escape(title)
        );
    }
    let name = escape(g.motor.name());
    let savings = crate::efficiency::objective_savings(&g.motor, map)
        .map(|s| saving_table(&s))
        .unwrap_or_default();
    let verdicts = verdict_table(kkt, scan, tick) + &envelope_table(g) + &loss_split_table(g);
    Ok(format!(
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head><meta charset=\"utf-8\"/><title>lmc table report: {name}</title><style>body{{font-family:sans-serif;max-width:1360px;margin:auto}}figure{{display:inline-block;margin:8px}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head><body><h1>lmc table report: {name}</h1><p>{} speeds × {} torques at {} V, 0 ..= {} rpm; voltage limit {:.2} V = (1 − voltage_reserve {}) × modulation_limit {} × Vdc/√3.</p>{verdicts}<h2>Motor</h2>{}{}{savings}<h2>Plots</h2>{body}</body></html>\n",
        g.layout.n_speed,
        g.layout.n_torque,
        g.motor.drive().vdc,
        g.motor.drive().rpm_max,
        g.motor.vmax(g.motor.drive().vdc),
        g.motor.drive().voltage_reserve,
        g.motor.drive().modulation_limit,
        parameter_table(g),
        temperatures.map(temperature_table).unwrap_or_default(),
    ))
}

/// The checks' verdicts, as the terminal prints them: KKT certificate, scan, per-tick.
fn verdict_table(
    kkt: Option<&[Certificate]>,
    scan: Option<&[ScanRow]>,
    tick: Option<&TickStats>,
) -> String {
    let verdict = |ok: bool| if ok { "PASS" } else { "FAIL" };
    let mut s = String::from(
        "<h2>Checks</h2><table><tr><th>check</th><th>verdict</th><th>what it found</th></tr>",
    );
    if let Some(c) = kkt {
        let k = crate::check::KktSummary::of(c);
        let _ = write!(
            s,
            "<tr><td>KKT certificate (clarabel)</td><td>{}</td><td>{} points: {} certified, {} uncertified, {} infeasible, {} beaten; worst certified gap {:.2e} of the loss</td></tr>",
            verdict(k.passed()),
            k.points,
            k.certified,
            k.uncertified,
            k.infeasible,
            k.beaten,
            k.worst_gap_rel
        );
    }
    if let Some(r) = scan {
        let k = crate::check::ScanSummary::of(r);
        let _ = write!(
            s,
            "<tr><td>scan</td><td>{}</td><td>{} points scanned, {} beaten; worst |d id| {:.3} A</td></tr>",
            verdict(k.passed()),
            k.scanned,
            k.beaten,
            k.worst_id_diff_a
        );
    }
    if let Some(t) = tick {
        let ok = t.within_limits(crate::tick_check::TICK_LIMIT_TOLERANCE);
        let _ = write!(
            s,
            "<tr><td>per tick (verdict on the limits only)</td><td>{}</td><td>{}</td></tr>",
            verdict(ok),
            escape(&t.summary())
        );
    }
    s + "</table>"
}

/// The envelope at the table's Vdc: maximum torque, power and region at the table's speeds.
fn envelope_table(g: &Generated) -> String {
    let d = g.motor.drive();
    let mut s = String::from(
        "<h2>Envelope</h2><table><tr><th>speed (rpm)</th><th>Tmax (N·m)</th><th>Pmax (kW)</th><th>region</th></tr>",
    );
    let step = (g.layout.n_speed / 8).max(1);
    for (i, e) in g.envelope.iter().enumerate() {
        if i % step == 0 || i + 1 == g.layout.n_speed {
            let rpm = g.layout.speed_rpm(d.rpm_max, i);
            let kw = e.torque_nm * rpm * lmc_core::conventions::RPM_TO_RAD_S / 1e3;
            let _ = write!(
                s,
                "<tr><td>{rpm:.0}</td><td>{:.2}</td><td>{kw:.2}</td><td>{}</td></tr>",
                e.torque_nm,
                e.region.name()
            );
        }
    }
    s + "</table>"
}

/// The loss split at the corner and at top speed, and the loss-model warnings
/// ([`crate::loss_split`]).
fn loss_split_table(g: &Generated) -> String {
    let Ok(points) = crate::loss_split::loss_split(&g.motor) else {
        return String::new();
    };
    let mut s = String::from(
        "<h2>Loss split</h2><p>At the loss-minimizing current and the table's Vdc, at peak torque: the corner (base speed) and top speed.</p><table><tr><th>point</th><th>speed (rpm)</th><th>torque (N·m)</th><th>shaft (kW)</th><th>copper (W)</th><th>iron (W)</th><th>stray (W)</th><th>inverter (W)</th><th>drive efficiency</th></tr>",
    );
    for p in &points {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{:.0}</td><td>{:.2}</td><td>{:.2}</td><td>{:.0}</td><td>{:.0}</td><td>{:.0}</td><td>{:.0}</td><td>{:.2} %</td></tr>",
            p.point,
            p.speed_rpm,
            p.torque_nm,
            p.shaft_w / 1e3,
            p.copper_w,
            p.iron_w,
            p.stray_w,
            p.inverter_w,
            100.0 * p.drive_efficiency()
        );
    }
    s.push_str("</table>");
    for w in points.iter().flat_map(|p| p.warnings()) {
        let _ = write!(s, "<p><strong>Warning:</strong> {}</p>", escape(&w));
    }
    s
}

/// The saving of each objective against MTPA with exact field weakening, split into the
/// motor's and the inverter's loss (mean over the efficiency map's points).
fn saving_table(rows: &[crate::efficiency::ObjectiveSaving]) -> String {
    let mut s = String::from(
        "<h2>Saving against MTPA by objective</h2><p>Mean over the efficiency map's points within the envelope, at the table's Vdc: the loss each objective saves against MTPA with exact field weakening (W; negative: it costs more). The motor objective minimizes the motor's loss alone (the paper's); the drive objective motor + inverter loss (the motor file's <code>[inverter]</code>).</p><table><tr><th>objective</th><th>points</th><th>motor loss saved (W)</th><th>inverter loss saved (W)</th><th>motor + inverter saved (W)</th></tr>",
    );
    for r in rows {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td></tr>",
            r.objective.name(),
            r.points,
            r.motor_w,
            r.inverter_w,
            r.motor_w + r.inverter_w
        );
    }
    s + "</table>"
}

/// The table set's section: per magnet temperature the envelope (maximum torque at five
/// speeds) and the per-tick check of the set beside one table made at the reference
/// temperature.
fn temperature_table(rows: &[TemperatureRow]) -> String {
    let mut s = String::from(
        "<h2>Magnet temperature</h2><p>Per magnet temperature: the envelope at the table's Vdc, and random requests at 60–100 % Vdc through the set's working table (blended at that temperature, as firmware does) and through the one table made at the reference temperature, each judged on the motor at that temperature.</p><table><tr><th>magnet °C</th><th>Tmax (N·m) at 0, ¼, ½, ¾, 1 of rpm_max</th><th>set: torque error max</th><th>set: beyond voltage limit max</th><th>set: excess loss p99</th><th>one table: torque error max</th><th>one table: beyond voltage limit max</th></tr>",
    );
    for r in rows {
        let env: Vec<String> = r.envelope.iter().map(|e| format!("{:.1}", e.1)).collect();
        let _ = write!(
            s,
            "<tr><td>{:.1}{}</td><td>{}</td><td>{:.3} %</td><td>{:.3} %</td><td>{:.3} %</td><td>{:.2} %</td><td>{:.2} %</td></tr>",
            r.magnet_temp_c,
            if r.is_slice { "" } else { " (between slices)" },
            env.join(", "),
            100.0 * r.set.torque_error_max,
            100.0 * r.set.voltage_excess_max,
            100.0 * r.set.excess_quantile(0.99),
            100.0 * r.single.torque_error_max,
            100.0 * r.single.voltage_excess_max
        );
    }
    s + "</table>"
}

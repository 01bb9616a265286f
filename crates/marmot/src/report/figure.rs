//! Declarative figures, rendered to SVG with `plotters`: the plots every
//! command writes into `--out DIR` (errors inside their prescribed-performance
//! envelopes, edge distances between their bounds, tubes, timelines).
//!
//! A command describes *what* to show (lines, envelopes, bounds, intervals);
//! this module decides *how*: axis ranges, colours, legends, and decimation of
//! long series, so that every figure of Marmot looks alike. The SVG backend
//! writes `<text>` elements and leaves fonts to the viewer, so no font library
//! is needed.

use std::ops::Range;

use plotters::chart::MeshStyle;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A figure of panels stacked vertically over a shared x range.
#[derive(Clone, Debug, Default)]
pub struct Figure {
    /// Shown above the first panel.
    pub title: String,
    /// The x axis description, shown under the last panel.
    pub x_label: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// One plot of a figure, with its own y range and legend.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Shown above the panel.
    pub title: String,
    /// The y axis description.
    pub y_label: String,
    /// Solid lines.
    pub series: Vec<Series>,
    /// Envelopes.
    pub bands: Vec<Band>,
    /// Horizontal bounds.
    pub levels: Vec<Level>,
}

/// A solid line through `points`, in their order.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Its legend entry.
    pub label: String,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
}

/// An envelope such as `(-rho(t), rho(t))`: two dashed lines of one colour,
/// lightly shaded between them when both have the same x's.
#[derive(Clone, Debug, Default)]
pub struct Band {
    /// Its legend entry.
    pub label: String,
    /// The lower boundary.
    pub lower: Vec<(f64, f64)>,
    /// The upper boundary.
    pub upper: Vec<(f64, f64)>,
}

/// A horizontal dotted bound across the whole panel (`d_col`, `d_con`, an input limit).
#[derive(Clone, Debug, Default)]
pub struct Level {
    /// Its legend entry.
    pub label: String,
    /// Where it lies.
    pub y: f64,
}

/// Labelled rows of `[start, end)` intervals: when each proposition holds.
#[derive(Clone, Debug, Default)]
pub struct Timeline {
    /// Shown above the rows.
    pub title: String,
    /// A smaller line under the title (how to read the figure); empty for none.
    pub subtitle: String,
    /// The rows, top to bottom: a label and its intervals. An interval with
    /// `end <= start` is an instant, drawn as a thin mark.
    pub rows: Vec<(String, Vec<(f64, f64)>)>,
    /// The time span shown; `None` fits the intervals. Given, it keeps rows
    /// that never hold, or an unrolled horizon past the last interval, visible.
    pub range: Option<(f64, f64)>,
    /// Time windows shaded behind a row's intervals (e.g. the `[a, b]` of
    /// an `F[a,b] atom` on the atom's row); empty for none.
    pub windows: Vec<TimeWindow>,
}

/// A window `[from, to]` shaded across the height of row `row` of a
/// [`Timeline`], behind its intervals. `to` may be infinite (an unbounded
/// window): it is drawn to the end of the shown span.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeWindow {
    /// The row, counted from the top.
    pub row: usize,
    /// Where the window starts.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
    /// How it is shaded.
    pub kind: WindowKind,
}

/// The shading of a [`TimeWindow`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowKind {
    /// Light grey, outlined: a window as the task states it.
    Stated,
    /// Light orange, drawn under the stated ones so that what a relaxation
    /// added shows beyond them.
    Relaxed,
}

/// Why a figure cannot be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// Nothing finite is left to plot once NaN and infinite values are skipped.
    #[error("{0}: no finite data to plot")]
    NoData(String),
    /// The drawing backend failed.
    #[error("cannot draw the figure: {0}")]
    Render(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for FigureError {
    fn from(e: DrawingAreaErrorKind<E>) -> FigureError {
        FigureError::Render(e.to_string())
    }
}

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 260;
const TITLE_HEIGHT: u32 = 40;
const ROW_HEIGHT: u32 = 30;
/// Enough to follow any line across a 900 px wide plot.
const MAX_POINTS: usize = 2000;
const FONT: &str = "sans-serif";
/// Tableau's grey, the eighth of its colours.
pub(super) const GREY: RGBColor = RGBColor(127, 127, 127);
/// Tableau's ten colours: distinct, and readable on white.
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    GREY,
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

impl Figure {
    /// The figure as an SVG document, `900 × (40 + 260·panels)` px.
    ///
    /// Series longer than 2000 points are decimated keeping each bucket's
    /// minimum and maximum, so that a bound nearly touched still shows.
    /// Fails when a panel has nothing finite to show.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let panels: Vec<Drawn<'_>> = self.panels.iter().map(Drawn::new).collect();
        let x = hull(panels.iter().flat_map(Drawn::xs))
            .ok_or_else(|| FigureError::NoData(format!("figure `{}`", self.title)))?;
        let x = padded(x, 0.0);
        let legend_width = legend_width(&panels);
        let height = TITLE_HEIGHT + PANEL_HEIGHT * panels.len() as u32;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let body = root.titled(&self.title, (FONT, 24))?;
            let last = panels.len().saturating_sub(1);
            for (i, (area, panel)) in body
                .split_evenly((panels.len(), 1))
                .iter()
                .zip(&panels)
                .enumerate()
            {
                let y = panel.y_range().ok_or_else(|| {
                    FigureError::NoData(format!("panel `{}` of `{}`", panel.title, self.title))
                })?;
                let x_label = (i == last).then_some(self.x_label.as_str());
                panel.draw(area, legend_width, x.clone(), y, x_label)?;
            }
            root.present()?;
        }
        Ok(svg)
    }
}

/// How a line is stroked, and so what its legend sample looks like.
#[derive(Clone, Copy)]
enum Stroke {
    Solid,
    Dashed,
    Dotted,
}

/// `(x, y)` points in drawing order.
type Points = Vec<(f64, f64)>;

/// A line ready to draw: finite, decimated, coloured.
struct Line {
    points: Points,
    stroke: Stroke,
    color: RGBColor,
}

/// A panel's data, cleaned and decimated, with its legend.
struct Drawn<'a> {
    title: &'a str,
    y_label: &'a str,
    lines: Vec<Line>,
    shades: Vec<(Points, RGBColor)>,
    levels: Vec<(f64, RGBColor)>,
    legend: Vec<(&'a str, Stroke, RGBColor)>,
}

impl<'a> Drawn<'a> {
    fn new(panel: &'a Panel) -> Drawn<'a> {
        let mut colors = PALETTE.iter().copied().cycle();
        let mut drawn = Drawn {
            title: &panel.title,
            y_label: &panel.y_label,
            lines: Vec::new(),
            shades: Vec::new(),
            levels: Vec::new(),
            legend: Vec::new(),
        };
        for (s, color) in panel.series.iter().zip(&mut colors) {
            let points = decimate(&finite(&s.points), MAX_POINTS);
            drawn.push(
                &s.label,
                Line {
                    points,
                    stroke: Stroke::Solid,
                    color,
                },
            );
        }
        for (b, color) in panel.bands.iter().zip(&mut colors) {
            drawn.push_band(b, color);
        }
        for (l, color) in panel.levels.iter().zip(&mut colors) {
            if l.y.is_finite() {
                drawn.levels.push((l.y, color));
                drawn.legend.push((&l.label, Stroke::Dotted, color));
            }
        }
        drawn
    }

    fn push(&mut self, label: &'a str, line: Line) {
        self.legend.push((label, line.stroke, line.color));
        self.lines.push(line);
    }

    /// Both boundaries, and the shading between them when they share their x's.
    fn push_band(&mut self, band: &'a Band, color: RGBColor) {
        let (lower, upper) = match shared_x(band) {
            Some((lower, upper)) => {
                let shade = lower.iter().chain(upper.iter().rev()).copied().collect();
                self.shades.push((shade, color));
                (lower, upper)
            }
            None => (
                decimate(&finite(&band.lower), MAX_POINTS),
                decimate(&finite(&band.upper), MAX_POINTS),
            ),
        };
        self.push(
            &band.label,
            Line {
                points: lower,
                stroke: Stroke::Dashed,
                color,
            },
        );
        self.lines.push(Line {
            points: upper,
            stroke: Stroke::Dashed,
            color,
        });
    }

    fn xs(&self) -> impl Iterator<Item = f64> + '_ {
        self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0))
    }

    /// The y range of lines and levels, with a 6 % margin.
    fn y_range(&self) -> Option<Range<f64>> {
        let lines = self.lines.iter().flat_map(|l| l.points.iter().map(|p| p.1));
        let ys = lines.chain(self.levels.iter().map(|l| l.0));
        hull(ys).map(|r| padded(r, 0.06))
    }

    fn draw(
        &self,
        area: &DrawingArea<SVGBackend<'_>, Shift>,
        legend_width: u32,
        x: Range<f64>,
        y: Range<f64>,
        x_label: Option<&str>,
    ) -> Result<(), FigureError> {
        let (plot, legend) = area.split_horizontally(WIDTH - legend_width);
        let mut chart = ChartBuilder::on(&plot)
            .caption(self.title, (FONT, 18))
            .margin(8)
            .margin_right(24)
            .x_label_area_size(if x_label.is_some() { 40 } else { 24 })
            .y_label_area_size(64)
            .build_cartesian_2d(x.clone(), y)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(self.y_label);
        axis_style(&mut mesh);
        if let Some(label) = x_label {
            mesh.x_desc(label);
        }
        mesh.draw()?;
        for (shade, color) in &self.shades {
            chart.draw_series(std::iter::once(Polygon::new(
                shade.clone(),
                color.mix(0.12).filled(),
            )))?;
        }
        for line in &self.lines {
            draw_line(
                &mut chart,
                line.points.iter().copied(),
                line.stroke,
                line.color,
            )?;
        }
        for &(level, color) in &self.levels {
            let points = [(x.start, level), (x.end, level)];
            draw_line(&mut chart, points.into_iter(), Stroke::Dotted, color)?;
        }
        draw_legend(&legend, &self.legend)
    }
}

/// Tick labels and axis descriptions readable at 100 %, and a quiet grid.
fn axis_style<X: Ranged, Y: Ranged>(mesh: &mut MeshStyle<'_, '_, X, Y, SVGBackend<'_>>) {
    mesh.label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .max_light_lines(2)
        .light_line_style(RGBColor(238, 238, 238));
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn draw_line<I: Iterator<Item = (f64, f64)> + Clone>(
    chart: &mut Chart<'_, '_>,
    points: I,
    stroke: Stroke,
    color: RGBColor,
) -> Result<(), FigureError> {
    let style = color.stroke_width(2);
    match stroke {
        Stroke::Solid => chart.draw_series(LineSeries::new(points, style))?,
        Stroke::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 5, style))?,
        Stroke::Dotted => chart.draw_series(DashedLineSeries::new(points, 2, 4, style))?,
    };
    Ok(())
}

/// The legend beside the plot rather than over it, so it never hides data.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[(&str, Stroke, RGBColor)],
) -> Result<(), FigureError> {
    let top = 40;
    let available = (PANEL_HEIGHT as i32 - top - 20).max(1);
    let step = (available / entries.len().max(1) as i32).clamp(8, 20);
    let font =
        TextStyle::from((FONT, step.min(16)).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, &(label, stroke, color)) in entries.iter().enumerate() {
        let y = top + step * i as i32;
        let sample = [(6, y), (34, y)];
        let style = color.stroke_width(2);
        match stroke {
            Stroke::Solid => area.draw(&PathElement::new(sample, style))?,
            Stroke::Dashed => area.draw(&DashedPathElement::new(sample, 8, 5, style))?,
            Stroke::Dotted => area.draw(&DashedPathElement::new(sample, 2, 4, style))?,
        }
        area.draw(&Text::new(label, (42, y), font.clone()))?;
    }
    Ok(())
}

/// Wide enough for the longest label of any panel, the same for all panels
/// so that their x axes line up.
fn legend_width(panels: &[Drawn<'_>]) -> u32 {
    let longest = panels
        .iter()
        .flat_map(|p| p.legend.iter().map(|e| e.0.chars().count()))
        .max()
        .unwrap_or(0);
    (longest as u32 * 7 + 56).clamp(120, 360)
}

/// The points whose coordinates are both finite.
fn finite(points: &[(f64, f64)]) -> Points {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// A band's boundaries decimated at the same indices, when they share their
/// x's: at most `MAX_POINTS` together, keeping the extremes of both.
fn shared_x(band: &Band) -> Option<(Points, Points)> {
    let same = band.lower.len() == band.upper.len()
        && band.lower.iter().zip(&band.upper).all(|(l, u)| l.0 == u.0);
    if !same {
        return None;
    }
    let (lower, upper): (Vec<_>, Vec<_>) = band
        .lower
        .iter()
        .zip(&band.upper)
        .filter(|(l, u)| l.0.is_finite() && l.1.is_finite() && u.1.is_finite())
        .map(|(l, u)| (*l, *u))
        .unzip();
    let ys = |p: &[(f64, f64)]| p.iter().map(|q| q.1).collect::<Vec<_>>();
    let mut keep = extremes(&ys(&lower), MAX_POINTS / 2);
    keep.extend(extremes(&ys(&upper), MAX_POINTS / 2));
    keep.sort_unstable();
    keep.dedup();
    Some((pick(&lower, &keep), pick(&upper, &keep)))
}

/// At most `max` of `points` (`max >= 4`): the first, the last, and the
/// minimum and maximum of each of `(max - 2) / 2` buckets, in their order.
fn decimate(points: &[(f64, f64)], max: usize) -> Points {
    let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
    pick(points, &extremes(&ys, max))
}

fn pick(points: &[(f64, f64)], indices: &[usize]) -> Points {
    indices.iter().map(|&i| points[i]).collect()
}

/// The indices `decimate` keeps, ascending. Linear time.
fn extremes(ys: &[f64], max: usize) -> Vec<usize> {
    if ys.len() <= max {
        return (0..ys.len()).collect();
    }
    let size = ys.len().div_ceil((max - 2) / 2);
    let mut keep = vec![0];
    for start in (0..ys.len()).step_by(size) {
        let bucket = start..(start + size).min(ys.len());
        let by = |a: &usize, b: &usize| ys[*a].total_cmp(&ys[*b]);
        let (lo, hi) = (bucket.clone().min_by(by), bucket.max_by(by));
        if let (Some(lo), Some(hi)) = (lo, hi) {
            keep.extend([lo.min(hi), lo.max(hi)]);
        }
    }
    keep.push(ys.len() - 1);
    keep.dedup();
    keep
}

/// The smallest and largest finite value, if any.
fn hull(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// `lo..hi` widened by `margin` of its length on each side; a single value
/// gets a unit (or 10 %) span around it, since a plot needs a positive one.
fn padded((lo, hi): (f64, f64), margin: f64) -> Range<f64> {
    let span = hi - lo;
    if span > f64::EPSILON * lo.abs().max(hi.abs()) {
        return lo - margin * span..hi + margin * span;
    }
    let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
    lo - half..hi + half
}

impl Timeline {
    /// The timeline as an SVG document, `900` px wide and `30` px per row.
    ///
    /// Fails when there is no row, or no finite time span to show.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let no_data = || FigureError::NoData(format!("timeline `{}`", self.title));
        if self.rows.is_empty() {
            return Err(no_data());
        }
        let ends = self
            .rows
            .iter()
            .flat_map(|r| r.1.iter().flat_map(|&(s, e)| [s, e]));
        let windows = self
            .windows
            .iter()
            .flat_map(|w| [w.from, w.to])
            .filter(|v| v.is_finite());
        let range = match self.range {
            None => hull(ends.chain(windows)),
            Some((s, e)) => hull([s, e].into_iter().chain(windows)),
        };
        let x = padded(range.ok_or_else(no_data)?, 0.0);
        let height = TITLE_HEIGHT + 100 + ROW_HEIGHT * self.rows.len() as u32;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let body = root.titled(&self.title, (FONT, 22))?;
            self.draw_rows(&body, x)?;
            root.present()?;
        }
        Ok(svg)
    }

    fn draw_rows(
        &self,
        area: &DrawingArea<SVGBackend<'_>, Shift>,
        x: Range<f64>,
    ) -> Result<(), FigureError> {
        let n = self.rows.len() as f64;
        let longest = self.rows.iter().map(|r| r.0.chars().count()).max();
        let subtitle = (FONT, 16).into_font().color(&RGBColor(90, 90, 90));
        let mut chart = ChartBuilder::on(area)
            .caption(&self.subtitle, subtitle)
            .margin(10)
            .margin_right(24)
            .x_label_area_size(40)
            .y_label_area_size((longest.unwrap_or(0) as u32 * 8 + 16).clamp(50, 300))
            .build_cartesian_2d(x.clone(), 0.0..n)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_y_mesh().y_labels(0).x_desc("time");
        axis_style(&mut mesh);
        mesh.draw()?;
        self.draw_windows(&mut chart, &x)?;
        let instant = (x.end - x.start) * 0.003;
        // Row k, counted from the top, spans y in [n - k - 1, n - k].
        for (k, ((_, intervals), color)) in self.rows.iter().zip(PALETTE.iter().cycle()).enumerate()
        {
            let bottom = n - k as f64 - 1.0;
            let bars = intervals
                .iter()
                .filter(|(s, e)| s.is_finite() && e.is_finite())
                .map(|&(s, e)| {
                    let corners = [(s, bottom + 0.85), (e.max(s + instant), bottom + 0.15)];
                    Rectangle::new(corners, color.mix(0.85).filled())
                });
            chart.draw_series(bars)?;
        }
        self.draw_labels(area, &chart, x.start)
    }

    /// The relaxed windows, then the stated ones over them, each across its
    /// row's height and clipped to the shown span.
    fn draw_windows(&self, chart: &mut Chart<'_, '_>, x: &Range<f64>) -> Result<(), FigureError> {
        let n = self.rows.len() as f64;
        for kind in [WindowKind::Relaxed, WindowKind::Stated] {
            let (fill, edge) = match kind {
                WindowKind::Relaxed => (RGBColor(255, 200, 140), RGBColor(230, 140, 60)),
                WindowKind::Stated => (RGBColor(200, 200, 200), RGBColor(110, 110, 110)),
            };
            for w in self.windows.iter().filter(|w| w.kind == kind) {
                let (from, to) = (w.from.max(x.start), w.to.min(x.end));
                if w.row >= self.rows.len() || from.is_nan() || to.is_nan() || to <= from {
                    continue;
                }
                let bottom = n - w.row as f64 - 1.0;
                let corners = [(from, bottom + 0.97), (to, bottom + 0.03)];
                chart.draw_series([
                    Rectangle::new(corners, fill.mix(0.6).filled()),
                    Rectangle::new(corners, edge.stroke_width(1)),
                ])?;
            }
        }
        Ok(())
    }

    /// Row labels left of the axis, level with their rows: plotters places
    /// tick labels only where its own tick algorithm puts ticks.
    fn draw_labels(
        &self,
        area: &DrawingArea<SVGBackend<'_>, Shift>,
        chart: &Chart<'_, '_>,
        x: f64,
    ) -> Result<(), FigureError> {
        let n = self.rows.len() as f64;
        let (left, top) = area.get_base_pixel();
        let font = TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Right, VPos::Center));
        for (k, (label, _)) in self.rows.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(x, n - k as f64 - 0.5));
            area.draw(&Text::new(
                label.as_str(),
                (px - left - 8, py - top),
                font.clone(),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| (i as f64 * 0.01, (i as f64 * 0.01).sin()))
            .collect()
    }

    fn figure() -> Figure {
        Figure {
            title: "Formation errors".into(),
            x_label: "time [s]".into(),
            panels: vec![
                Panel {
                    title: "distance errors".into(),
                    y_label: "e_ij [m]".into(),
                    series: vec![
                        Series {
                            label: "e_12".into(),
                            points: sine(500),
                        },
                        Series {
                            label: "e_23".into(),
                            points: vec![(0.0, 0.5), (f64::NAN, 1.0), (4.0, -0.2)],
                        },
                    ],
                    bands: vec![Band {
                        label: "rho(t)".into(),
                        lower: (0..50)
                            .map(|i| (i as f64 * 0.1, -1.5 + i as f64 * 0.01))
                            .collect(),
                        upper: (0..50)
                            .map(|i| (i as f64 * 0.1, 1.5 - i as f64 * 0.01))
                            .collect(),
                    }],
                    levels: vec![Level {
                        label: "d_col".into(),
                        y: -1.8,
                    }],
                },
                Panel {
                    title: "inputs".into(),
                    y_label: "u".into(),
                    series: vec![Series {
                        label: "u_1".into(),
                        points: vec![(0.0, f64::INFINITY), (1.0, 2.0), (2.0, 3.0)],
                    }],
                    levels: vec![
                        Level {
                            label: "u_max".into(),
                            y: 4.0,
                        },
                        Level {
                            label: "bad".into(),
                            y: f64::NAN,
                        },
                    ],
                    ..Panel::default()
                },
            ],
        }
    }

    #[test]
    fn svg_has_title_and_every_label_and_no_nan() {
        let svg = figure().to_svg().expect("draws");
        assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
        assert!(svg.trim_end().ends_with("</svg>"));
        for label in [
            "Formation errors",
            "distance errors",
            "inputs",
            "e_12",
            "e_23",
            "rho(t)",
            "d_col",
            "u_1",
            "u_max",
            "time [s]",
        ] {
            assert!(svg.contains(label), "missing {label}");
        }
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn nothing_finite_is_an_error() {
        let mut f = figure();
        f.panels[1].series[0].points = vec![(0.0, f64::NAN), (f64::INFINITY, 1.0)];
        f.panels[1].levels.clear();
        assert!(matches!(f.to_svg(), Err(FigureError::NoData(p)) if p.contains("inputs")));
        assert!(matches!(
            Figure::default().to_svg(),
            Err(FigureError::NoData(_))
        ));
    }

    #[test]
    fn decimation_keeps_global_extremes_and_ends() {
        let mut points = sine(100_000);
        points[31_337].1 = 7.0;
        points[77_777].1 = -7.0;
        let kept = decimate(&points, MAX_POINTS);
        assert!(kept.len() <= MAX_POINTS);
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
        assert!(kept.contains(&points[31_337]) && kept.contains(&points[77_777]));
    }

    #[test]
    fn large_series_give_a_small_svg() {
        let mut f = figure();
        f.panels[0].series[0].points = sine(100_000);
        f.panels[0].bands[0].lower = sine(100_000)
            .into_iter()
            .map(|(x, y)| (x, y - 1.0))
            .collect();
        f.panels[0].bands[0].upper = sine(100_000)
            .into_iter()
            .map(|(x, y)| (x, y + 1.0))
            .collect();
        let svg = f.to_svg().expect("draws");
        assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
    }

    #[test]
    fn timeline_shows_rows_and_instants() {
        let t = Timeline {
            title: "G F[0,10] green".into(),
            subtitle: "pointwise".into(),
            rows: vec![
                ("green".into(), vec![(0.0, 1.0), (5.0, 6.0)]),
                ("red".into(), vec![(2.5, 2.5)]),
                ("never".into(), vec![]),
            ],
            range: Some((0.0, 10.0)),
            windows: vec![],
        };
        let svg = t.to_svg().expect("draws");
        assert!(svg.starts_with("<svg"));
        for label in ["G F[0,10] green", "pointwise", "green", "red", "never"] {
            assert!(svg.contains(label), "missing {label}");
        }
        assert!(!svg.contains("NaN"));
        let empty = Timeline {
            rows: vec![("a".into(), vec![])],
            ..Timeline::default()
        };
        assert!(matches!(empty.to_svg(), Err(FigureError::NoData(_))));
    }

    #[test]
    fn windows_shade_their_rows_and_widen_the_span() {
        let window = |row, from, to, kind| TimeWindow {
            row,
            from,
            to,
            kind,
        };
        let plain = Timeline {
            title: "F[10,25] a".into(),
            rows: vec![("a".into(), vec![(12.0, 14.0)])],
            range: Some((0.0, 20.0)),
            ..Timeline::default()
        };
        let shaded = Timeline {
            windows: vec![
                window(0, 10.0, 25.0, WindowKind::Stated),
                window(0, 10.0, 31.0, WindowKind::Relaxed),
                window(0, 28.0, f64::INFINITY, WindowKind::Stated),
                window(7, 0.0, 1.0, WindowKind::Stated),
            ],
            ..plain.clone()
        };
        let (a, b) = (
            plain.to_svg().expect("draws"),
            shaded.to_svg().expect("draws"),
        );
        assert!(!b.contains("NaN"));
        // Two rectangles (fill and edge) per drawn window; the one on a
        // missing row is skipped. The span grows to the relaxed window's
        // end, 31, so the unbounded one from 28 shows.
        let rects = |svg: &str| svg.matches("<rect").count();
        assert_eq!(rects(&b), rects(&a) + 6);
    }
}

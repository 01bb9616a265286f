//! Maps of the plane: a workspace drawn with equal scales on both axes, so
//! that boxes look as they are, with labelled regions in light neutral
//! fills, a grid of thin cell outlines, and coloured tracks on top (lines,
//! outlines, markers). The figures of [`super::figure`] plot quantities over
//! time; a map plots positions, where a distorted aspect ratio misleads.

use std::ops::Range;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{FigureError, GREY, PALETTE};

/// A map of the rectangle `x × y`.
#[derive(Clone, Debug, Default)]
pub struct Plane {
    /// Shown above the map.
    pub title: String,
    /// The shown part of the plane: `(x range, y range)`.
    pub view: ((f64, f64), (f64, f64)),
    /// Thin outlines of boxes `(lo, hi)` (cells), under everything else.
    pub grid: Vec<((f64, f64), (f64, f64))>,
    /// Named boxes (regions), filled light grey and named at their centre.
    pub regions: Vec<PlaneRegion>,
    /// Coloured tracks, drawn in order over the regions.
    pub tracks: Vec<Track>,
}

/// A named box, or the disc inscribed in it; `legend` (e.g. its services)
/// is listed beside the map.
#[derive(Clone, Debug, Default)]
pub struct PlaneRegion {
    /// Written at its centre.
    pub name: String,
    /// Listed in the legend after the name; empty for none.
    pub legend: String,
    /// The lower corner.
    pub lo: (f64, f64),
    /// The upper corner.
    pub hi: (f64, f64),
    /// Drawn as the disc inscribed in the box (a ball-shaped region).
    pub round: bool,
    /// Filled light red instead of grey: a region to avoid.
    pub unsafe_region: bool,
}

/// Points of one colour drawn as a line, a closed outline or markers.
#[derive(Clone, Debug)]
pub struct Track {
    /// Its legend entry; empty for none (a second track of one colour).
    pub label: String,
    /// The colour, an index into the palette (the same index, the same colour).
    pub colour: usize,
    /// How the points are drawn.
    pub mark: Mark,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
}

/// How a track's points are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points in their order.
    Line,
    /// A filled circle at every point, outlined in white to stand out on lines.
    Dots,
    /// An × at every point.
    Cross,
}

/// The `k`-th colour of the shared palette without its grey, which the
/// regions use: robot `k`'s colour on every map and in the report's
/// animation.
pub(super) fn agent_colour(k: usize) -> RGBColor {
    let colours: Vec<RGBColor> = PALETTE.into_iter().filter(|&c| c != GREY).collect();
    colours[k % colours.len()]
}

/// A region's fill, and an unsafe one's.
const REGION_FILL: RGBColor = RGBColor(215, 215, 215);
const DANGER_FILL: RGBColor = RGBColor(244, 190, 190);

/// What a legend entry shows before its text: a track's line or mark, or a
/// region's fill.
#[derive(Clone, Copy)]
enum Swatch {
    Track(RGBColor),
    Region(RGBColor),
}

const FONT: &str = "sans-serif";
/// The longer side of the map, in pixels.
const MAP: f64 = 720.0;
const LEFT: u32 = 64;
const BOTTOM: u32 = 40;
const TOP: u32 = 48;
const RIGHT: u32 = 16;
/// Room above the map for the top tick label.
const PAD: u32 = 8;
const LEGEND_ROW: u32 = 18;

impl Plane {
    /// The map as an SVG document. One unit is the same number of pixels on
    /// both axes (the plotting area is sized to the view); the longer side
    /// of the view is 720 px.
    ///
    /// Fails when the view is empty or not finite.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let ((x0, x1), (y0, y1)) = self.view;
        let (dx, dy) = (x1 - x0, y1 - y0);
        if !(dx.is_finite() && dy.is_finite() && dx > 0.0 && dy > 0.0) {
            return Err(FigureError::NoData(format!("map `{}`", self.title)));
        }
        let scale = MAP / dx.max(dy);
        let (w, h) = ((dx * scale).round() as u32, (dy * scale).round() as u32);
        let legend = self.legend();
        let legend_width = legend_width(&legend);
        let height = (TOP + PAD + h + BOTTOM).max(TOP + LEGEND_ROW * legend.len() as u32 + 8);
        let width = LEFT + w + RIGHT + legend_width;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&WHITE)?;
            let (map, side) = root.split_horizontally(LEFT + w + RIGHT);
            let (head, body) = map.split_vertically(TOP);
            let (body, _) = body.split_vertically(PAD + h + BOTTOM);
            let title =
                TextStyle::from((FONT, 18).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
            head.draw(&Text::new(
                self.title.as_str(),
                (LEFT as i32, TOP as i32 / 2),
                title,
            ))?;
            self.draw_map(&body, x0..x1, y0..y1)?;
            draw_legend(&side, &legend)?;
        }
        Ok(svg)
    }

    fn draw_map(
        &self,
        area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
        x: Range<f64>,
        y: Range<f64>,
    ) -> Result<(), FigureError> {
        let mut chart = ChartBuilder::on(area)
            .margin_top(PAD)
            .margin_right(RIGHT)
            .x_label_area_size(BOTTOM)
            .y_label_area_size(LEFT)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style((FONT, 13))
            .x_desc("x")
            .y_desc("y")
            .draw()?;
        let thin = RGBColor(200, 200, 200).stroke_width(1);
        chart.draw_series(
            self.grid
                .iter()
                .map(|&(lo, hi)| Rectangle::new([lo, hi], thin)),
        )?;
        let fill = REGION_FILL.mix(0.8).filled();
        let edge = RGBColor(110, 110, 110).stroke_width(1);
        let name =
            TextStyle::from((FONT, 12).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        let danger = DANGER_FILL.mix(0.9).filled();
        for r in &self.regions {
            let inside = if r.unsafe_region { danger } else { fill };
            if r.round {
                let centre = ((r.lo.0 + r.hi.0) / 2.0, (r.lo.1 + r.hi.1) / 2.0);
                let radius = (r.hi.0 - r.lo.0) / 2.0;
                let rim = circle(centre, radius);
                chart.draw_series([Polygon::new(rim.clone(), inside)])?;
                chart.draw_series([PathElement::new(rim, edge)])?;
            } else {
                chart.draw_series([
                    Rectangle::new([r.lo, r.hi], inside),
                    Rectangle::new([r.lo, r.hi], edge),
                ])?;
            }
            let centre = ((r.lo.0 + r.hi.0) / 2.0, (r.lo.1 + r.hi.1) / 2.0);
            chart.draw_series(std::iter::once(Text::new(
                r.name.clone(),
                centre,
                name.clone(),
            )))?;
        }
        for t in &self.tracks {
            let colour = agent_colour(t.colour);
            let points = t
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            match t.mark {
                Mark::Line => {
                    chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
                }
                Mark::Dots => {
                    let ring = WHITE.stroke_width(1);
                    chart
                        .draw_series(points.clone().map(|p| Circle::new(p, 3, colour.filled())))?;
                    chart.draw_series(points.map(|p| Circle::new(p, 3, ring)))?;
                }
                Mark::Cross => {
                    chart.draw_series(points.map(|p| Cross::new(p, 6, colour.stroke_width(3))))?;
                }
            }
        }
        Ok(())
    }

    /// `(swatch, mark, text)`: the tracks with a label, then the regions.
    fn legend(&self) -> Vec<(Swatch, Mark, String)> {
        let tracks = self.tracks.iter().filter(|t| !t.label.is_empty()).map(|t| {
            (
                Swatch::Track(agent_colour(t.colour)),
                t.mark,
                t.label.clone(),
            )
        });
        let regions = self.regions.iter().map(|r| {
            let text = if r.legend.is_empty() {
                r.name.clone()
            } else {
                format!("{}: {}", r.name, r.legend)
            };
            let fill = if r.unsafe_region {
                DANGER_FILL
            } else {
                REGION_FILL
            };
            (Swatch::Region(fill), Mark::Line, text)
        });
        tracks.chain(regions).collect()
    }
}

/// A closed circle of `radius` in data units, as points (plotters sizes its
/// circles in pixels).
pub fn circle(centre: (f64, f64), radius: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::TAU / 72.0;
            (centre.0 + radius * a.cos(), centre.1 + radius * a.sin())
        })
        .collect()
}

fn legend_width(entries: &[(Swatch, Mark, String)]) -> u32 {
    let longest = entries
        .iter()
        .map(|e| e.2.chars().count())
        .max()
        .unwrap_or(0);
    (longest as u32 * 7 + 56).clamp(120, 420)
}

/// The legend beside the map rather than over it, so it never hides data.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    entries: &[(Swatch, Mark, String)],
) -> Result<(), FigureError> {
    let font = TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (swatch, mark, text)) in entries.iter().enumerate() {
        let y = (TOP + LEGEND_ROW * i as u32) as i32;
        match (*swatch, mark) {
            (Swatch::Region(fill), _) => {
                area.draw(&Rectangle::new([(8, y - 6), (32, y + 6)], fill.filled()))?
            }
            (Swatch::Track(c), Mark::Line) => {
                area.draw(&PathElement::new([(6, y), (34, y)], c.stroke_width(2)))?
            }
            (Swatch::Track(c), Mark::Dots) => area.draw(&Circle::new((20, y), 4, c.filled()))?,
            (Swatch::Track(c), Mark::Cross) => {
                area.draw(&Cross::new((20, y), 6, c.stroke_width(3)))?
            }
        }
        area.draw(&Text::new(text.as_str(), (42, y), font.clone()))?;
    }
    Ok(())
}

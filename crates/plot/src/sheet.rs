//! A figure made of stacked time panels sharing one time axis, each with a
//! legend to its right (so it never hides data), drawn on any plotters
//! backend.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::series::{Segment, decimate};
use crate::style::{self, Scale};

/// The error drawing functions return; converted to `PlotError::Draw`.
pub(crate) type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// One named curve.
pub(crate) struct Line {
    pub label: String,
    pub color: RGBColor,
    pub dashed: bool,
    pub segments: Vec<Segment>,
}

impl Line {
    pub fn new(
        label: impl Into<String>,
        color: RGBColor,
        dashed: bool,
        segs: Vec<Segment>,
    ) -> Line {
        Line {
            label: label.into(),
            color,
            dashed,
            segments: segs
                .iter()
                .map(|s| decimate(s, style::MAX_BUCKETS))
                .collect(),
        }
    }
    fn is_empty(&self) -> bool {
        self.segments.iter().all(Vec::is_empty)
    }
}

/// A horizontal reference line (a limit), dashed.
pub(crate) struct HLine {
    pub y: f64,
    pub label: Option<String>,
    pub color: RGBColor,
    /// Whether the panel's range is widened to show it (else it is drawn
    /// only when the data reach it, and its label says it is off scale).
    pub fit: bool,
}

/// A vertical marker at a time (the run's stop, a quaternion sign flip).
pub(crate) struct VLine {
    pub t: f64,
    pub color: RGBColor,
}

/// One panel of a sheet.
#[derive(Default)]
pub(crate) struct Panel {
    pub y_label: String,
    pub lines: Vec<Line>,
    pub hlines: Vec<HLine>,
    /// Time intervals to shade (e.g. mixer saturation), with their legend label.
    pub bands: Option<(String, Vec<(f64, f64)>)>,
    /// Fixed y range instead of fitting the data.
    pub y_range: Option<(f64, f64)>,
    /// Shown in the middle of an empty panel.
    pub empty_note: String,
    /// Vertical markers, and the legend's words for them.
    pub vlines: Vec<VLine>,
    pub notes: Vec<(RGBColor, String)>,
}

/// A whole figure.
pub(crate) struct Sheet {
    pub title: String,
    pub t_range: (f64, f64),
    pub panels: Vec<Panel>,
    /// When a run that stopped early stopped (a red line on every panel).
    pub stop: Option<f64>,
}

/// The panel's y scale and its axis range (in axis numbers).
fn y_range(p: &Panel) -> (Scale, (f64, f64)) {
    if let Some(r) = p.y_range {
        return (Scale::ONE, r);
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for l in &p.lines {
        for s in &l.segments {
            for &(_, y) in s {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    for h in p.hlines.iter().filter(|h| h.fit) {
        lo = lo.min(h.y);
        hi = hi.max(h.y);
    }
    let scale = Scale::fit(lo, hi);
    (scale, style::padded(scale.apply(lo), scale.apply(hi)))
}

/// A polyline in axis numbers.
fn scaled(seg: &[(f64, f64)], ts: Scale, ys: Scale) -> Vec<(f64, f64)> {
    seg.iter()
        .map(|&(t, y)| (ts.apply(t), ys.apply(y)))
        .collect()
}

pub(crate) fn draw_sheet<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sheet: &Sheet,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (title_area, body) = root.split_vertically(style::TITLE_H);
    style::draw_title(&title_area, &sheet.title)?;
    let n = sheet.panels.len().max(1);
    let areas = body.split_evenly((n, 1));
    for (i, (panel, area)) in sheet.panels.iter().zip(&areas).enumerate() {
        let last = i + 1 == n;
        let (chart_area, legend_area) = area.split_horizontally(w - style::LEGEND_W);
        draw_panel(&chart_area, panel, sheet.t_range, sheet.stop, last)?;
        draw_legend(&legend_area, panel)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    (t0, t1): (f64, f64),
    stop: Option<f64>,
    last: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (ys, (y0, y1)) = y_range(p);
    let ts = Scale::fit(t0, t1);
    let (t0, t1) = (ts.apply(t0), ts.apply(t1));
    let (t0, t1) = if t1 > t0 {
        (t0, t1)
    } else {
        style::padded(t0, t0)
    };
    let mut chart = ChartBuilder::on(area)
        .margin_top(8)
        .margin_right(16)
        .margin_left(8)
        .margin_bottom(if last { 4 } else { 0 })
        .x_label_area_size(if last { 56 } else { 28 })
        .y_label_area_size(96)
        .build_cartesian_2d(t0..t1, y0..y1)?;
    let tick_fmt_y = style::tick_formatter(y0, y1);
    let tick_fmt_t = style::tick_formatter(t0, t1);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(12)
        .y_labels(7)
        .x_label_formatter(&tick_fmt_t)
        .y_label_formatter(&tick_fmt_y)
        .label_style(style::font(style::TICK_PX))
        .axis_desc_style(style::font(style::AXIS_PX))
        .y_desc(ys.label(&p.y_label))
        .bold_line_style(style::GRID)
        .light_line_style(style::GRID_LIGHT);
    if last {
        mesh.x_desc(ts.label("t (s)"));
    }
    mesh.draw()?;

    if let Some((_, bands)) = &p.bands {
        chart.draw_series(bands.iter().map(|&(a, b)| {
            Rectangle::new([(ts.apply(a), y0), (ts.apply(b), y1)], style::BAND.filled())
        }))?;
    }
    for h in p
        .hlines
        .iter()
        .filter(|h| (y0..=y1).contains(&ys.apply(h.y)))
    {
        chart.draw_series(std::iter::once(DashedPathElement::new(
            vec![(t0, ys.apply(h.y)), (t1, ys.apply(h.y))],
            style::DASH,
            style::GAP,
            h.color.stroke_width(2),
        )))?;
    }
    let vlines = p.vlines.iter().map(|v| (v.t, v.color, 1));
    let stop = stop.map(|t| (t, style::X, 3));
    for (t, color, width) in vlines.chain(stop) {
        let t = ts.apply(t);
        chart.draw_series(std::iter::once(DashedPathElement::new(
            vec![(t, y0), (t, y1)],
            4,
            4,
            color.stroke_width(width),
        )))?;
    }
    // Actual (solid) first, desired (dashed) on top, so that a desired
    // curve the run follows closely stays visible through the dashes.
    for dashed in [false, true] {
        for l in p.lines.iter().filter(|l| l.dashed == dashed) {
            let st = l.color.stroke_width(style::LINE_W);
            if dashed {
                chart.draw_series(l.segments.iter().map(|s| {
                    DashedPathElement::new(scaled(s, ts, ys), style::DASH, style::GAP, st)
                }))?;
            } else {
                chart.draw_series(
                    l.segments
                        .iter()
                        .map(|s| PathElement::new(scaled(s, ts, ys), st)),
                )?;
            }
        }
    }
    if p.lines.iter().all(Line::is_empty) && p.hlines.is_empty() {
        let (w, h) = area.dim_in_pixel();
        area.draw(&Text::new(
            p.empty_note.clone(),
            (w as i32 / 2, h as i32 / 2),
            style::font(style::AXIS_PX)
                .color(&style::GREY)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))?;
    }
    Ok(())
}

/// Draws a legend sample: a short solid or dashed stroke.
pub(crate) fn legend_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    color: RGBColor,
    dashed: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let st = color.stroke_width(style::LINE_W);
    if dashed {
        for k in 0..3 {
            let a = x + k * 14;
            area.draw(&PathElement::new(vec![(a, y), (a + 8, y)], st))?;
        }
    } else {
        area.draw(&PathElement::new(vec![(x, y), (x + 36, y)], st))?;
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut y = 22;
    let text = style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
    for l in p.lines.iter().filter(|l| !l.is_empty()) {
        legend_sample(area, (4, y), l.color, l.dashed)?;
        area.draw(&Text::new(l.label.clone(), (48, y), text.clone()))?;
        y += style::LEGEND_ROW;
    }
    for (color, note) in &p.notes {
        area.draw(&Rectangle::new([(4, y - 1), (40, y + 1)], color.filled()))?;
        area.draw(&Text::new(note.clone(), (48, y), text.clone()))?;
        y += style::LEGEND_ROW;
    }
    for h in &p.hlines {
        if let Some(label) = &h.label {
            legend_sample(area, (4, y), h.color, true)?;
            area.draw(&Text::new(label.clone(), (48, y), text.clone()))?;
            y += style::LEGEND_ROW;
        }
    }
    if let Some((label, bands)) = &p.bands
        && !bands.is_empty()
    {
        area.draw(&Rectangle::new(
            [(4, y - 8), (40, y + 8)],
            style::BAND.filled(),
        ))?;
        area.draw(&Text::new(label.clone(), (48, y), text.clone()))?;
    }
    Ok(())
}

//! The 3-D view of the flown path: an orthographic projection, equal scale
//! on every axis, drawn by hand on a 2-D canvas (z up, right-handed), with a
//! metric floor grid, a z scale, the desired path, the path's shadow on the
//! floor, and numbered snapshots of the vehicle as an X-frame at its attitude.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figures::title;
use crate::log::Log;
use crate::series::{active_window, rotate, snapshot_indices};
use crate::sheet::{DrawResult, legend_sample};
use crate::style::{self, Scale};

/// Number of vehicle snapshots, as in the paper's Figs. 3–4.
pub const SNAPSHOTS: usize = 8;

const PATH: RGBColor = RGBColor(31, 60, 140);
const DESIRED: RGBColor = RGBColor(230, 120, 20);
const SHADOW: RGBColor = RGBColor(200, 200, 200);
const FRONT: RGBColor = style::X;
const REAR: RGBColor = RGBColor(30, 30, 30);
const THRUST: RGBColor = style::Z;

type P3 = [f64; 3];

/// The flown path, the desired path (gaps split it) and the snapshots, in
/// axis numbers (metres divided by `scale.unit`, one unit for all three
/// axes so the scale stays equal).
pub(crate) struct PathData {
    pub scale: Scale,
    pub flown: Vec<P3>,
    pub desired: Vec<Vec<P3>>,
    /// `(time, position, quaternion)` for each snapshot.
    pub snapshots: Vec<(f64, P3, [f64; 4])>,
}

fn cell(c: Option<&[Option<f64>]>, i: usize) -> Option<f64> {
    c.and_then(|c| c[i]).filter(|v| v.is_finite())
}

pub(crate) fn path_data(log: &Log, snapshot_times: Option<&[f64]>) -> PathData {
    let n = log.len();
    let [x, y, z] = ["x", "y", "z"].map(|c| log.column(c));
    let [xd, yd, zd] = ["x_d", "y_d", "z_d"].map(|c| log.column(c));
    let q: [_; 4] = ["qw", "qx", "qy", "qz"].map(|c| log.column(c));
    let pos = |i| Some([cell(x, i)?, cell(y, i)?, cell(z, i)?]);
    let flown: Vec<P3> = (0..n).filter_map(pos).collect();
    let mut desired = Vec::new();
    let mut cur = Vec::new();
    for i in 0..n {
        match (cell(xd, i), cell(yd, i), cell(zd, i)) {
            (Some(a), Some(b), Some(c)) => cur.push([a, b, c]),
            _ => {
                if !cur.is_empty() {
                    desired.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        desired.push(cur);
    }
    let indices = match snapshot_times {
        Some(times) => times
            .iter()
            .flat_map(|&t| snapshot_indices(log.time(), (t, t), 1))
            .collect(),
        None => snapshot_indices(log.time(), active_window(log), SNAPSHOTS),
    };
    let snapshots: Vec<(f64, P3, [f64; 4])> = indices
        .into_iter()
        .filter_map(|i| {
            let p = pos(i)?;
            let qi = [
                cell(q[0], i)?,
                cell(q[1], i)?,
                cell(q[2], i)?,
                cell(q[3], i)?,
            ];
            Some((log.time()[i], p, qi))
        })
        .collect();
    let mag = flown
        .iter()
        .chain(desired.iter().flatten())
        .flatten()
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    let scale = Scale::fit(-mag, mag);
    let to_axis = |p: &P3| p.map(|v| scale.apply(v));
    PathData {
        scale,
        flown: flown.iter().map(to_axis).collect(),
        desired: desired
            .iter()
            .map(|seg| seg.iter().map(to_axis).collect())
            .collect(),
        snapshots: snapshots
            .into_iter()
            .map(|(t, p, q)| (t, to_axis(&p), q))
            .collect(),
    }
}

/// Orthographic camera: azimuth about z, elevation above the floor.
struct View {
    right: P3,
    up: P3,
    scale: f64,
    offset: (f64, f64),
}

impl View {
    fn new(az: f64, el: f64) -> View {
        View {
            right: [-az.sin(), az.cos(), 0.0],
            up: [-el.sin() * az.cos(), -el.sin() * az.sin(), el.cos()],
            scale: 1.0,
            offset: (0.0, 0.0),
        }
    }
    fn raw(&self, p: P3) -> (f64, f64) {
        (dot(p, self.right), dot(p, self.up))
    }
    fn px(&self, p: P3) -> (i32, i32) {
        let (u, v) = self.raw(p);
        (
            (self.offset.0 + self.scale * u).round() as i32,
            (self.offset.1 - self.scale * v).round() as i32,
        )
    }
}

fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The box the scene is drawn in: data extent plus a margin, no axis
/// thinner than a quarter of the widest (so a flat path stays readable).
fn scene_box(d: &PathData) -> (P3, P3) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let all = d.flown.iter().chain(d.desired.iter().flatten());
    for p in all {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if !lo[0].is_finite() {
        return ([-1.0; 3], [1.0; 3]);
    }
    let widest = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max).max(1.0);
    let min_span = 0.25 * widest;
    let margin = 0.08 * widest;
    for k in 0..3 {
        let span = hi[k] - lo[k];
        if span < min_span {
            let mid = 0.5 * (lo[k] + hi[k]);
            lo[k] = mid - 0.5 * min_span;
            hi[k] = mid + 0.5 * min_span;
        }
        lo[k] -= margin;
        hi[k] += margin;
    }
    (lo, hi)
}

pub(crate) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    snapshot_times: Option<&[f64]>,
    note: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let d = path_data(log, snapshot_times);
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (title_area, body) = root.split_vertically(style::TITLE_H);
    style::draw_title(
        &title_area,
        &title(log, &format!("3-D path with vehicle snapshots{note}")),
    )?;
    let (scene, legend) = body.split_horizontally(w - style::LEGEND_W - 40);

    let (lo, hi) = scene_box(&d);
    let widest = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    // Look across the path's longer horizontal extent.
    let (sx, sy) = (hi[0] - lo[0], hi[1] - lo[1]);
    let az = if sy > 1.5 * sx {
        (-20f64).to_radians()
    } else if sx > 1.5 * sy {
        (-70f64).to_radians()
    } else {
        (-50f64).to_radians()
    };
    let mut view = View::new(az, 24f64.to_radians());
    // Fit the box's corners into the scene area with room for labels.
    let corners: Vec<P3> = (0..8)
        .map(|m| {
            [
                if m & 1 == 0 { lo[0] } else { hi[0] },
                if m & 2 == 0 { lo[1] } else { hi[1] },
                if m & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for c in &corners {
        let (u, v) = view.raw(*c);
        umin = umin.min(u);
        umax = umax.max(u);
        vmin = vmin.min(v);
        vmax = vmax.max(v);
    }
    let (sw, sh) = scene.dim_in_pixel();
    let (pad_x, pad_top, pad_bottom) = (90.0, 30.0, 70.0);
    let scale = ((sw as f64 - 2.0 * pad_x) / (umax - umin))
        .min((sh as f64 - pad_top - pad_bottom) / (vmax - vmin));
    view.scale = scale;
    view.offset = (
        sw as f64 / 2.0 - scale * 0.5 * (umin + umax),
        pad_top + (sh as f64 - pad_top - pad_bottom) / 2.0 + scale * 0.5 * (vmin + vmax),
    );

    draw_floor(&scene, &view, lo, hi, d.scale)?;

    // Shadow of the flown path on the floor.
    let floor_z = lo[2];
    let thin = |pts: &[P3]| -> Vec<P3> {
        let step = (pts.len() / (2 * style::MAX_BUCKETS)).max(1);
        let mut v: Vec<P3> = pts.iter().step_by(step).copied().collect();
        if let Some(l) = pts.last()
            && v.last() != Some(l)
        {
            v.push(*l);
        }
        v
    };
    let flown = thin(&d.flown);
    let shadow: Vec<(i32, i32)> = flown
        .iter()
        .map(|p| view.px([p[0], p[1], floor_z]))
        .collect();
    scene.draw(&PathElement::new(shadow, SHADOW.stroke_width(2)))?;
    for seg in &d.desired {
        let pts: Vec<(i32, i32)> = thin(seg).iter().map(|p| view.px(*p)).collect();
        scene.draw(&DashedPathElement::new(
            pts,
            style::DASH,
            style::GAP,
            DESIRED.stroke_width(2),
        ))?;
    }
    let pts: Vec<(i32, i32)> = flown.iter().map(|p| view.px(*p)).collect();
    scene.draw(&PathElement::new(pts, PATH.stroke_width(2)))?;

    // Snapshots: drop line, X-frame, thrust axis, number.
    let arm = 0.045 * widest;
    let label = style::font(18.0).pos(Pos::new(HPos::Center, VPos::Center));
    let mut placed: Vec<(i32, i32)> = Vec::new();
    for (_, p, q) in &d.snapshots {
        scene.draw(&DashedPathElement::new(
            vec![view.px(*p), view.px([p[0], p[1], floor_z])],
            3,
            4,
            style::GREY.stroke_width(1),
        ))?;
        let body = |b: P3| {
            let r = rotate(*q, b);
            view.px([p[0] + r[0], p[1] + r[1], p[2] + r[2]])
        };
        let s = arm / std::f64::consts::SQRT_2;
        // Rotors 1 (+,+), 2 (-,+), 3 (-,-), 4 (+,-); front (+x) arms red.
        let rotors = [[s, s, 0.0], [-s, s, 0.0], [-s, -s, 0.0], [s, -s, 0.0]];
        for (i, r) in rotors.iter().enumerate() {
            let color = if i == 0 || i == 3 { FRONT } else { REAR };
            scene.draw(&PathElement::new(
                vec![body([0.0; 3]), body(*r)],
                color.stroke_width(3),
            ))?;
            let disc: Vec<(i32, i32)> = (0..=16)
                .map(|j| {
                    let a = j as f64 * std::f64::consts::TAU / 16.0;
                    let rr = 0.38 * arm;
                    body([r[0] + rr * a.cos(), r[1] + rr * a.sin(), 0.0])
                })
                .collect();
            scene.draw(&PathElement::new(disc, color.stroke_width(1)))?;
        }
        scene.draw(&PathElement::new(
            vec![body([0.0; 3]), body([0.0, 0.0, 0.9 * arm])],
            THRUST.stroke_width(3),
        ))?;
        let (lx, mut ly) = view.px([p[0], p[1], p[2] + 1.9 * arm]);
        // Keep numbers of snapshots that coincide (a closed path, a final
        // hover) readable: stack them upwards.
        while placed
            .iter()
            .any(|&(x, y): &(i32, i32)| (x - lx).abs() < 24 && (y - ly).abs() < 24)
        {
            ly -= 25;
        }
        placed.push((lx, ly));
    }
    // A desired path that stays at one point (a hover target) shows as a marker.
    for seg in &d.desired {
        let (a, b) = (seg[0], seg[seg.len() - 1]);
        let extent = seg
            .iter()
            .map(|p| (0..3).map(|k| (p[k] - a[k]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        if extent < 0.01 * widest {
            scene.draw(&Circle::new(view.px(b), 7, DESIRED.stroke_width(3)))?;
        }
    }
    // Numbers last, above every frame.
    for (k, &(lx, ly)) in placed.iter().enumerate() {
        scene.draw(&Circle::new((lx, ly), 11, WHITE.filled()))?;
        scene.draw(&Circle::new((lx, ly), 11, BLACK.stroke_width(1)))?;
        scene.draw(&Text::new(format!("{}", k + 1), (lx, ly), label.clone()))?;
    }

    draw_legend(&legend, &d)?;
    Ok(())
}

fn draw_floor<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    lo: P3,
    hi: P3,
    scale: Scale,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let z0 = lo[2];
    let widest = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let step = style::nice_step(widest, 6);
    // At most a few dozen ticks, whatever the numbers (the box is in axis
    // numbers, so there are about six).
    let ticks = |a: f64, b: f64| -> Vec<f64> {
        let first = (a / step).ceil() as i64;
        let last = (b / step).floor() as i64;
        (first..=last.min(first.saturating_add(40)))
            .map(|i| i as f64 * step)
            .collect()
    };
    let fmt = style::tick_formatter(0.0, widest * 8.0 / 6.0);
    let grid = style::GRID.stroke_width(1);
    // Floor outline and grid.
    let outline = vec![
        view.px([lo[0], lo[1], z0]),
        view.px([hi[0], lo[1], z0]),
        view.px([hi[0], hi[1], z0]),
        view.px([lo[0], hi[1], z0]),
        view.px([lo[0], lo[1], z0]),
    ];
    area.draw(&Polygon::new(
        outline.clone(),
        RGBColor(248, 248, 248).filled(),
    ))?;
    for x in ticks(lo[0], hi[0]) {
        area.draw(&PathElement::new(
            vec![view.px([x, lo[1], z0]), view.px([x, hi[1], z0])],
            grid,
        ))?;
    }
    for y in ticks(lo[1], hi[1]) {
        area.draw(&PathElement::new(
            vec![view.px([lo[0], y, z0]), view.px([hi[0], y, z0])],
            grid,
        ))?;
    }
    area.draw(&PathElement::new(outline, style::GREY.stroke_width(1)))?;

    // Which floor edges face the viewer: label x along the front x edge,
    // y along the front y edge; z rises at the left-most corner.
    let depth_dir = cross(view.right, view.up);
    let front_y = if depth_dir[1] < 0.0 { lo[1] } else { hi[1] };
    let front_x = if depth_dir[0] > 0.0 { hi[0] } else { lo[0] };
    let tick_text = style::font(style::TICK_PX).pos(Pos::new(HPos::Center, VPos::Center));
    let away = |p: P3, dir: P3, px: f64| {
        // A point `px` pixels from p along the projected direction `dir`.
        let (u, v) = view.raw(dir);
        let n = (u * u + v * v).sqrt().max(1e-9);
        let (x, y) = view.px(p);
        (x + (px * u / n) as i32, y - (px * v / n) as i32)
    };
    let out_y = [0.0, front_y - 0.5 * (lo[1] + hi[1]), 0.0];
    let out_x = [front_x - 0.5 * (lo[0] + hi[0]), 0.0, 0.0];
    for x in ticks(lo[0], hi[0]) {
        let p = [x, front_y, z0];
        area.draw(&Text::new(fmt(&x), away(p, out_y, 18.0), tick_text.clone()))?;
    }
    for y in ticks(lo[1], hi[1]) {
        let p = [front_x, y, z0];
        area.draw(&Text::new(fmt(&y), away(p, out_x, 22.0), tick_text.clone()))?;
    }
    let axis_text = style::font(style::AXIS_PX).pos(Pos::new(HPos::Center, VPos::Center));
    let mid_x = [0.5 * (lo[0] + hi[0]), front_y, z0];
    area.draw(&Text::new(
        scale.label("x (m)"),
        away(mid_x, out_y, 46.0),
        axis_text.clone(),
    ))?;
    let mid_y = [front_x, 0.5 * (lo[1] + hi[1]), z0];
    area.draw(&Text::new(
        scale.label("y (m)"),
        away(mid_y, out_x, 52.0),
        axis_text.clone(),
    ))?;

    // z scale at the left-most floor corner.
    let floor_corners = [
        [lo[0], lo[1], z0],
        [hi[0], lo[1], z0],
        [hi[0], hi[1], z0],
        [lo[0], hi[1], z0],
    ];
    let corner = floor_corners
        .iter()
        .copied()
        .min_by(|a, b| view.raw(*a).0.total_cmp(&view.raw(*b).0))
        .unwrap_or(floor_corners[0]);
    let top = [corner[0], corner[1], hi[2]];
    area.draw(&PathElement::new(
        vec![view.px(corner), view.px(top)],
        style::GREY.stroke_width(1),
    ))?;
    let right_text = style::font(style::TICK_PX).pos(Pos::new(HPos::Right, VPos::Center));
    for z in ticks(lo[2], hi[2]) {
        let (x, y) = view.px([corner[0], corner[1], z]);
        area.draw(&PathElement::new(
            vec![(x - 6, y), (x, y)],
            style::GREY.stroke_width(1),
        ))?;
        area.draw(&Text::new(fmt(&z), (x - 10, y), right_text.clone()))?;
    }
    let (x, y) = view.px(top);
    area.draw(&Text::new(
        scale.label("z (m)"),
        (x, y - 18),
        style::font(style::AXIS_PX).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}

fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, d: &PathData) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let text = style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = 30;
    let mut row =
        |area: &DrawingArea<DB, Shift>, c: RGBColor, dashed: bool, s: &str| -> DrawResult {
            legend_sample(area, (4, y), c, dashed)?;
            area.draw(&Text::new(s.to_owned(), (48, y), text.clone()))?;
            y += style::LEGEND_ROW;
            Ok(())
        };
    row(area, PATH, false, "flown path")?;
    if !d.desired.is_empty() {
        row(area, DESIRED, true, "desired path (○ target)")?;
    }
    row(area, SHADOW, false, "shadow on floor")?;
    row(area, FRONT, false, "front arms (rotors 1, 4)")?;
    row(area, REAR, false, "rear arms (rotors 2, 3)")?;
    row(area, THRUST, false, "thrust axis (body z)")?;
    y += 12;
    area.draw(&Text::new("snapshots (vehicle", (4, y), text.clone()))?;
    y += style::LEGEND_ROW - 4;
    area.draw(&Text::new("enlarged, not to scale):", (4, y), text.clone()))?;
    y += style::LEGEND_ROW;
    for (k, (t, _, _)) in d.snapshots.iter().enumerate() {
        area.draw(&Text::new(
            format!("{}:  t = {t:.1} s", k + 1),
            (14, y),
            text.clone(),
        ))?;
        y += style::LEGEND_ROW;
    }
    Ok(())
}

//! Sizes, colours and fonts shared by every figure.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::sheet::DrawResult;

/// PNG and SVG size, pixels.
pub const SIZE: (u32, u32) = (1200, 800);
pub const TITLE_H: u32 = 48;
pub const LEGEND_W: u32 = 220;
pub const LEGEND_ROW: i32 = 24;
pub const TITLE_PX: f64 = 26.0;
pub const AXIS_PX: f64 = 20.0;
pub const TICK_PX: f64 = 16.0;
pub const LEGEND_PX: f64 = 17.0;
pub const LINE_W: u32 = 2;
pub const DASH: i32 = 9;
pub const GAP: i32 = 6;
/// Polylines are reduced to about twice this many points (min/max per bucket).
pub const MAX_BUCKETS: usize = 1200;

/// Axis colours: x red, y green, z blue (and the scalar / w component black).
pub const X: RGBColor = RGBColor(214, 39, 40);
pub const Y: RGBColor = RGBColor(44, 160, 44);
pub const Z: RGBColor = RGBColor(31, 119, 180);
pub const W: RGBColor = RGBColor(40, 40, 40);
pub const XYZ: [RGBColor; 3] = [X, Y, Z];
/// Rotors 1..4.
pub const ROTOR: [RGBColor; 4] = [
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
];
pub const LIMIT: RGBColor = RGBColor(0, 0, 0);
pub const GREY: RGBColor = RGBColor(120, 120, 120);
pub const GRID: RGBColor = RGBColor(200, 200, 200);
pub const GRID_LIGHT: RGBColor = RGBColor(235, 235, 235);
pub const BAND: RGBColor = RGBColor(255, 224, 224);

const FAMILY: &str = "sans-serif";

/// Registers the embedded font (Noto Sans Regular) for PNG text. SVG text
/// names the family and needs no font data.
pub fn init_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped by `ttf-noto-sans`; if
        // registration ever failed, PNG text would be missing but nothing panics.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, ttf_noto_sans::REGULAR);
    });
}

pub fn font(px: f64) -> TextStyle<'static> {
    (FAMILY, px).into_font().color(&BLACK)
}

/// How an axis's values map to the numbers drawn on it: `axis = value /
/// unit`, `unit` a power of ten that keeps the axis numbers moderate.
///
/// Values far from 1 (a hover at 1.7e308 m, a span that overflows f64, a
/// subnormal) would otherwise reach plotters' tick search, which does not
/// finish on them, and overflow the range arithmetic. With a `unit` the axis
/// reads e.g. `z (m) ×1e308`; for ordinary values (magnitudes from 1e-4 to
/// 1e6) the unit is 1 and nothing changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// The power of ten one axis number stands for.
    pub unit: f64,
    /// Its exponent.
    pub exponent: i32,
}

impl Scale {
    /// The identity.
    pub const ONE: Scale = Scale {
        unit: 1.0,
        exponent: 0,
    };

    /// The scale for finite values within `[lo, hi]` (the identity for
    /// anything else).
    pub fn fit(lo: f64, hi: f64) -> Scale {
        let mag = lo.abs().max(hi.abs());
        if !(mag.is_finite() && mag > 0.0) {
            return Scale::ONE;
        }
        let e = mag.log10().floor();
        if (-4.0..=6.0).contains(&e) {
            return Scale::ONE;
        }
        // 1e-307 is the smallest power of ten that is a normal f64.
        let exponent = e.clamp(-307.0, 308.0) as i32;
        Scale {
            // The nearest f64 to 10^exponent (powi rounds on the way).
            unit: format!("1e{exponent}").parse().unwrap_or(1.0),
            exponent,
        }
    }

    /// The axis number for `v`.
    pub fn apply(self, v: f64) -> f64 {
        if self.unit == 1.0 { v } else { v / self.unit }
    }

    /// An axis label with the unit named, e.g. `z (m) ×1e308`.
    pub fn label(self, text: &str) -> String {
        if self.unit == 1.0 {
            text.to_owned()
        } else {
            format!("{text} ×1e{}", self.exponent)
        }
    }
}

/// `[lo, hi]` widened by 6 % (or to a sensible span when flat or empty).
pub fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let floor = 1e-3_f64.max(1e-3 * lo.abs().max(hi.abs()));
    if span < floor {
        let mid = 0.5 * (lo + hi);
        return (
            mid - floor.max(0.05 * mid.abs()),
            mid + floor.max(0.05 * mid.abs()),
        );
    }
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// Tick labels with as many decimals as the range's tick step needs.
pub fn tick_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let step = nice_step((hi - lo).abs(), 8);
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil().clamp(0.0, 9.0) as usize
    };
    move |v: &f64| {
        let v = if v.abs() < step * 1e-6 { 0.0 } else { *v };
        format!("{v:.decimals$}")
    }
}

/// A 1-2-5 step giving about `count` intervals over `span`.
pub fn nice_step(span: f64, count: usize) -> f64 {
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / count.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

pub fn draw_title<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, title: &str) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        title.to_owned(),
        (w as i32 / 2, h as i32 / 2 + 4),
        font(TITLE_PX).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}

//! Charts drawn with plotters to an SVG string (inlined in the HTML, saved as `.svg`); the PNG
//! beside it is rasterized from that string by `raster`.

use crate::data::SliceData;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::error::Error;
use std::sync::Once;

type DrawResult = Result<(), Box<dyn Error>>;

static FONT: Once = Once::new();

/// The embedded font: plotters measures text with it for layout, and resvg draws the PNG with it.
pub(crate) const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font once, so text is measured the same on every machine.
pub(crate) fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES);
    });
}

/// Renders a drawing expression (using the area named by `$root`) to an SVG string; evaluates
/// to `Result<String, String>`. The PNG is rasterized from this string (see `raster`), so the
/// two files are one picture.
macro_rules! render_svg {
    ($size:expr, |$root:ident| $body:expr) => {{
        $crate::charts::register_font();
        let mut svg = String::new();
        let mut result: Result<(), String> = Ok(());
        {
            let $root = plotters::prelude::IntoDrawingArea::into_drawing_area(
                plotters::prelude::SVGBackend::with_string(&mut svg, $size),
            );
            if let Err(e) = $body {
                result = Err(e.to_string());
            } else if let Err(e) = $root.present() {
                result = Err(e.to_string());
            }
        }
        result.map(|_| svg)
    }};
}
pub(crate) use render_svg;

/// Colours of the families in bar charts (colour-blind friendly, Okabe–Ito).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// Classes of the workspace slices, coloured as in the paper's Figs. 3–5.
pub const ADMISSIBLE: RGBColor = RGBColor(244, 211, 66);
/// Inside W_S but not admissible with this method.
pub const INSIDE_ONLY: RGBColor = RGBColor(142, 201, 240);
/// Outside W_S.
pub const OUTSIDE: RGBColor = RGBColor(31, 59, 115);

/// A grouped bar chart: for each sweep value (x group), one bar per series; a dashed line at
/// `reference`.
pub fn grouped_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    groups: &[String],
    series: &[(String, Vec<Option<f64>>)],
    reference: Option<(String, f64)>,
    y_label: &str,
    x_label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let n = groups.len().max(1);
    // The legend gets its own strip on the right, so it never covers a bar; percentages live
    // in [0, 100]. Group g is centred on x = g, so the integer ticks carry the group labels.
    let (width, _) = root.dim_in_pixel();
    let (plot, legend) = root.split_horizontally(width.saturating_sub(270));
    let lo = -0.5;
    let hi = n as f64 - 0.5;
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(56)
        .build_cartesian_2d(lo..hi, 0f64..100f64)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(TRANSPARENT)
        .x_labels(n)
        .x_label_formatter(&|v| {
            let g = v.round();
            if (v - g).abs() < 1e-6 && g >= 0.0 && (g as usize) < groups.len() {
                groups[g as usize].clone()
            } else {
                String::new()
            }
        })
        .y_labels(11)
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()?;
    let k = series.len().max(1) as f64;
    let bar = 0.8 / k;
    let mut entries: Vec<(String, RGBColor, bool)> = Vec::new();
    for (s, (name, values)) in series.iter().enumerate() {
        let color = PALETTE[s % PALETTE.len()];
        let bars = values.iter().enumerate().filter_map(|(g, v)| {
            v.map(|v| {
                let x0 = g as f64 - 0.4 + s as f64 * bar;
                Rectangle::new([(x0, 0.0), (x0 + bar * 0.92, v)], color.filled())
            })
        });
        chart.draw_series(bars)?;
        entries.push((name.clone(), color, false));
    }
    if let Some((name, value)) = reference {
        chart.draw_series(DashedLineSeries::new(
            vec![(lo, value), (hi, value)],
            6,
            4,
            BLACK.stroke_width(2),
        ))?;
        entries.push((name, BLACK, true));
    }
    bar_legend(&legend, &entries)
}

/// A bar chart's legend strip: a filled square per series, a dashed line for a reference.
fn bar_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, bool)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    for (i, (name, color, dashed)) in entries.iter().enumerate() {
        let y = 60 + 24 * i as i32;
        if *dashed {
            legend.draw(&PathElement::new(
                vec![(8, y + 7), (26, y + 7)],
                color.stroke_width(2),
            ))?;
        } else {
            legend.draw(&Rectangle::new([(8, y), (26, y + 14)], color.filled()))?;
        }
        legend.draw(&Text::new(name.clone(), (32, y), ("sans-serif", 13)))?;
    }
    Ok(())
}

/// Horizontal bars of time per solve on a log axis, one row per method.
pub fn timing_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    rows: &[(String, f64, f64)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    // Decade bounds, so the bars start at a labelled tick (the axis' left end).
    let max = rows.iter().map(|r| r.2.max(r.1)).fold(10.0f64, f64::max);
    let max = 10f64.powf(max.log10().ceil());
    let min = rows
        .iter()
        .map(|r| r.1)
        .filter(|v| *v > 0.0)
        .fold(max, f64::min)
        .max(1.0);
    let min = 10f64.powf((min.log10() - 1e-9).floor());
    let n = rows.len().max(1);
    let names: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        // Room for the last decade's label, centred on the axis' right end.
        .margin_right(36)
        .x_label_area_size(40)
        .y_label_area_size(230)
        .build_cartesian_2d((min..max).log_scale(), 0f64..n as f64)?;
    chart
        .configure_mesh()
        .y_labels(2 * n + 1)
        .y_label_formatter(&|v| {
            let i = (*v - 0.5).round();
            if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                names[names.len() - 1 - i as usize].clone()
            } else {
                String::new()
            }
        })
        .disable_y_mesh()
        .x_label_formatter(&|v| decade_label(*v))
        .x_desc("time per solve (log scale; bars start at the left axis)")
        .label_style(("sans-serif", 12))
        .draw()?;
    let top = |i: usize| (n - 1 - i) as f64;
    chart
        .draw_series(rows.iter().enumerate().map(|(i, r)| {
            Rectangle::new(
                [(min, top(i) + 0.15), (r.1.max(min), top(i) + 0.85)],
                PALETTE[0].filled(),
            )
        }))?
        .label("median")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], PALETTE[0].filled()));
    chart
        .draw_series(rows.iter().enumerate().map(|(i, r)| {
            PathElement::new(
                vec![(r.2.max(min), top(i) + 0.1), (r.2.max(min), top(i) + 0.9)],
                PALETTE[5].stroke_width(2),
            )
        }))?
        .label("p95")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x + 6, y - 6), (x + 6, y + 6)],
                PALETTE[5].stroke_width(2),
            )
        });
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Small multiples of a workspace slice, one panel per (title, method id); rows of equal cells
/// are merged into one rectangle to keep the SVG small.
pub fn slice_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    slice: &SliceData,
    panels: &[(String, String)],
    columns: usize,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(40);
    title_area.titled(title, ("sans-serif", 20))?;
    let (body, legend) = body.split_vertically(body.dim_in_pixel().1.saturating_sub(36));
    let rows = panels.len().div_ceil(columns.max(1));
    let areas = body.split_evenly((rows.max(1), columns.max(1)));
    let Some(extent) = Extent::of(slice) else {
        return Ok(());
    };
    for (area, (name, method)) in areas.iter().zip(panels) {
        let Some(adm) = slice.admissible.get(method) else {
            continue;
        };
        let mut chart = slice_panel(area, name, &extent)?;
        let class = |c: usize| {
            if adm[c] {
                ADMISSIBLE
            } else if slice.inside[c] {
                INSIDE_ONLY
            } else {
                OUTSIDE
            }
        };
        chart.draw_series(cell_runs(slice, &extent, class))?;
    }
    // Legend strip.
    let items = [
        (ADMISSIBLE, "admissible with this method"),
        (INSIDE_ONLY, "inside the static workspace, not admissible"),
        (OUTSIDE, "outside the static workspace"),
    ];
    let mut x = 20i32;
    for (color, text) in items {
        legend.draw(&Rectangle::new([(x, 8), (x + 18, 26)], color.filled()))?;
        legend.draw(&Text::new(text, (x + 24, 10), ("sans-serif", 13)))?;
        // DejaVu Sans averages about 0.55 em a character: 7.2 px at 13 px.
        x += 24 + (7.2 * text.chars().count() as f64) as i32 + 30;
    }
    Ok(())
}

/// The height in pixels that a slice panel `width` pixels wide needs to show the slice's box to
/// scale (within [120, 420], so extreme boxes stay legible): the box's height at the width
/// left beside the label area, plus the caption and the x labels.
fn slice_panel_height(slice: &SliceData, width: u32) -> u32 {
    let aspect = Extent::of(slice).map_or(1.0, |e| e.height() / e.width());
    let plot_w = width.saturating_sub(SLICE_LABEL_AREA + 14) as f64;
    (plot_w * aspect + 80.0).clamp(120.0, 420.0).round() as u32
}

/// Width in pixels of the colour bar strip beside value maps.
pub const COLOUR_BAR_WIDTH: u32 = 110;

/// Columns and pixel size of a slice figure of `panels` panels with a strip `side` pixels wide
/// beside them (the colour bar, or 0): up to four panels a row, each at least 300 px wide, the
/// figure at least 900 px wide so the legend fits, and panels as tall as their box needs.
pub fn slice_figure_size(slice: &SliceData, panels: usize, side: u32) -> (usize, (u32, u32)) {
    let columns = panels.clamp(1, 4);
    let width = (300 * columns as u32).max(900);
    let rows = panels.div_ceil(columns) as u32;
    let panel_height = slice_panel_height(slice, (width - side) / columns as u32);
    (columns, (width, 76 + panel_height * rows))
}

/// The box a slice's cells cover: the cell centres ± half a step (0.05 for a single row or
/// column).
#[derive(Debug, Clone, Copy)]
struct Extent {
    dx: f64,
    dy: f64,
    x: (f64, f64),
    y: (f64, f64),
}

impl Extent {
    fn of(slice: &SliceData) -> Option<Extent> {
        let (xs, ys) = (&slice.xs, &slice.ys);
        let (&x_first, &x_last, &y_first, &y_last) =
            (xs.first()?, xs.last()?, ys.first()?, ys.last()?);
        let step = |v: &[f64]| if v.len() > 1 { v[1] - v[0] } else { 0.05 };
        let (dx, dy) = (step(xs), step(ys));
        Some(Extent {
            dx,
            dy,
            x: (x_first - dx / 2.0, x_last + dx / 2.0),
            y: (y_first - dy / 2.0, y_last + dy / 2.0),
        })
    }

    fn width(&self) -> f64 {
        self.x.1 - self.x.0
    }

    fn height(&self) -> f64 {
        self.y.1 - self.y.0
    }
}

/// A slice panel's chart.
type SliceChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One slice panel with its axes drawn, padded so that both axes have the same scale: the
/// plotting area plotters leaves for this caption and these label areas is measured, then
/// padded to the box's proportions.
fn slice_panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    name: &str,
    extent: &Extent,
) -> Result<SliceChart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let (plot_w, plot_h) = plotting_size(area.dim_in_pixel(), name)?;
    let (plot_w, plot_h) = (plot_w as f64, plot_h as f64);
    let scale = (plot_w / extent.width()).min(plot_h / extent.height());
    let pad_x = ((plot_w - scale * extent.width()) / 2.0).max(0.0).round() as u32;
    let pad_y = ((plot_h - scale * extent.height()) / 2.0).max(0.0).round() as u32;
    let mut chart = slice_chart_builder(area, name, (pad_x, pad_y))
        .build_cartesian_2d(extent.x.0..extent.x.1, extent.y.0..extent.y.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(5)
        .y_labels(3)
        .label_style(("sans-serif", 11))
        .y_label_offset(0)
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()?;
    Ok(chart)
}

/// The slice's cells as rectangles, one per run of equal colour along a row (which keeps the
/// SVG small); `colour` gives the colour of the cell `iy · nx + ix`.
fn cell_runs(
    slice: &SliceData,
    extent: &Extent,
    colour: impl Fn(usize) -> RGBColor,
) -> Vec<Rectangle<(f64, f64)>> {
    let (nx, ny) = (slice.xs.len(), slice.ys.len());
    let (dx, dy) = (extent.dx, extent.dy);
    let mut rects = Vec::new();
    for iy in 0..ny {
        let mut ix = 0;
        while ix < nx {
            let c = colour(iy * nx + ix);
            let start = ix;
            while ix < nx && colour(iy * nx + ix) == c {
                ix += 1;
            }
            rects.push(Rectangle::new(
                [
                    (slice.xs[start] - dx / 2.0, slice.ys[iy] - dy / 2.0),
                    (slice.xs[ix - 1] + dx / 2.0, slice.ys[iy] + dy / 2.0),
                ],
                c.filled(),
            ));
        }
    }
    rects
}

/// Colour levels on each side of a value map: few enough that runs of equal colour merge into
/// one rectangle (a small SVG), many enough that the map reads as continuous.
const MAP_LEVELS: f64 = 24.0;

/// Cells of a value map with no value (the method did not apply, or W lost rank).
const NO_VALUE: RGBColor = RGBColor(215, 215, 215);

/// The colour scale of a value map: diverging about zero (blue below, red above, white at 0)
/// when values of both signs occur, else sequential (viridis) from 0 to the largest value.
#[derive(Debug, Clone, Copy)]
pub struct ColourScale {
    /// Lower end of the scale.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Diverging about zero.
    pub diverging: bool,
}

impl ColourScale {
    /// The scale of these values (NaN ignored).
    pub fn of<'a>(values: impl Iterator<Item = &'a f64>) -> ColourScale {
        let (lo, hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
                (a.0.min(v), a.1.max(v))
            });
        if !lo.is_finite() {
            return ColourScale {
                lo: 0.0,
                hi: 1.0,
                diverging: false,
            };
        }
        if lo < 0.0 && hi > 0.0 {
            let r = lo.abs().max(hi);
            ColourScale {
                lo: -r,
                hi: r,
                diverging: true,
            }
        } else if hi <= 0.0 {
            ColourScale {
                lo: lo.min(-1e-300),
                hi: 0.0,
                diverging: false,
            }
        } else {
            ColourScale {
                lo: 0.0,
                hi: hi.max(1e-300),
                diverging: false,
            }
        }
    }

    /// The quantized colour of `v`.
    pub fn colour(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            return NO_VALUE;
        }
        let lerp = |a: (u8, u8, u8), b: (u8, u8, u8), t: f64| {
            let f = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
            RGBColor(f(a.0, b.0), f(a.1, b.1), f(a.2, b.2))
        };
        let ramp = |stops: &[(u8, u8, u8)], t: f64| {
            let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
            let k = (t.floor() as usize).min(stops.len() - 2);
            lerp(stops[k], stops[k + 1], t - k as f64)
        };
        if self.diverging {
            // RdBu (ColorBrewer), blue for negative values.
            let t = ((v / self.hi) * MAP_LEVELS).round() / MAP_LEVELS;
            let (neg, pos) = (
                [(247, 247, 247), (146, 197, 222), (33, 102, 172)],
                [(247, 247, 247), (244, 165, 130), (178, 24, 43)],
            );
            if t < 0.0 {
                ramp(&neg, -t)
            } else {
                ramp(&pos, t)
            }
        } else {
            let t = ((v - self.lo) / (self.hi - self.lo) * MAP_LEVELS).round() / MAP_LEVELS;
            ramp(
                &[
                    (68, 1, 84),
                    (59, 82, 139),
                    (33, 145, 140),
                    (94, 201, 98),
                    (253, 231, 37),
                ],
                t,
            )
        }
    }
}

/// Small multiples of one per-pose output on a workspace slice, one panel per (title, method
/// id), on one colour scale with its colour bar; on a diverging scale the zero contour (the
/// workspace's boundary) is drawn in black. Equal scale on both axes, as the class slices.
pub fn slice_value_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    slice: &SliceData,
    output: &str,
    panels: &[(String, String)],
    columns: usize,
    bar_label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(40);
    title_area.titled(title, ("sans-serif", 20))?;
    let (w_px, _) = body.dim_in_pixel();
    let (body, bar) = body.split_horizontally(w_px.saturating_sub(COLOUR_BAR_WIDTH));
    let rows = panels.len().div_ceil(columns.max(1));
    let areas = body.split_evenly((rows.max(1), columns.max(1)));
    let Some(extent) = Extent::of(slice) else {
        return Ok(());
    };
    let (nx, ny) = (slice.xs.len(), slice.ys.len());
    let none = Vec::new();
    let values_of = |method: &str| {
        slice
            .values
            .get(method)
            .and_then(|v| v.get(output))
            .unwrap_or(&none)
    };
    let scale = ColourScale::of(panels.iter().flat_map(|p| values_of(&p.1).iter()));
    for (area, (name, method)) in areas.iter().zip(panels) {
        let values = values_of(method);
        if values.len() != nx * ny {
            continue;
        }
        let mut chart = slice_panel(area, name, &extent)?;
        chart.draw_series(cell_runs(slice, &extent, |c| scale.colour(values[c])))?;
        if scale.diverging {
            chart.draw_series(
                zero_contour(slice, &extent, values)
                    .into_iter()
                    .map(|e| PathElement::new(e, BLACK.stroke_width(2))),
            )?;
        }
    }
    colour_bar(&bar, &scale, bar_label)
}

/// The zero contour of a slice's `values`: the cell edges between values of opposite signs.
fn zero_contour(slice: &SliceData, extent: &Extent, values: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (slice.xs.len(), slice.ys.len());
    let (dx, dy) = (extent.dx, extent.dy);
    let sign = |c: usize| values[c].is_finite().then(|| values[c] > 0.0);
    let differ = |a: usize, b: usize| matches!((sign(a), sign(b)), (Some(p), Some(q)) if p != q);
    let mut edges = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let c = iy * nx + ix;
            if ix + 1 < nx && differ(c, c + 1) {
                let xe = slice.xs[ix] + dx / 2.0;
                edges.push(vec![
                    (xe, slice.ys[iy] - dy / 2.0),
                    (xe, slice.ys[iy] + dy / 2.0),
                ]);
            }
            if iy + 1 < ny && differ(c, c + nx) {
                let ye = slice.ys[iy] + dy / 2.0;
                edges.push(vec![
                    (slice.xs[ix] - dx / 2.0, ye),
                    (slice.xs[ix] + dx / 2.0, ye),
                ]);
            }
        }
    }
    edges
}

/// The colour bar of `scale` in `bar`, labelled `bar_label`.
fn colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    scale: &ColourScale,
    bar_label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    // The colour bar: the scale from bottom (lo) to top (hi), ticks at both ends and at zero.
    let (_, bar_h) = bar.dim_in_pixel();
    let (top, bottom) = (30i32, bar_h as i32 - 50);
    let steps = 96;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let v = scale.lo + (scale.hi - scale.lo) * (t0 + 0.5 / steps as f64);
        let ya = bottom - ((bottom - top) as f64 * (k + 1) as f64 / steps as f64).round() as i32;
        let yb = bottom - ((bottom - top) as f64 * k as f64 / steps as f64).round() as i32;
        bar.draw(&Rectangle::new(
            [(20, ya), (40, yb)],
            scale.colour(v).filled(),
        ))?;
    }
    bar.draw(&Rectangle::new(
        [(20, top), (40, bottom)],
        BLACK.stroke_width(1),
    ))?;
    let at = |v: f64| {
        bottom - ((v - scale.lo) / (scale.hi - scale.lo) * (bottom - top) as f64).round() as i32
    };
    let mut ticks = vec![scale.lo, scale.hi];
    if scale.lo < 0.0 && scale.hi > 0.0 {
        ticks.push(0.0);
    }
    for v in ticks {
        let y = at(v);
        bar.draw(&PathElement::new(
            vec![(40, y), (46, y)],
            BLACK.stroke_width(1),
        ))?;
        bar.draw(&Text::new(
            significant(v, 3),
            (48, y - 6),
            ("sans-serif", 12),
        ))?;
    }
    bar.draw(&Text::new(
        bar_label.to_string(),
        (4, top - 24),
        ("sans-serif", 12),
    ))?;
    if scale.diverging {
        bar.draw(&Text::new(
            "black: 0".to_string(),
            (4, bottom + 14),
            ("sans-serif", 11),
        ))?;
    }
    bar.draw(&Rectangle::new(
        [(4, bottom + 30), (16, bottom + 42)],
        NO_VALUE.filled(),
    ))?;
    bar.draw(&Text::new(
        "no value".to_string(),
        (20, bottom + 30),
        ("sans-serif", 11),
    ))?;
    Ok(())
}

/// `v` with `digits` significant digits (at most 8 decimals), "0" for zero and "–" when not
/// finite: margins and factors range from 1e-3 to 1e2.
pub(crate) fn significant(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (digits as f64 - 1.0 - v.abs().log10().floor()).clamp(0.0, 8.0) as usize;
    format!("{v:.decimals$}")
}

/// Label area of the slice panels' axes, in pixels: room for the tick labels and, clear of
/// them, the axis title.
const SLICE_LABEL_AREA: u32 = 44;

/// The chart builder of one slice panel, with `pad` pixels added on each side horizontally
/// and vertically.
fn slice_chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    pad: (u32, u32),
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, ("sans-serif", 15))
        .margin_left(pad.0 + 4)
        .margin_right(pad.0 + 10)
        .margin_top(pad.1 + 4)
        .margin_bottom(pad.1)
        .x_label_area_size(SLICE_LABEL_AREA - 8)
        .y_label_area_size(SLICE_LABEL_AREA);
    builder
}

/// The size in pixels of the plotting area of an unpadded slice panel of `size`, measured by
/// laying it out on a scratch SVG (plotters computes the caption's height from the font).
fn plotting_size(size: (u32, u32), caption: &str) -> Result<(u32, u32), Box<dyn Error>> {
    let mut scratch = String::new();
    let area = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
    let chart =
        slice_chart_builder(&area, caption, (0, 0)).build_cartesian_2d(0f64..1.0, 0f64..1.0)?;
    Ok(chart.plotting_area().dim_in_pixel())
}

/// One labelled point of a scatter chart: label, x, y and its colour group (a family).
pub type Point = (String, f64, f64, usize);

/// The x range of `points` and the y axis: `y_range`, or the points' y range padded by 8 %
/// (at least 0.5); (0, 1) without a point.
fn scatter_ranges(points: &[&Point], y_range: Option<(f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let range = |f: fn(&Point) -> f64| {
        points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(f(p)), a.1.max(f(p)))
            })
    };
    let (ymin, ymax) = range(|p| p.2);
    let y = y_range.unwrap_or_else(|| {
        if ymin.is_finite() {
            let pad = ((ymax - ymin) * 0.08).max(0.5);
            (ymin - pad, ymax + pad)
        } else {
            (0.0, 1.0)
        }
    });
    (range(|p| p.1), y)
}

/// A scatter chart with one labelled point per method, coloured by group, and a legend of the
/// groups. `x_log` draws x on a log scale with decade ticks formatted by `x_format`; `y_range`
/// fixes the y axis (percentages live in [0, 100]), otherwise it fits the points.
pub fn labelled_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    points: &[Point],
    groups: &[String],
    axes: (&str, &str),
    x_log: bool,
    y_range: Option<(f64, f64)>,
    stacked: &mut Vec<Vec<String>>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let finite: Vec<&Point> = points
        .iter()
        .filter(|p| p.1.is_finite() && p.2.is_finite() && (!x_log || p.1 > 0.0))
        .collect();
    let ((xmin, xmax), (ylo, yhi)) = scatter_ranges(&finite, y_range);
    if x_log {
        let (lo, hi) = if xmin.is_finite() {
            (
                10f64.powf(xmin.log10().floor()),
                10f64.powf(xmax.log10().ceil().max(xmin.log10().floor() + 1.0)),
            )
        } else {
            (1.0, 10.0)
        };
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d((lo..hi).log_scale(), ylo..yhi)?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .x_label_formatter(&|v| decade_label(*v))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .x_desc(axes.0)
            .y_desc(axes.1)
            .label_style(("sans-serif", 13))
            .draw()?;
        draw_groups(
            &mut chart,
            &finite,
            groups,
            SeriesLabelPosition::LowerRight,
            stacked,
        )?;
    } else {
        let (lo, hi) = if xmin.is_finite() {
            let pad = ((xmax - xmin) * 0.08).max(0.5);
            ((xmin - pad).max(0.0), (xmax + pad).min(100.0))
        } else {
            (0.0, 100.0)
        };
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..hi, ylo..yhi)?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .x_desc(axes.0)
            .y_desc(axes.1)
            .label_style(("sans-serif", 13))
            .draw()?;
        draw_groups(
            &mut chart,
            &finite,
            groups,
            SeriesLabelPosition::UpperLeft,
            stacked,
        )?;
    }
    Ok(())
}

/// Label font size of scatter points, and the width of one character at that size (DejaVu
/// Sans averages about 0.56 em), used to keep labels from overlapping.
const POINT_LABEL_SIZE: f64 = 11.0;
const POINT_LABEL_CHAR: f64 = 0.56 * POINT_LABEL_SIZE;

/// The points of each group in its colour, a legend of the groups (none for a single group:
/// it would name what the title says), and the points' labels placed greedily where they
/// overlap no earlier label or point and stay inside the plot; a label with no free place is
/// left out, and points on top of one another share one label "first (+k)", whose names are
/// pushed to `stacked` for the caption to list (the report's tables list every method).
fn draw_groups<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    points: &[&Point],
    groups: &[String],
    legend: SeriesLabelPosition,
    stacked: &mut Vec<Vec<String>>,
) -> DrawResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (g, name) in groups.iter().enumerate() {
        let color = PALETTE[g % PALETTE.len()];
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| p.3 == g)
                    .map(|p| Circle::new((p.1, p.2), 4, color.filled())),
            )?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 6, y), 4, color.filled()));
    }
    let (x_range, y_range) = chart.plotting_area().get_pixel_range();
    let pixel: Vec<(f64, f64)> = points
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(&(p.1, p.2));
            (x as f64, y as f64)
        })
        .collect();
    let area = (
        (x_range.start as f64, x_range.end as f64),
        (y_range.start as f64, y_range.end as f64),
    );
    let style = ("sans-serif", POINT_LABEL_SIZE).into_font().color(&BLACK);
    let (placed, stacks) = place_labels(points, &pixel, area);
    stacked.extend(stacks);
    // A leader from the marker's edge to the label's nearest point, where one is drawn.
    let leader = BLACK.mix(0.55).stroke_width(1);
    let leaders = placed.iter().filter_map(|l| {
        let (lx, ly) = l.leader?;
        let p = points[l.point];
        let norm = lx.hypot(ly).max(1e-9);
        let start = ((4.0 * lx / norm) as i32, (4.0 * ly / norm) as i32);
        Some(
            EmptyElement::at((p.1, p.2))
                + PathElement::new(vec![start, (lx as i32, ly as i32)], leader),
        )
    });
    chart.draw_series(leaders)?;
    let labels = placed.iter().map(|l| {
        let p = points[l.point];
        EmptyElement::at((p.1, p.2))
            + Text::new(
                l.text.clone(),
                (l.dx as i32, l.dy as i32 + 1),
                style.clone(),
            )
    });
    chart.draw_series(labels)?;
    if groups.len() < 2 {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    Ok(())
}

/// A placed label, offsets in pixels from its point.
#[derive(Debug, Clone, PartialEq)]
struct PlacedLabel {
    /// The index of the point it names.
    point: usize,
    text: String,
    /// The top-left corner of its box.
    dx: f64,
    dy: f64,
    /// Where a leader line from the point ends (the box's nearest point), when one is drawn:
    /// the label is set apart from its point, or another marker is at least as near its box.
    leader: Option<(f64, f64)>,
}

/// The labels of `points` (at `pixel` positions) placed greedily where they overlap no
/// earlier label or point and stay inside `area` (pixel x and y ranges), first beside the
/// point, else farther out with a leader line; a label whose box is no nearer its own marker
/// than every other marker gets a leader too, so no label is ambiguous. A label with no free
/// place is left out, and points on top of one another share one label "first (+k)"; the
/// second list names each such stack's points.
fn place_labels(
    points: &[&Point],
    pixel: &[(f64, f64)],
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> (Vec<PlacedLabel>, Vec<Vec<String>>) {
    let overlaps = |a: &LabelBox, b: &LabelBox| a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
    // Every marker is an obstacle from the start; labels join as they are placed.
    let mut taken: Vec<LabelBox> = pixel
        .iter()
        .map(|&(x, y)| (x - 4.0, y - 4.0, x + 4.0, y + 4.0))
        .collect();
    let mut labels = Vec::new();
    let mut stacks = Vec::new();
    for (i, (p, &(px, py))) in points.iter().zip(pixel).enumerate() {
        // Points drawn on top of one another get one label, "first (+k)", on the first.
        let near = |q: &(f64, f64)| (q.0 - px).abs() <= 3.0 && (q.1 - py).abs() <= 3.0;
        if pixel[..i].iter().any(near) {
            continue;
        }
        let stack: Vec<usize> = std::iter::once(i)
            .chain((i + 1..pixel.len()).filter(|&j| near(&pixel[j])))
            .collect();
        let text = match stack.len() - 1 {
            0 => p.0.clone(),
            others => format!("{} (+{others})", p.0),
        };
        if stack.len() > 1 {
            stacks.push(stack.iter().map(|&j| points[j].0.clone()).collect());
        }
        let w = POINT_LABEL_CHAR * text.chars().count() as f64;
        let h = POINT_LABEL_SIZE + 2.0;
        let free = label_candidates(w, h)
            .into_iter()
            .find_map(|(dx, dy, far)| {
                let b = (px + dx, py + dy, px + dx + w, py + dy + h);
                let inside = b.0 >= x0 && b.2 <= x1 && b.1 >= y0 && b.3 <= y1;
                (inside && !taken.iter().any(|t| overlaps(t, &b))).then_some((b, dx, dy, far))
            });
        let Some((b, dx, dy, far)) = free else {
            continue;
        };
        taken.push(b);
        // Ambiguous when another marker (not of this stack) is at least as near the box.
        let own = box_distance(&b, (px, py));
        let ambiguous = pixel
            .iter()
            .enumerate()
            .any(|(j, &q)| !stack.contains(&j) && box_distance(&b, q) <= own + 1.0);
        let leader = (far || ambiguous).then(|| {
            let (nx, ny) = (px.clamp(b.0, b.2), py.clamp(b.1, b.3));
            (nx - px, ny - py)
        });
        labels.push(PlacedLabel {
            point: i,
            text,
            dx,
            dy,
            leader,
        });
    }
    (labels, stacks)
}

/// A label's or a marker's box in pixels: left, top, right, bottom.
type LabelBox = (f64, f64, f64, f64);

/// The top-left corners, relative to the point, where a `w` × `h` label is tried, in order:
/// beside the point (right, left, above, below, then the diagonals), then the same directions
/// three times farther out (`true`: drawn with a leader line).
fn label_candidates(w: f64, h: f64) -> Vec<(f64, f64, bool)> {
    let ring = |gap: f64| {
        [
            (gap, -h / 2.0),
            (-gap - w, -h / 2.0),
            (-w / 2.0, -gap + 1.0 - h),
            (-w / 2.0, gap - 1.0),
            (gap, -gap + 3.0 - h),
            (gap, gap - 3.0),
            (-gap - w, -gap + 3.0 - h),
            (-gap - w, gap - 3.0),
        ]
    };
    let near = ring(7.0).map(|(dx, dy)| (dx, dy, false));
    let far = ring(21.0).map(|(dx, dy)| (dx, dy, true));
    near.into_iter().chain(far).collect()
}

/// The distance from point `q` to box `b` (0 inside).
fn box_distance(b: &LabelBox, (x, y): (f64, f64)) -> f64 {
    let dx = (b.0 - x).max(x - b.2).max(0.0);
    let dy = (b.1 - y).max(y - b.3).max(0.0);
    dx.hypot(dy)
}

/// The caption's sentence naming the methods drawn on top of one another (a chart's "m (+k)"
/// labels), or nothing when no points share a place.
pub fn stacked_sentence(stacked: &[Vec<String>]) -> String {
    if stacked.is_empty() {
        return String::new();
    }
    let stacks: Vec<String> = stacked
        .iter()
        .map(|s| {
            let names: Vec<String> = s.iter().map(|n| format!("`{n}`")).collect();
            format!("{} with {}", names[0], names[1..].join(", "))
        })
        .collect();
    format!(" Drawn at one place: {}.", stacks.join("; "))
}

/// `100 ns`, `1 µs`, `10 ms`: a duration in nanoseconds for axis ticks.
pub fn format_duration(ns: f64) -> String {
    let (value, unit) = if ns >= 1e9 {
        (ns / 1e9, "s")
    } else if ns >= 1e6 {
        (ns / 1e6, "ms")
    } else if ns >= 1e3 {
        (ns / 1e3, "µs")
    } else {
        (ns, "ns")
    };
    let text = format!("{value:.1}");
    format!("{} {unit}", text.trim_end_matches(".0"))
}

/// A log-scale time axis' tick label: the duration at whole decades, nothing between them
/// (the axis' library places ticks at 2×, 3×, … when the data span a single decade, and
/// labelled those would read as a linear axis).
pub fn decade_label(ns: f64) -> String {
    let exponent = ns.log10();
    if ns > 0.0 && (exponent - exponent.round()).abs() < 1e-9 {
        format_duration(ns)
    } else {
        String::new()
    }
}

/// One panel of [`tension_traces`]: a method's tensions over a trajectory.
pub struct TracePanel<'a> {
    /// Panel title (the method id).
    pub title: &'a str,
    /// Tensions, sample-major (`cables` per sample), NaN where the method has none.
    pub tensions: &'a [f64],
    /// Samples that end a jump (the step into them is one).
    pub jumps: &'a [usize],
}

/// Samples drawn per line of a trace: every k-th, plus both ends of every jump, so a jump
/// stays a vertical edge while the SVG stays small.
const TRACE_POINTS: usize = 120;

/// Small multiples of cable tensions against time along a trajectory, one panel per method:
/// one line per cable, the tension limits as grey lines, jumps marked by red vertical lines.
pub fn tension_traces<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    t: &[f64],
    cables: usize,
    limits: (f64, f64),
    panels: &[TracePanel<'_>],
    columns: usize,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, rest) = root.split_vertically(40);
    title_area.titled(title, ("sans-serif", 20))?;
    let (_, legend_h) = rest.dim_in_pixel();
    let (body, legend) = rest.split_vertically(legend_h.saturating_sub(TRACE_LEGEND_HEIGHT));
    let rows = panels.len().div_ceil(columns.max(1));
    let areas = body.split_evenly((rows.max(1), columns.max(1)));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    let (y0, y1) = trace_range(panels, limits);
    let stride = t.len().div_ceil(TRACE_POINTS).max(1);
    for (area, panel) in areas.iter().zip(panels) {
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 13))
            .margin(6)
            .x_label_area_size(34)
            .y_label_area_size(54)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-9), y0..y1)?;
        chart
            .configure_mesh()
            .x_labels(4)
            .y_labels(4)
            .disable_mesh()
            .x_desc("time (s)")
            .y_desc("tension (force unit)")
            .label_style(("sans-serif", 10))
            .axis_desc_style(("sans-serif", 11))
            .draw()?;
        // The limits where they fall inside the tensions' range.
        for limit in [limits.0, limits.1]
            .into_iter()
            .filter(|l| (y0..=y1).contains(l))
        {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(t0, limit), (t1, limit)],
                BLACK.mix(0.45).stroke_width(2),
            )))?;
        }
        for &j in panel.jumps {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(t[j], y0), (t[j], y1)],
                JUMP_RED.stroke_width(1),
            )))?;
        }
        let mut samples: Vec<usize> = (0..t.len()).step_by(stride).collect();
        samples.extend(panel.jumps.iter().flat_map(|&j| [j.saturating_sub(1), j]));
        samples.push(t.len().saturating_sub(1));
        samples.sort_unstable();
        samples.dedup();
        for cable in 0..cables {
            draw_trace(&mut chart, t, &samples, panel, cables, cable)?;
        }
    }
    trace_legend(&legend, cables)
}

/// Height in pixels of the cable legend under a tension-trace figure.
pub const TRACE_LEGEND_HEIGHT: u32 = 28;

/// The jump lines' colour: red, apart from every cable colour of [`PALETTE`] (its vermillion
/// included).
const JUMP_RED: RGBColor = RGBColor(200, 0, 0);

/// The y range of a tension-trace figure: the tensions drawn (every panel), padded by 5 %, so
/// they fill the panels instead of a strip between far-apart limits; a limit within 10 % of
/// the tensions' span of them is included, so it shows where they near it. The limits alone
/// where no tension is finite.
fn trace_range(panels: &[TracePanel<'_>], (f_min, f_max): (f64, f64)) -> (f64, f64) {
    let finite = panels
        .iter()
        .flat_map(|p| p.tensions.iter().copied())
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let (mut lo, mut hi) = if lo <= hi { (lo, hi) } else { (f_min, f_max) };
    let near = 0.1 * (hi - lo).max(1e-9);
    if f_min < lo && lo - f_min <= near {
        lo = f_min;
    }
    if f_max > hi && f_max - hi <= near {
        hi = f_max;
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

/// One cable's tension in one panel, split where the method has none.
fn draw_trace<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    t: &[f64],
    samples: &[usize],
    panel: &TracePanel<'_>,
    cables: usize,
    cable: usize,
) -> DrawResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let colour = PALETTE[cable % PALETTE.len()];
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut runs = Vec::new();
    for &k in samples {
        let v = panel
            .tensions
            .get(k * cables + cable)
            .copied()
            .unwrap_or(f64::NAN);
        if v.is_finite() {
            run.push((t[k], v));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    runs.push(run);
    for r in runs.into_iter().filter(|r| r.len() > 1) {
        chart.draw_series(LineSeries::new(r, colour.stroke_width(1)))?;
    }
    Ok(())
}

/// The strip naming each cable's colour (and the jump lines').
fn trace_legend<DB: DrawingBackend>(strip: &DrawingArea<DB, Shift>, cables: usize) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let y = (TRACE_LEGEND_HEIGHT / 2) as i32;
    let mut x = 60i32;
    for cable in 0..cables {
        let colour = PALETTE[cable % PALETTE.len()];
        strip.draw(&PathElement::new(
            vec![(x, y), (x + 22, y)],
            colour.stroke_width(3),
        ))?;
        strip.draw(&Text::new(
            format!("cable {}", cable + 1),
            (x + 26, y - 6),
            ("sans-serif", 12),
        ))?;
        x += 90;
    }
    strip.draw(&PathElement::new(
        vec![(x + 10, y - 8), (x + 10, y + 8)],
        JUMP_RED.stroke_width(1),
    ))?;
    strip.draw(&Text::new(
        "jump".to_string(),
        (x + 16, y - 6),
        ("sans-serif", 12),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{box_distance, place_labels, LabelBox, POINT_LABEL_CHAR, POINT_LABEL_SIZE};
    use super::{decade_label, labelled_scatter, register_font, stacked_sentence, timing_bars};
    use plotters::prelude::*;

    /// The box of a placed label, in pixels.
    fn label_box(l: &super::PlacedLabel, at: (f64, f64)) -> LabelBox {
        let w = POINT_LABEL_CHAR * l.text.chars().count() as f64;
        let (x, y) = (at.0 + l.dx, at.1 + l.dy);
        (x, y, x + w, y + POINT_LABEL_SIZE + 2.0)
    }

    /// No label is ambiguous: on clusters of random points, every label drawn without a leader
    /// line is strictly nearer its own marker than any other (by more than a pixel), and every
    /// leader ends on its label's box. Labels never overlap each other or a marker.
    #[test]
    fn a_label_without_a_leader_is_nearest_its_own_point() {
        let mut state = 11u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut leaders, mut plain) = (0, 0);
        for trial in 0..200 {
            let count = 3 + trial % 12;
            // A tight cluster around the middle of a 600 × 400 plot, some points spread out.
            let pixel: Vec<(f64, f64)> = (0..count)
                .map(|k| match k % 3 {
                    0 => (50.0 + 500.0 * next(), 30.0 + 340.0 * next()),
                    _ => (300.0 + 40.0 * next(), 200.0 + 30.0 * next()),
                })
                .collect();
            let names: Vec<super::Point> =
                (0..count).map(|k| (format!("m{k}"), 0.0, 0.0, 0)).collect();
            let points: Vec<&super::Point> = names.iter().collect();
            let (placed, _) = place_labels(&points, &pixel, ((0.0, 600.0), (0.0, 400.0)));
            let boxes: Vec<LabelBox> = placed
                .iter()
                .map(|l| label_box(l, pixel[l.point]))
                .collect();
            for (l, b) in placed.iter().zip(&boxes) {
                let own = pixel[l.point];
                match l.leader {
                    Some((lx, ly)) => {
                        leaders += 1;
                        let end = (own.0 + lx, own.1 + ly);
                        assert!(box_distance(b, end) < 1e-9, "a leader off its label");
                    }
                    None => {
                        plain += 1;
                        let d = box_distance(b, own);
                        for (j, &q) in pixel.iter().enumerate() {
                            let same = (q.0 - own.0).abs() <= 3.0 && (q.1 - own.1).abs() <= 3.0;
                            if j != l.point && !same {
                                assert!(box_distance(b, q) > d + 1.0, "{} is ambiguous", l.text);
                            }
                        }
                    }
                }
                for q in &pixel {
                    let marker = (q.0 - 4.0, q.1 - 4.0, q.0 + 4.0, q.1 + 4.0);
                    let apart =
                        marker.2 <= b.0 || b.2 <= marker.0 || marker.3 <= b.1 || b.3 <= marker.1;
                    assert!(apart, "{} covers a marker", l.text);
                }
            }
            for (a, ba) in boxes.iter().enumerate() {
                for bb in &boxes[a + 1..] {
                    let apart = ba.2 <= bb.0 || bb.2 <= ba.0 || ba.3 <= bb.1 || bb.3 <= ba.1;
                    assert!(apart, "two labels overlap");
                }
            }
        }
        // Both kinds occur, so both branches above were exercised.
        assert!(leaders > 0 && plain > 0, "{leaders} leaders, {plain} plain");
    }

    /// A scatter of `points` drawn to SVG, and the stacks it reports.
    fn scatter(points: &[super::Point], groups: &[String]) -> (String, Vec<Vec<String>>) {
        register_font();
        let mut svg = String::new();
        let mut stacked = Vec::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
            labelled_scatter(
                &root,
                "t",
                points,
                groups,
                ("x", "y"),
                false,
                None,
                &mut stacked,
            )
            .unwrap();
            root.present().unwrap();
        }
        (svg, stacked)
    }

    #[test]
    fn tension_traces_fill_their_panels_and_name_their_cables() {
        // Tensions in [10, 20] with limits [0, 200]: the axis spans the tensions (padded by
        // 5 %), not the limits, which drew them in a strip.
        let tensions = [10.0, 20.0, 12.0, 18.0, f64::NAN, f64::NAN, 11.0, 19.0];
        let panel = super::TracePanel {
            title: "m",
            tensions: &tensions,
            jumps: &[3],
        };
        assert_eq!(super::trace_range(&[panel], (0.0, 200.0)), (9.5, 20.5));
        // A limit just below the tensions is shown.
        let panel = super::TracePanel {
            title: "m",
            tensions: &tensions,
            jumps: &[],
        };
        let (lo, _) = super::trace_range(&[panel], (9.5, 200.0));
        assert!(lo < 9.5);
        // Jumps in red, a colour no cable has.
        assert!(!super::PALETTE.contains(&super::JUMP_RED));
        register_font();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1400, 260)).into_drawing_area();
            let panel = super::TracePanel {
                title: "m",
                tensions: &tensions,
                jumps: &[3],
            };
            let t = [0.0, 0.1, 0.2, 0.3];
            super::tension_traces(&root, "t", &t, 2, (0.0, 200.0), &[panel], 4).unwrap();
            root.present().unwrap();
        }
        for text in [
            "cable 1",
            "cable 2",
            "jump",
            "time (s)",
            "tension (force unit)",
        ] {
            assert!(svg.contains(text), "no {text:?}");
        }
    }

    #[test]
    fn points_on_top_of_one_another_are_named_and_one_family_has_no_legend() {
        let points = vec![
            ("a".to_string(), 50.0, 10.0, 0),
            ("b".to_string(), 50.0, 10.0, 0),
            ("c".to_string(), 50.0, 10.0, 0),
            ("d".to_string(), 90.0, 20.0, 0),
        ];
        let (svg, stacked) = scatter(&points, &["pnorm".to_string()]);
        // The chart's "a (+2)" hides b and c: the caption names them.
        assert!(svg.contains("a (+2)"));
        assert_eq!(stacked, vec![vec!["a", "b", "c"]]);
        assert_eq!(
            stacked_sentence(&stacked),
            " Drawn at one place: `a` with `b`, `c`."
        );
        assert_eq!(stacked_sentence(&[]), "");
        // One family: its legend entry would repeat the title, so there is none.
        assert!(
            !svg.contains(">pnorm\n</text>") && !svg.contains("pnorm"),
            "{svg}"
        );
        // Two families: the legend names both.
        let mut two = points.clone();
        two[3].3 = 1;
        let (svg, _) = scatter(&two, &["pnorm".to_string(), "closed form".to_string()]);
        assert!(svg.contains("pnorm") && svg.contains("closed form"));
    }

    #[test]
    fn a_time_axis_within_one_decade_is_labelled_at_its_decades_only() {
        assert_eq!(decade_label(100.0), "100 ns");
        assert_eq!(decade_label(1e3), "1 µs");
        assert_eq!(decade_label(200.0), "");
        assert_eq!(decade_label(0.0), "");
        // Every time between 150 and 800 ns: the axis runs from 100 ns to 1 µs, and the
        // library's ticks at 200, 300, … ns carry no label.
        let rows = vec![("a".to_string(), 150.0, 300.0), ("b".into(), 400.0, 800.0)];
        register_font();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (640, 240)).into_drawing_area();
            timing_bars(&root, "t", &rows).unwrap();
            root.present().unwrap();
        }
        let labels: Vec<&str> = svg
            .lines()
            .map(str::trim)
            .filter(|l| l.ends_with(" ns") || l.ends_with(" µs"))
            .collect();
        assert!(
            labels.contains(&"100 ns") && labels.contains(&"1 µs"),
            "{labels:?}"
        );
        assert!(
            labels.iter().all(|l| ["100 ns", "1 µs"].contains(l)),
            "{labels:?}"
        );
    }
}

//! Orthographic views of 3-D geometry, to scale: a robot as the manifest records it (anchors,
//! swivel pulleys, cables and the platform at its reference pose) from the top, the front and
//! the side, and a static workspace's boundary cells as a point cloud from the top and the
//! front, coloured by the hidden coordinate, and a hull's triangulated surface in three views.
//! Every panel of a figure has one scale: its ranges
//! span the same length on both axes and the panels are square, so a metre is as long in x as
//! in z.

use cablebench_results::RobotGeometry;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::error::Error;

type DrawResult = Result<(), Box<dyn Error>>;

/// An orthographic view: the two world axes drawn, and the hidden one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Looking down −z: x right, y up.
    Top,
    /// Looking along +y: x right, z up.
    Front,
    /// Looking along −x: y right, z up.
    Side,
}

impl View {
    /// The indices of the horizontal, vertical and hidden axes.
    fn axes(self) -> (usize, usize, usize) {
        match self {
            View::Top => (0, 1, 2),
            View::Front => (0, 2, 1),
            View::Side => (1, 2, 0),
        }
    }

    /// The view's name in titles.
    pub fn name(self) -> &'static str {
        match self {
            View::Top => "top (x–y)",
            View::Front => "front (x–z)",
            View::Side => "side (y–z)",
        }
    }

    fn project(self, p: &[f64; 3]) -> (f64, f64) {
        let (h, v, _) = self.axes();
        (p[h], p[v])
    }
}

const AXIS_NAMES: [&str; 3] = ["x (m)", "y (m)", "z (m)"];

/// The ranges of a square panel holding every `points` projected in `view`: both spans equal
/// (the larger, padded by 6 %), each centred on its points.
fn square_ranges(points: &[[f64; 3]], view: View) -> ((f64, f64), (f64, f64)) {
    let (h, v, _) = view.axes();
    let range = |k: usize| {
        points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p[k]), a.1.max(p[k]))
            })
    };
    let (hr, vr) = (range(h), range(v));
    let span = ((hr.1 - hr.0).max(vr.1 - vr.0) * 1.06).max(1e-6);
    let centred = |r: (f64, f64)| {
        let c = 0.5 * (r.0 + r.1);
        (c - span / 2.0, c + span / 2.0)
    };
    (centred(hr), centred(vr))
}

/// The points of a pulley's circle (24 segments), in the plane of its centre's offset from
/// the anchor and its axis.
fn pulley_circle(
    anchor: &[f64; 3],
    center: &[f64; 3],
    radius: f64,
    axis: &[f64; 3],
) -> Vec<[f64; 3]> {
    let offset: Vec<f64> = (0..3).map(|k| center[k] - anchor[k]).collect();
    let length = offset
        .iter()
        .map(|v| v * v)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    let u: Vec<f64> = offset.iter().map(|v| v / length).collect();
    (0..=24)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 24.0;
            let (c, s) = (t.cos(), t.sin());
            [0, 1, 2].map(|i| center[i] - radius * (c * u[i] - s * axis[i]))
        })
        .collect()
}

/// Every point a robot's drawing holds: anchors, exits, attachments, pulley circles.
fn robot_points(g: &RobotGeometry) -> Vec<[f64; 3]> {
    let mut points = vec![g.position, g.center_of_mass];
    for c in &g.cables {
        points.extend([c.anchor, c.attachment]);
        points.extend(c.exit);
        if let Some(p) = &c.pulley {
            points.extend(pulley_circle(&c.anchor, &p.center, p.radius, &p.axis));
        }
    }
    points
}

/// One view's panel: its caption, the ranges of [`square_ranges`] and the axes named.
fn view_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    view: View,
    ((h0, h1), (v0, v1)): ((f64, f64), (f64, f64)),
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let (h, v, _) = view.axes();
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 14))
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(48)
        .build_cartesian_2d(h0..h1, v0..v1)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .x_desc(AXIS_NAMES[h])
        .y_desc(AXIS_NAMES[v])
        .label_style(("sans-serif", 11))
        .draw()?;
    Ok(chart)
}

/// A robot in three views side by side: anchors (black), pulleys (blue circles), cables from
/// their exit points to the platform (grey), the platform's attachment points (red, joined in
/// cable order) and its centre of mass (green).
pub fn robot_views<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    g: &RobotGeometry,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(36);
    title_area.titled(title, ("sans-serif", 18))?;
    let points = robot_points(g);
    let panels = body.split_evenly((1, 3));
    for (area, view) in panels.iter().zip([View::Top, View::Front, View::Side]) {
        let mut chart = view_chart(area, view.name(), view, square_ranges(&points, view))?;
        let cable = RGBColor(150, 150, 150);
        for c in &g.cables {
            let from = c.exit.unwrap_or(c.anchor);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![view.project(&from), view.project(&c.attachment)],
                cable.stroke_width(1),
            )))?;
            if let Some(p) = &c.pulley {
                let circle = pulley_circle(&c.anchor, &p.center, p.radius, &p.axis);
                chart.draw_series(std::iter::once(PathElement::new(
                    circle.iter().map(|q| view.project(q)).collect::<Vec<_>>(),
                    RGBColor(0, 114, 178).stroke_width(2),
                )))?;
            }
        }
        let mut outline: Vec<(f64, f64)> = g
            .cables
            .iter()
            .map(|c| view.project(&c.attachment))
            .collect();
        outline.extend(outline.first().copied());
        chart.draw_series(std::iter::once(PathElement::new(
            outline,
            RGBColor(213, 94, 0).stroke_width(1),
        )))?;
        chart.draw_series(g.cables.iter().map(|c| {
            Circle::new(
                view.project(&c.attachment),
                3,
                RGBColor(213, 94, 0).filled(),
            )
        }))?;
        chart.draw_series(
            g.cables
                .iter()
                .map(|c| Circle::new(view.project(&c.anchor), 3, BLACK.filled())),
        )?;
        chart.draw_series(std::iter::once(Cross::new(
            view.project(&g.center_of_mass),
            5,
            RGBColor(0, 158, 115).stroke_width(2),
        )))?;
    }
    Ok(())
}

/// A point cloud from the top and the front, each point coloured by its hidden coordinate
/// (blue low or near, yellow high or far), with the ranges of `frame` (the grid's box).
pub fn cloud_views<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    points: &[[f64; 3]],
    frame: &[[f64; 3]],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(36);
    title_area.titled(title, ("sans-serif", 18))?;
    let panels = body.split_evenly((1, 2));
    for (area, view) in panels.iter().zip([View::Top, View::Front]) {
        let (_, _, hidden) = view.axes();
        let caption = format!("{}, colour: {}", view.name(), &AXIS_NAMES[hidden][..1]);
        let mut chart = view_chart(area, &caption, view, square_ranges(frame, view))?;
        let (lo, hi) = frame
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p[hidden]), a.1.max(p[hidden]))
            });
        let colour = |d: f64| {
            let t = if hi > lo { (d - lo) / (hi - lo) } else { 0.5 };
            viridis(t.clamp(0.0, 1.0))
        };
        // Far points first, so the near ones are drawn over them.
        let mut sorted: Vec<&[f64; 3]> = points.iter().collect();
        if view == View::Front {
            sorted.sort_by(|a, b| b[hidden].total_cmp(&a[hidden]));
        } else {
            sorted.sort_by(|a, b| a[hidden].total_cmp(&b[hidden]));
        }
        chart.draw_series(
            sorted
                .into_iter()
                .map(|p| Circle::new(view.project(p), 2, colour(p[hidden]).filled())),
        )?;
    }
    Ok(())
}

/// A closed triangulated surface (a workspace hull) in three views, each triangle filled with
/// the colour of its mean hidden coordinate (blue low or far, yellow high or near) and drawn
/// far to near, within the ranges of `frame` (the box it is clipped to) drawn as a grey outline.
pub fn surface_views<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    frame: &[[f64; 3]],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(36);
    title_area.titled(title, ("sans-serif", 18))?;
    let panels = body.split_evenly((1, 3));
    for (area, view) in panels.iter().zip([View::Top, View::Front, View::Side]) {
        let (_, _, hidden) = view.axes();
        let caption = format!("{}, colour: {}", view.name(), &AXIS_NAMES[hidden][..1]);
        let mut chart = view_chart(area, &caption, view, square_ranges(frame, view))?;
        let (lo, hi) = frame
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
                (a.0.min(p[hidden]), a.1.max(p[hidden]))
            });
        let depth =
            |t: &[u32; 3]| t.iter().map(|&i| vertices[i as usize][hidden]).sum::<f64>() / 3.0;
        let mut sorted: Vec<(f64, &[u32; 3])> = triangles.iter().map(|t| (depth(t), t)).collect();
        // Far first: looking along +y the far side is high y; from the top and the side the
        // far side is low z and low x.
        if view == View::Front {
            sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
        } else {
            sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        let colour = |d: f64| {
            let t = if hi > lo { (d - lo) / (hi - lo) } else { 0.5 };
            viridis(t.clamp(0.0, 1.0))
        };
        chart.draw_series(sorted.iter().map(|(d, t)| {
            Polygon::new(
                t.iter()
                    .map(|&i| view.project(&vertices[i as usize]))
                    .collect::<Vec<_>>(),
                colour(*d).filled(),
            )
        }))?;
        chart.draw_series(sorted.iter().map(|(_, t)| {
            let mut ring: Vec<(f64, f64)> = t
                .iter()
                .map(|&i| view.project(&vertices[i as usize]))
                .collect();
            ring.push(ring[0]);
            PathElement::new(ring, RGBColor(40, 40, 40).mix(0.12).stroke_width(1))
        }))?;
        let (h, v, _) = view.axes();
        let (hr, vr) = frame.iter().fold(
            (
                (f64::INFINITY, f64::NEG_INFINITY),
                (f64::INFINITY, f64::NEG_INFINITY),
            ),
            |(a, b), p| {
                (
                    (a.0.min(p[h]), a.1.max(p[h])),
                    (b.0.min(p[v]), b.1.max(p[v])),
                )
            },
        );
        chart.draw_series(std::iter::once(PathElement::new(
            vec![
                (hr.0, vr.0),
                (hr.1, vr.0),
                (hr.1, vr.1),
                (hr.0, vr.1),
                (hr.0, vr.0),
            ],
            RGBColor(120, 120, 120).stroke_width(1),
        )))?;
    }
    Ok(())
}

/// Viridis at `t ∈ [0, 1]`, interpolated linearly between five of its colours.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_ranges_have_equal_spans_and_hold_every_point() {
        let points = [[0.0, -1.0, 2.0], [10.0, 1.0, 3.0]];
        for view in [View::Top, View::Front, View::Side] {
            let ((h0, h1), (v0, v1)) = square_ranges(&points, view);
            assert!(((h1 - h0) - (v1 - v0)).abs() < 1e-12, "{view:?}");
            for p in &points {
                let (h, v) = view.project(p);
                assert!(h0 <= h && h <= h1 && v0 <= v && v <= v1, "{view:?} {p:?}");
            }
        }
    }

    /// Every point of a pulley circle is one radius from the centre, in the plane of the axis
    /// and the centre's offset, and the circle passes through the anchor (θ = 0).
    #[test]
    fn a_pulley_circle_lies_in_its_plane_and_passes_through_the_anchor() {
        let anchor = [1.0, 2.0, 3.0];
        let axis = [0.0, 0.0, 1.0];
        let center = [1.0 + 0.06, 2.0 + 0.08, 3.0];
        let circle = pulley_circle(&anchor, &center, 0.1, &axis);
        let distance =
            |p: &[f64; 3], q: &[f64; 3]| (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
        assert!(distance(&circle[0], &anchor) < 1e-12);
        let normal = [-0.8, 0.6, 0.0];
        for p in &circle {
            assert!((distance(p, &center) - 0.1).abs() < 1e-12);
            let off: f64 = (0..3).map(|k| (p[k] - center[k]) * normal[k]).sum();
            assert!(off.abs() < 1e-12);
        }
    }
}

//! The Monte Carlo's plots: the apogees' histogram, and every branch's landing points with
//! their mean, their 1σ and 95 % ellipses and the pad, at equal scales.

use hydrostage::studies::{Dispersion, Ellipse, Stats};

use super::chart::{tick, Chart, Marker, Series, Shape};
use super::style;

/// The measured apogee the histogram marks: its value and spread, m, and its percentile
/// among the flights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredApogee {
    /// m.
    pub apogee_m: f64,
    /// m (0: none given).
    pub spread_m: f64,
    /// The percentile of the flights' apogees it sits at.
    pub percentile: f64,
}

/// Points around the ellipse of `e` about `(cx, cy)`, closed.
fn ellipse_points(cx: f64, cy: f64, e: &Ellipse) -> Vec<(f64, f64)> {
    // Equal axes have no orientation: any bearing draws the same circle.
    let bearing = if e.orientation_deg.is_finite() {
        e.orientation_deg.to_radians()
    } else {
        0.0
    };
    // The major axis along the bearing (east = sin, north = cos), the minor across it.
    let (major, minor) = (
        (bearing.sin(), bearing.cos()),
        (bearing.cos(), -bearing.sin()),
    );
    let mut points: Vec<(f64, f64)> = (0..120)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 120.0;
            let (a, b) = (e.semi_major_m * t.cos(), e.semi_minor_m * t.sin());
            (
                cx + a * major.0 + b * minor.0,
                cy + a * major.1 + b * minor.1,
            )
        })
        .collect();
    // Closed on its first point exactly.
    points.extend(points.first().copied());
    points
}

/// `c` halfway to white.
fn light(c: plotters::style::RGBColor) -> plotters::style::RGBColor {
    let half = |v: u8| ((u16::from(v) + 255) / 2) as u8;
    plotters::style::RGBColor(half(c.0), half(c.1), half(c.2))
}

/// The landing points of every branch in its colour, its mean, its 1σ and 95 % ellipses,
/// and the pad.
pub fn landing_chart(points: &[Vec<(f64, f64)>], dispersion: &[Dispersion]) -> Chart {
    let mut series = Vec::new();
    for (i, d) in dispersion.iter().enumerate() {
        let colour = style::colour(i);
        let kept = points.get(i).map_or(&[][..], Vec::as_slice);
        series.push(Series {
            name: format!("{}: {} landed", d.branch, d.landed),
            colour: light(colour),
            points: Vec::new(),
            markers: kept
                .iter()
                .map(|&(x, y)| Marker {
                    x,
                    y,
                    shape: Shape::Dot,
                })
                .collect(),
        });
        if d.landed == 0 {
            continue;
        }
        let spread = d.ellipse_95.semi_major_m;
        for (e, c) in [(&d.ellipse_95, colour), (&d.ellipse_1sigma, colour)] {
            if spread.is_finite() && spread > 0.0 {
                series.push(Series {
                    name: String::new(),
                    colour: c,
                    points: ellipse_points(d.mean_x_m, d.mean_y_m, e),
                    markers: Vec::new(),
                });
            }
        }
        series.push(Series {
            name: String::new(),
            colour,
            points: Vec::new(),
            markers: vec![Marker {
                x: d.mean_x_m,
                y: d.mean_y_m,
                shape: Shape::Diamond,
            }],
        });
    }
    series.push(Series {
        name: String::new(),
        colour: style::INK,
        points: Vec::new(),
        markers: vec![Marker {
            x: 0.0,
            y: 0.0,
            shape: Shape::Triangle,
        }],
    });
    let mut chart = Chart::new("east of the pad (m)", "north of the pad (m)", series);
    chart.marker_legend = vec![
        ("mean".into(), Shape::Diamond),
        ("pad".into(), Shape::Triangle),
    ];
    chart.scatter_under_lines = true;
    chart
}

/// The ranges that hold every point, mean, ellipse and the pad of `chart`, padded by 5 %.
pub fn landing_extent(chart: &Chart) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let all = || {
        chart.series.iter().flat_map(|s| {
            s.points
                .iter()
                .copied()
                .chain(s.markers.iter().map(|m| (m.x, m.y)))
        })
    };
    let x = style::extent(all().map(|p| p.0)).unwrap_or((0.0, 0.0));
    let y = style::extent(all().map(|p| p.1)).unwrap_or((0.0, 0.0));
    (style::padded(x, 0.05), style::padded(y, 0.05))
}

/// The histogram of the apogees, with the median, the 5th and 95th percentiles and the
/// measured value.
pub fn histogram(
    apogees: &[f64],
    apogee: &Stats,
    bins: usize,
    measured: Option<MeasuredApogee>,
    x_label: &str,
) -> Chart {
    let mut lo_hi = style::extent(apogees.iter().copied()).unwrap_or((0.0, 1.0));
    if let Some(m) = measured {
        lo_hi = (
            lo_hi.0.min(m.apogee_m - m.spread_m),
            lo_hi.1.max(m.apogee_m + m.spread_m),
        );
    }
    let range = style::padded(lo_hi, 0.02);
    let width = (range.end - range.start) / bins as f64;
    let mut counts = vec![0u64; bins];
    for &a in apogees {
        let k = (((a - range.start) / width).floor() as usize).min(bins - 1);
        counts[k] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let mut steps = vec![(range.start, 0.0)];
    for (k, &c) in counts.iter().enumerate() {
        let x0 = range.start + k as f64 * width;
        steps.push((x0, c as f64));
        steps.push((x0 + width, c as f64));
    }
    steps.push((range.end, 0.0));
    let vline = |x: f64| vec![(x, 0.0), (x, top * 1.04)];
    let mut series = vec![
        Series {
            name: format!("{} flights", apogees.len()),
            colour: style::colour(0),
            points: steps,
            markers: Vec::new(),
        },
        Series {
            name: format!("median {} m", tick(apogee.p50)),
            colour: style::colour(1),
            points: vline(apogee.p50),
            markers: Vec::new(),
        },
        Series {
            name: format!(
                "5th, 95th percentiles {} m, {} m",
                tick(apogee.p5),
                tick(apogee.p95)
            ),
            colour: style::colour(7),
            points: vline(apogee.p5),
            markers: Vec::new(),
        },
        Series {
            name: String::new(),
            colour: style::colour(7),
            points: vline(apogee.p95),
            markers: Vec::new(),
        },
    ];
    if let Some(m) = measured {
        series.push(Series {
            name: format!("measured {} m (percentile {:.1})", m.apogee_m, m.percentile),
            colour: style::colour(3),
            points: vline(m.apogee_m),
            markers: Vec::new(),
        });
        if m.spread_m > 0.0 {
            for (k, x) in [m.apogee_m - m.spread_m, m.apogee_m + m.spread_m]
                .into_iter()
                .enumerate()
            {
                series.push(Series {
                    name: if k == 0 {
                        format!("measured ± {} m", m.spread_m)
                    } else {
                        String::new()
                    },
                    colour: plotters::style::RGBColor(240, 160, 160),
                    points: vline(x),
                    markers: Vec::new(),
                });
            }
        }
    }
    let mut chart = Chart::new(x_label, "flights per bar", series);
    chart.x_range = Some(range);
    chart.y_range = Some(0.0..top * 1.45);
    chart.legend = Some(plotters::chart::SeriesLabelPosition::UpperLeft);
    chart
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::plot::chart::ChartRow;
    use hydrostage::studies::{Landing, RunningDispersion};

    /// Two branches' landings: a tilted cloud down range and a smaller one near the pad.
    pub(crate) fn clouds() -> (Vec<Vec<(f64, f64)>>, Vec<Dispersion>) {
        let mut points = vec![Vec::new(), Vec::new()];
        let mut s = 1u64;
        let mut u = || {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..400 {
            let (a, b) = (u() + u() + u(), u() + u() + u());
            points[0].push((40.0 + 8.0 * a + 2.0 * b, 10.0 + 4.0 * a + 2.0 * b));
            points[1].push((5.0 + 3.0 * b, -2.0 + a));
        }
        let dispersion = points
            .iter()
            .zip(["main", "spent-stage-1"])
            .map(|(p, name)| {
                let mut d = RunningDispersion::new(name);
                for &(x_m, y_m) in p {
                    d.record(Landing::At { x_m, y_m });
                }
                d.summary()
            })
            .collect();
        (points, dispersion)
    }

    #[test]
    fn the_landing_panel_holds_every_ellipse_at_equal_scales() {
        let (points, dispersion) = clouds();
        let mut chart = landing_chart(&points, &dispersion);
        let panel = (800, 640);
        let (x, y) = landing_extent(&chart);
        chart.x_range = Some(x);
        chart.y_range = Some(y);
        chart.equal_scale = true;
        let (xr, yr) = chart.ranges(panel);
        let (w, h) = chart.plot_area(panel);
        // Metres per pixel equal on both axes (to rounding).
        let ratio = ((xr.end - xr.start) / f64::from(w)) / ((yr.end - yr.start) / f64::from(h));
        assert!((ratio - 1.0).abs() < 1e-12, "{ratio}");
        // Every drawn point, both ellipses of both branches and the pad are inside.
        let inside = |&(px, py): &(f64, f64)| xr.contains(&px) && yr.contains(&py);
        for s in &chart.series {
            assert!(s.points.iter().all(inside), "{}", s.name);
            assert!(s.markers.iter().map(|m| (m.x, m.y)).all(|p| inside(&p)));
        }
        // The ellipses: two per branch (95 % and 1σ), each a closed curve whose farthest
        // point from the mean is the semi-major axis (to the 3° steps of the curve).
        let curves: Vec<&Series> = chart
            .series
            .iter()
            .filter(|s| !s.points.is_empty())
            .collect();
        assert_eq!(curves.len(), 4);
        let d = &dispersion[0];
        let far = curves[0]
            .points
            .iter()
            .map(|&(px, py)| (px - d.mean_x_m).hypot(py - d.mean_y_m))
            .fold(0.0, f64::max);
        assert!(
            (far / d.ellipse_95.semi_major_m - 1.0).abs() < 1e-9,
            "{far} vs {d:?}"
        );
        assert_eq!(curves[0].points.first(), curves[0].points.last());
        let figure = ChartRow {
            title: "landings".into(),
            notes: Vec::new(),
            charts: vec![(chart, 800)],
            size: (800, 700),
        };
        let png = crate::plot::render(&figure, crate::plot::Format::Png).unwrap();
        assert!(png.len() > 1000);
    }
}

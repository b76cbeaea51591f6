//! The time plots under the map: the speed with its forward and reverse limits
//! (`<g id="speed-plot">`), and the steering angle (car) or the two wheel speeds (differential
//! drive) with their limits (`<g id="command-plot">`); limit lines are `class="limit"`.

use std::fmt::Write as _;

use super::layout::Layout;
use super::svg::{CHAR_EM, esc, fmt_tick, ticks};
use super::{Scene, TimePoint, colour};

/// One line of a plot.
struct Series<'a> {
    label: &'a str,
    colour: &'a str,
    /// The line's look: extra attributes (width, dashes, opacity).
    style: &'a str,
    points: Vec<(f64, f64)>,
}

/// A plain line.
const SOLID: &str = "stroke-width=\"1.8\"";
/// The left wheel: wide and pale, under the right one.
const WIDE_PALE: &str = "stroke-width=\"5\" stroke-opacity=\"0.45\"";
/// The right wheel: thin and dashed, over the left one, so both show where they coincide.
const THIN_DASHED: &str = "stroke-width=\"1.8\" stroke-dasharray=\"7,4\"";

/// Where a plot goes and what it shows: its title row at `(x0, y0)`, `w` wide, axes `h`
/// high, time from 0 to `t_max` seconds.
struct Frame<'a> {
    id: &'a str,
    title: &'a str,
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    t_max: f64,
}

/// The plot's axes box and value range, and the mappings to pixels.
struct Axes {
    ax0: f64,
    ax1: f64,
    ay0: f64,
    ay1: f64,
    lo: f64,
    hi: f64,
    t_max: f64,
}

impl Axes {
    /// The axes of `frame`, with a value range holding every finite point, every limit and
    /// zero, padded by 8 %.
    fn new(frame: &Frame<'_>, series: &[Series<'_>], limits: &[(f64, String)]) -> Axes {
        let (pl, pr) = (62.0, 10.0);
        let mut lo = 0.0f64;
        let mut hi = 0.0f64;
        for s in series {
            for &(_, v) in &s.points {
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        for (l, _) in limits {
            lo = lo.min(*l);
            hi = hi.max(*l);
        }
        let pad = 0.08 * (hi - lo).max(1e-6);
        Axes {
            ax0: frame.x0 + pl,
            ax1: frame.x0 + frame.w - pr,
            ay0: frame.y0 + 22.0,
            ay1: frame.y0 + 22.0 + frame.h,
            lo: lo - pad,
            hi: hi + pad,
            t_max: frame.t_max.max(1e-6),
        }
    }

    fn x(&self, t: f64) -> f64 {
        self.ax0 + t / self.t_max * (self.ax1 - self.ax0)
    }

    fn y(&self, v: f64) -> f64 {
        self.ay1 - (v - self.lo) / (self.hi - self.lo) * (self.ay1 - self.ay0)
    }
}

/// One plot: the title, the axes with their ticks, the limit lines, the zero line and the
/// series with their legend, as `<g id="{frame.id}">`.
fn plot(o: &mut String, frame: &Frame<'_>, series: &[Series<'_>], limits: &[(f64, String)]) {
    let a = Axes::new(frame, series, limits);
    let (x0, y0) = (frame.x0, frame.y0);
    let (ax0, ax1, ay0, ay1) = (a.ax0, a.ax1, a.ay0, a.ay1);
    let _ = writeln!(
        o,
        "<g id=\"{}\"><text x=\"{x0:.1}\" y=\"{:.1}\" font-weight=\"bold\">{}</text>\
<rect x=\"{ax0:.1}\" y=\"{ay0:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#888\"/>",
        frame.id,
        y0 + 14.0,
        esc(frame.title),
        ax1 - ax0,
        ay1 - ay0
    );
    axis_ticks(o, &a);
    limit_lines(o, &a, limits);
    if a.lo < 0.0 && a.hi > 0.0 {
        let y = a.y(0.0);
        let _ = writeln!(
            o,
            "<line x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"#999\"/>"
        );
    }
    series_lines(o, frame, &a, series);
    let _ = writeln!(o, "</g>");
}

/// The value grid lines and ticks, the time ticks, and the time axis label.
fn axis_ticks(o: &mut String, a: &Axes) {
    let (ax0, ax1, ay1) = (a.ax0, a.ax1, a.ay1);
    for t in ticks(a.lo, a.hi, 5) {
        let y = a.y(t);
        let _ = writeln!(
            o,
            "<line x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"#e4e4e4\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"11\">{}</text>",
            ax0 - 4.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    for t in ticks(0.0, a.t_max, 8) {
        let x = a.x(t);
        let _ = writeln!(
            o,
            "<line x1=\"{x:.1}\" y1=\"{ay1:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#888\"/>\
<text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"11\">{}</text>",
            ay1 + 4.0,
            ay1 + 16.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(
        o,
        "<text x=\"{ax1:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"11\">time t_s</text>",
        ay1 + 31.0
    );
}

/// The dashed limit lines with their labels.
fn limit_lines(o: &mut String, a: &Axes, limits: &[(f64, String)]) {
    let (ax0, ax1) = (a.ax0, a.ax1);
    for (l, label) in limits {
        let y = a.y(*l);
        let _ = writeln!(
            o,
            "<line class=\"limit\" data-value=\"{l}\" x1=\"{ax0:.1}\" y1=\"{y:.1}\" x2=\"{ax1:.1}\" y2=\"{y:.1}\" stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"6,4\"/>\
<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"{}\">{}</text>",
            colour::LIMIT,
            ax0 + 4.0,
            if *l >= 0.0 { y - 3.0 } else { y + 12.0 },
            colour::LIMIT,
            esc(label)
        );
    }
}

/// The series, first first (a later one is drawn over an earlier one), each with its legend
/// entry (right to left along the title row, last first).
fn series_lines(o: &mut String, frame: &Frame<'_>, a: &Axes, series: &[Series<'_>]) {
    for s in series {
        let _ = write!(
            o,
            "<polyline class=\"series\" data-label=\"{}\" fill=\"none\" stroke=\"{}\" {} points=\"",
            esc(s.label),
            s.colour,
            s.style
        );
        for &(t, v) in &s.points {
            if v.is_finite() && t.is_finite() {
                let _ = write!(o, "{:.1},{:.1} ", a.x(t), a.y(v));
            }
        }
        let _ = writeln!(o, "\"/>");
    }
    let y0 = frame.y0;
    let mut legend_x = frame.x0 + frame.w - 10.0 - 10.0;
    for s in series.iter().rev() {
        let lw = 22.0 + 12.0 * CHAR_EM * s.label.chars().count() as f64;
        legend_x -= lw + 16.0;
        let _ = writeln!(
            o,
            "<line x1=\"{legend_x:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" {}/>\
<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\">{}</text>",
            y0 + 10.0,
            legend_x + 22.0,
            y0 + 10.0,
            s.colour,
            s.style,
            legend_x + 26.0,
            y0 + 14.0,
            esc(s.label)
        );
    }
}

/// A limit `d` and its negative, labelled with `name`.
fn symmetric_limits(name: &str, d: Option<f64>) -> Vec<(f64, String)> {
    d.map_or_else(Vec::new, |d| {
        vec![
            (d, format!("{name} {}", fmt_tick(d))),
            (-d, format!("-{name} {}", fmt_tick(d))),
        ]
    })
}

/// The points `(t_s, f(sample))` of the samples where `f` has a value.
fn points_of(tr: &[TimePoint], f: impl Fn(&TimePoint) -> Option<f64>) -> Vec<(f64, f64)> {
    tr.iter().filter_map(|p| Some((p.t_s, f(p)?))).collect()
}

/// The speed plot and, when the trajectory has commands, the command plot.
pub(super) fn plots(o: &mut String, scene: &Scene, layout: &Layout) {
    let tr = &scene.trajectory;
    let lim = &scene.limits;
    let mut frame = Frame {
        id: "speed-plot",
        title: "speed v_mps",
        x0: layout.margin,
        y0: layout.plots_top,
        w: layout.width - 2.0 * layout.margin,
        h: layout.plot_h,
        t_max: tr.iter().map(|p| p.t_s).fold(0.0, f64::max),
    };
    let mut speed_limits = Vec::new();
    if let Some(v) = lim.max_speed_mps {
        speed_limits.push((v, format!("max_speed_mps {}", fmt_tick(v))));
    }
    if let Some(v) = lim.max_reverse_speed_mps.filter(|v| *v > 0.0) {
        speed_limits.push((-v, format!("-max_reverse_speed_mps {}", fmt_tick(v))));
    }
    let speed = Series {
        label: "v_mps",
        colour: colour::FORWARD,
        style: SOLID,
        points: tr.iter().map(|p| (p.t_s, p.v_mps)).collect(),
    };
    plot(o, &frame, &[speed], &speed_limits);
    frame.id = "command-plot";
    frame.y0 = layout.plots_top + layout.plot_h + 62.0;
    if tr.iter().any(|p| p.steer_rad.is_some()) {
        frame.title = "steering angle steer_rad";
        let steer = Series {
            label: "steer_rad",
            colour: colour::ROTATE,
            style: SOLID,
            points: points_of(tr, |p| p.steer_rad),
        };
        let limits = symmetric_limits("max_steer_rad", lim.max_steer_rad);
        plot(o, &frame, &[steer], &limits);
    } else if tr.iter().any(|p| p.wheel_left_radps.is_some()) {
        frame.title = "wheel speeds (rad/s)";
        let wheels = [
            Series {
                label: "wheel_left_radps",
                colour: colour::START,
                style: WIDE_PALE,
                points: points_of(tr, |p| p.wheel_left_radps),
            },
            Series {
                label: "wheel_right_radps",
                colour: colour::REVERSE,
                style: THIN_DASHED,
                points: points_of(tr, |p| p.wheel_right_radps),
            },
        ];
        let limits = symmetric_limits("max_wheel_speed_radps", lim.max_wheel_speed_radps);
        plot(o, &frame, &wheels, &limits);
    }
}

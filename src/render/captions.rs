//! The text around the map: the document head with the title, the notes and the line that
//! names the first violation (or the check's verdict), and the legend of what is drawn.

use std::fmt::Write as _;

use super::layout::{Layout, LineStyle};
use super::svg::{CHAR_EM, esc};
use super::{Raster, Scene, colour, cusp_indices};
use crate::path::Motion;

/// Opens the SVG document: size, font, white background, the title, the notes and the check
/// line.
pub(super) fn header(o: &mut String, layout: &Layout) {
    let (width, height, margin) = (layout.width, layout.height, layout.margin);
    let _ = writeln!(
        o,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" \
font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"13\">"
    );
    let _ = writeln!(o, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    for l in &layout.header {
        let (class, attrs) = match l.style {
            LineStyle::Title => (
                "title",
                " font-size=\"16\" font-weight=\"bold\"".to_string(),
            ),
            LineStyle::Note => ("note", " fill=\"#333\"".to_string()),
            LineStyle::Violation => (
                "check",
                format!(" fill=\"{}\" font-weight=\"bold\"", colour::VIOLATION),
            ),
            LineStyle::Verdict => ("check", format!(" fill=\"{}\"", colour::START)),
        };
        let _ = writeln!(
            o,
            "<text class=\"{class}\" x=\"{margin}\" y=\"{:.0}\"{attrs}>{}</text>",
            l.y,
            esc(&l.text)
        );
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Swatch {
    /// A line of a colour, with extra attributes (a dash pattern).
    Line(&'static str, &'static str),
    /// A ring of a colour.
    Ring(&'static str),
    /// A filled box of a colour.
    Box(&'static str),
}

/// One legend entry: a label and its swatch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Entry {
    /// The label.
    pub(super) label: &'static str,
    /// How it is drawn.
    pub(super) swatch: Swatch,
}

impl Entry {
    /// The room the entry takes in its row, pixels (swatch, label, gap).
    pub(super) fn width_px(&self) -> f64 {
        34.0 + 13.0 * CHAR_EM * self.label.chars().count() as f64
    }
}

/// The legend entries of what the picture draws: each motion present in the path, start,
/// goal, cusp footprints, the first violation, and the occupied and unknown cells that the
/// shown part of the map (`cells`) or its polygon obstacles hold.
pub(super) fn legend_entries(scene: &Scene, cells: Option<&Raster>) -> Vec<Entry> {
    let path = &scene.path;
    // a run is drawn for the motion of every sample but the last
    let drawn = |m: Motion| path.len() > 1 && path[..path.len() - 1].iter().any(|s| s.motion == m);
    let (occupied, unknown) = cells.map_or((0, 0), |c| {
        let (_, o, u) = c.counts();
        (o, u)
    });
    let mut out = Vec::new();
    let mut add = |on: bool, label: &'static str, swatch: Swatch| {
        if on {
            out.push(Entry { label, swatch });
        }
    };
    add(
        drawn(Motion::Forward),
        "forward",
        Swatch::Line(colour::FORWARD, ""),
    );
    add(
        drawn(Motion::Reverse),
        "reverse",
        Swatch::Line(colour::REVERSE, " stroke-dasharray=\"8,4\""),
    );
    add(
        drawn(Motion::Rotate),
        "rotate in place",
        Swatch::Ring(colour::ROTATE),
    );
    add(
        scene.start.is_some(),
        "start",
        Swatch::Line(colour::START, ""),
    );
    add(scene.goal.is_some(), "goal", Swatch::Line(colour::GOAL, ""));
    add(
        scene.footprint.is_some() && !cusp_indices(path).is_empty(),
        "cusp footprint",
        Swatch::Line("black", " stroke-dasharray=\"5,3\""),
    );
    add(
        matches!(scene.first_violation(), Some((_, Some(_)))),
        "first violation",
        Swatch::Box(colour::VIOLATION),
    );
    add(
        occupied > 0 || !scene.obstacles_m.is_empty(),
        "occupied",
        Swatch::Box(colour::OCCUPIED),
    );
    add(unknown > 0, "unknown", Swatch::Box(colour::UNKNOWN));
    out
}

/// The legend rows under the map: `<g class="legend" data-label="...">` per entry.
pub(super) fn legend(o: &mut String, layout: &Layout) {
    for p in &layout.legend {
        let (lx, y) = (p.x, p.y);
        let svg = match p.entry.swatch {
            Swatch::Line(c, dash) => format!(
                "<line x1=\"{lx:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{c}\" stroke-width=\"3\"{dash}/>",
                lx + 20.0
            ),
            Swatch::Ring(c) => format!(
                "<circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"6\" fill=\"none\" stroke=\"{c}\" stroke-width=\"3\"/>",
                lx + 10.0
            ),
            Swatch::Box(c) => format!(
                "<rect x=\"{lx:.1}\" y=\"{:.1}\" width=\"20\" height=\"12\" fill=\"{c}\" stroke=\"#888\"/>",
                y - 6.0
            ),
        };
        let _ = writeln!(
            o,
            "<g class=\"legend\" data-label=\"{0}\">{svg}<text x=\"{1:.1}\" y=\"{2:.1}\">{0}</text></g>",
            esc(p.entry.label),
            lx + 26.0,
            y + 4.0,
        );
    }
}

/// The check line: the first violation (`true`), else the check's verdict (`false`); `None`
/// without a check report.
pub(super) fn check_text(scene: &Scene) -> Option<(String, bool)> {
    if let Some((v, _)) = scene.first_violation() {
        let text = format!(
            "first violation: {}{}{}",
            v.kind,
            v.s_m
                .map(|s| format!(" at s = {s:.2} m"))
                .unwrap_or_default(),
            v.message
                .as_deref()
                .map(|m| format!(": {m}"))
                .unwrap_or_default()
        );
        return Some((text, true));
    }
    let c = scene.check.as_ref()?;
    let verdict = if c.feasible == Some(false) {
        "infeasible"
    } else {
        "feasible"
    };
    Some((format!("check: {verdict}"), false))
}

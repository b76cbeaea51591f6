//! The text around the map: the document head with the title and notes, the legend row, and
//! the line that names the first violation (or the check's verdict).

use std::fmt::Write as _;

use super::layout::Layout;
use super::svg::esc;
use super::{Scene, colour};

/// Opens the SVG document: size, font, white background, the title and the notes.
pub(super) fn header(o: &mut String, scene: &Scene, layout: &Layout) {
    let (width, height, margin) = (layout.width, layout.height, layout.margin);
    let _ = writeln!(
        o,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" \
font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"13\">"
    );
    let _ = writeln!(
        o,
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{margin}\" y=\"22\" font-size=\"16\" font-weight=\"bold\">{}</text>",
        esc(&scene.title)
    );
    for (i, n) in layout.notes.iter().enumerate() {
        let _ = writeln!(
            o,
            "<text x=\"{margin}\" y=\"{:.0}\" fill=\"#333\">{}</text>",
            42.0 + 18.0 * i as f64,
            esc(n)
        );
    }
}

/// How a legend entry is drawn.
enum Swatch {
    /// A line of a colour, with extra attributes (a dash pattern).
    Line(&'static str, &'static str),
    /// A ring of a colour.
    Ring(&'static str),
    /// A filled box of a colour.
    Box(&'static str),
}

/// The legend entries, in order.
const ENTRIES: [(&str, Swatch); 8] = [
    ("forward", Swatch::Line(colour::FORWARD, "")),
    (
        "reverse",
        Swatch::Line(colour::REVERSE, " stroke-dasharray=\"8,4\""),
    ),
    ("rotate in place", Swatch::Ring(colour::ROTATE)),
    ("start", Swatch::Line(colour::START, "")),
    ("goal", Swatch::Line(colour::GOAL, "")),
    (
        "cusp footprint",
        Swatch::Line("black", " stroke-dasharray=\"5,3\""),
    ),
    ("occupied", Swatch::Box(colour::OCCUPIED)),
    ("unknown", Swatch::Box(colour::UNKNOWN)),
];

/// The legend row under the map (the path entries only when there is a path or a start).
pub(super) fn legend(o: &mut String, scene: &Scene, layout: &Layout) {
    let y = layout.legend_y;
    let mut lx = layout.margin;
    for (label, swatch) in &ENTRIES {
        let path_item = !matches!(*label, "occupied" | "unknown");
        if path_item && scene.path.is_empty() && scene.start.is_none() {
            continue;
        }
        let svg = match swatch {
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
            "<g class=\"legend\">{svg}<text x=\"{:.1}\" y=\"{:.1}\">{}</text></g>",
            lx + 26.0,
            y + 4.0,
            esc(label)
        );
        lx += 34.0 + 7.5 * label.chars().count() as f64;
    }
}

/// The line above the map naming the first violation, else the check's verdict (nothing
/// without a check report).
pub(super) fn check_line(o: &mut String, scene: &Scene, layout: &Layout) {
    let (margin, y) = (layout.margin, layout.view.top - 6.0);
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
        let _ = writeln!(
            o,
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\" font-weight=\"bold\">{}</text>",
            margin,
            y,
            colour::VIOLATION,
            esc(&text)
        );
    } else if let Some(c) = &scene.check {
        let _ = writeln!(
            o,
            "<text x=\"{margin:.1}\" y=\"{y:.1}\" fill=\"{}\">check: {}</text>",
            colour::START,
            if c.feasible == Some(false) {
                "infeasible"
            } else {
                "feasible"
            }
        );
    }
}

//! SVG writing primitives: text escaping and wrapping, the world-to-pixel [`View`], round
//! tick values, and the footprint and heading-arrow shapes.

use std::fmt::Write as _;

use super::Shape;
use crate::geom::Pose2;

/// Text made safe inside an SVG element or attribute: markup characters are escaped, control
/// characters become spaces, and the two other characters XML 1.0 forbids (U+FFFE, U+FFFF)
/// become U+FFFD, so any name read from a file gives a document that parses.
pub(super) fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c if (c as u32) < 0x20 && c != '\t' => o.push(' '),
            '\u{FFFE}' | '\u{FFFF}' => o.push('\u{FFFD}'),
            c => o.push(c),
        }
    }
    o
}

/// Width of one character of text, as a fraction of the font size: a generous average for
/// DejaVu Sans (regular 0.58, bold 0.66), so that a line measured with it fits.
pub(super) const CHAR_EM: f64 = 0.58;
/// [`CHAR_EM`] for bold text.
pub(super) const CHAR_EM_BOLD: f64 = 0.66;

/// How many characters of a font fit in `width_px` (at least 10).
pub(super) fn chars_in(width_px: f64, font_px: f64, em: f64) -> usize {
    ((width_px / (font_px * em)).floor() as usize).max(10)
}

/// Splits `text` into lines of at most `width` characters (at least 10) at spaces; a longer
/// word is cut.
pub(super) fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(10);
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        while word.len() > width {
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            lines.push(word.drain(..width).collect());
        }
        let n = line.chars().count();
        if !line.is_empty() && n + 1 + word.len() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.extend(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// World -> pixel mapping of the map panel.
#[derive(Clone, Copy)]
pub(super) struct View {
    pub(super) min_x: f64,
    pub(super) max_y: f64,
    pub(super) scale: f64,
    pub(super) left: f64,
    pub(super) top: f64,
}

impl View {
    pub(super) fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.left + (x - self.min_x) * self.scale,
            self.top + (self.max_y - y) * self.scale,
        )
    }
}

/// A round number near `x` (1, 2 or 5 times a power of ten), not above `x`.
pub(super) fn nice_below(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    for m in [5.0, 2.0, 1.0] {
        if m * p <= x {
            return m * p;
        }
    }
    p
}

/// A round number (1, 2 or 5 times a power of ten) not below `x`.
pub(super) fn nice_above(x: f64) -> f64 {
    let b = nice_below(x);
    if b >= x {
        return b;
    }
    let p = 10f64.powf(b.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= x {
            return m * p;
        }
    }
    10.0 * p
}

/// Round values from `lo` to `hi`, about `n` steps apart (at most 50).
pub(super) fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = nice_below((hi - lo) / n.max(1) as f64).max(1e-12);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step && out.len() < 50 {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

/// The multiples of `step` from `lo` to `hi` (at most 200).
pub(super) fn ticks_every(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step.is_finite() && step > 0.0 && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    (k0..=k1)
        .take(200)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * step })
        .collect()
}

/// A tick value with at most three decimals and no trailing zeros (`-0` as `0`).
pub(super) fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The footprint `shape` placed at `pose`, with the extra attributes `attrs`.
pub(super) fn footprint_svg(
    out: &mut String,
    view: &View,
    shape: &Shape,
    pose: &Pose2,
    attrs: &str,
) {
    match shape {
        Shape::Polygon(vs) => {
            let _ = write!(out, "<polygon class=\"footprint\" points=\"");
            for v in vs {
                let (c, s) = (pose.theta.cos(), pose.theta.sin());
                let (x, y) = (pose.x + c * v[0] - s * v[1], pose.y + s * v[0] + c * v[1]);
                let (px, py) = view.px(x, y);
                let _ = write!(out, "{px:.1},{py:.1} ");
            }
            let _ = writeln!(out, "\" {attrs}/>");
        }
        Shape::Circle(r) => {
            let (px, py) = view.px(pose.x, pose.y);
            let _ = writeln!(
                out,
                "<circle class=\"footprint\" cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"{:.1}\" {attrs}/>",
                r * view.scale
            );
        }
    }
}

/// A dot at `pose` and an arrow of `len_m` metres along its heading, as `<g id="{id}">`.
pub(super) fn arrow_svg(
    out: &mut String,
    view: &View,
    pose: &Pose2,
    len_m: f64,
    colour: &str,
    id: &str,
) {
    let (x0, y0) = view.px(pose.x, pose.y);
    let (x1, y1) = view.px(
        pose.x + len_m * pose.theta.cos(),
        pose.y + len_m * pose.theta.sin(),
    );
    let (dx, dy) = (x1 - x0, y1 - y0);
    let l = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (ux, uy) = (dx / l, dy / l);
    let head = (0.35 * l).clamp(5.0, 14.0);
    let (bx, by) = (x1 - ux * head, y1 - uy * head);
    let (nx, ny) = (-uy * head * 0.5, ux * head * 0.5);
    let _ = writeln!(
        out,
        "<g id=\"{id}\"><circle cx=\"{x0:.1}\" cy=\"{y0:.1}\" r=\"4\" fill=\"{colour}\" stroke=\"white\" stroke-width=\"1\"/>\
<line x1=\"{x0:.1}\" y1=\"{y0:.1}\" x2=\"{bx:.1}\" y2=\"{by:.1}\" stroke=\"{colour}\" stroke-width=\"3\"/>\
<polygon points=\"{x1:.1},{y1:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/></g>",
        bx + nx,
        by + ny,
        bx - nx,
        by - ny
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_below(7.3), 5.0);
        assert_eq!(nice_below(0.23), 0.2);
        assert_eq!(nice_below(100.0), 100.0);
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(fmt_tick(-0.0), "0");
        assert_eq!(fmt_tick(2.5), "2.5");
        assert_eq!(
            wrap("aaaa bbbb cccc dddd", 10),
            vec!["aaaa bbbb", "cccc dddd"]
        );
        assert_eq!(wrap("x", 10), vec!["x"]);
        assert_eq!(
            wrap("ab /a/very/long/path/name.yaml", 10),
            vec!["ab", "/a/very/lo", "ng/path/na", "me.yaml"]
        );
        assert_eq!(nice_above(7.3), 10.0);
        assert_eq!(nice_above(0.23), 0.5);
        assert_eq!(nice_above(2.0), 2.0);
        assert_eq!(nice_above(1.01), 2.0);
    }

    #[test]
    fn text_is_valid_xml_whatever_its_characters() {
        let s = esc("a\u{FFFE}b\u{FFFF}<&\"\u{1}\n");
        assert_eq!(s, "a\u{FFFD}b\u{FFFD}&lt;&amp;&quot;  ");
        let doc = format!("<svg><text>{s}</text></svg>");
        assert!(roxmltree::Document::parse(&doc).is_ok());
    }
}

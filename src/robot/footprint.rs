//! The robot's footprint in its base frame: a simple polygon (convex or not) or a circle.

use serde::{Deserialize, Serialize};

use super::RobotError;
use crate::geom::polygon::{
    PolygonDefect, bounds_of, contains_point, is_convex, point_segment_distance, signed_area,
    simple_polygon, to_local,
};

/// The footprint of a robot in its base frame (x forward, y left), metres.
///
/// Polygons are stored counter-clockwise. The reference point (origin of the base frame) need
/// not lie inside the footprint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Footprint {
    /// A simple polygon, counter-clockwise vertices `[x_m, y_m]`.
    Polygon {
        /// The vertices, counter-clockwise, without repeating the first one.
        vertices_m: Vec<[f64; 2]>,
    },
    /// A disk of the given radius centred on the reference point.
    Circle {
        /// Radius in metres.
        radius_m: f64,
    },
}

impl Footprint {
    /// A validated polygon footprint. The vertex order may be clockwise or counter-clockwise
    /// (it is stored counter-clockwise); exact repeats of the previous vertex (the closing one
    /// included) are dropped, as for obstacle polygons.
    ///
    /// Errors when a coordinate is not finite, fewer than three distinct vertices remain, the
    /// area is zero (or below 1e-12 of the squared extent), or two edges cross (the polygon
    /// is not simple). The tests run relative to the polygon's lower-left corner.
    pub fn polygon(vertices_m: Vec<[f64; 2]>) -> Result<Self, RobotError> {
        let key = "footprint_m";
        let p = simple_polygon(vertices_m).map_err(|d| match d {
            PolygonDefect::TooFew { distinct, dropped } => RobotError::invalid(
                key,
                if dropped > 0 {
                    format!("{distinct} distinct vertices after dropping {dropped} repeated")
                } else {
                    format!("{distinct} vertices")
                },
                "a polygon needs at least 3 distinct vertices",
            ),
            PolygonDefect::NonFinite { index, vertex: p } => RobotError::invalid(
                &format!("{key}[{index}]"),
                format!("[{}, {}]", p[0], p[1]),
                "vertex coordinates must be finite",
            ),
            PolygonDefect::Crossing(a, b) => RobotError::invalid(
                key,
                format!("edges {a} and {b} cross"),
                "the footprint polygon intersects itself",
            ),
            PolygonDefect::ZeroArea(area) => RobotError::invalid(
                key,
                format!("area {area:e} m^2"),
                "the polygon has zero area",
            ),
        })?;
        let b = bounds_of(&p.vertices);
        let extent = (b[2] - b[0]).max(b[3] - b[1]);
        if p.area <= 1e-12 * extent * extent {
            return Err(RobotError::invalid(
                key,
                format!("area {:e} m^2", p.area),
                "the polygon has zero area",
            ));
        }
        Ok(Footprint::Polygon {
            vertices_m: p.vertices,
        })
    }

    /// A validated circular footprint centred on the reference point.
    pub fn circle(radius_m: f64) -> Result<Self, RobotError> {
        if !(radius_m.is_finite() && radius_m > 0.0) {
            return Err(RobotError::invalid(
                "footprint_radius_m",
                radius_m.to_string(),
                "must be a finite positive number of metres",
            ));
        }
        Ok(Footprint::Circle { radius_m })
    }

    /// A rectangle from its extent behind/ahead of and right/left of the reference point.
    pub fn rectangle(
        rear_m: f64,
        front_m: f64,
        right_m: f64,
        left_m: f64,
    ) -> Result<Self, RobotError> {
        Self::polygon(vec![
            [-rear_m, -right_m],
            [front_m, -right_m],
            [front_m, left_m],
            [-rear_m, left_m],
        ])
    }

    /// The largest distance of any footprint point from the reference point, metres
    /// (`R_max`, the radius swept by an in-place rotation).
    pub fn max_radius_m(&self) -> f64 {
        match self {
            Footprint::Circle { radius_m } => *radius_m,
            Footprint::Polygon { vertices_m } => vertices_m
                .iter()
                .map(|p| p[0].hypot(p[1]))
                .fold(0.0, f64::max),
        }
    }

    /// The radius of the largest disk about the reference point that lies inside the
    /// footprint, metres (zero when the reference point is outside it). Any pose whose
    /// reference point is closer than this to an obstacle collides.
    pub fn inscribed_radius_m(&self) -> f64 {
        match self {
            Footprint::Circle { radius_m } => *radius_m,
            Footprint::Polygon { vertices_m: v } => {
                if !self.contains_point([0.0, 0.0]) {
                    return 0.0;
                }
                (0..v.len())
                    .map(|i| point_segment_distance([0.0, 0.0], v[i], v[(i + 1) % v.len()]))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }

    /// True when the polygon is convex (a circle is convex).
    pub fn is_convex(&self) -> bool {
        match self {
            Footprint::Circle { .. } => true,
            Footprint::Polygon { vertices_m: v } => is_convex(&to_local(v)),
        }
    }

    /// Area in square metres.
    pub fn area_m2(&self) -> f64 {
        match self {
            Footprint::Circle { radius_m } => std::f64::consts::PI * radius_m * radius_m,
            Footprint::Polygon { vertices_m } => signed_area(vertices_m).abs(),
        }
    }

    /// True when the base-frame point lies inside or on the footprint.
    pub fn contains_point(&self, p: [f64; 2]) -> bool {
        match self {
            Footprint::Circle { radius_m } => p[0].hypot(p[1]) <= *radius_m,
            Footprint::Polygon { vertices_m: v } => contains_point(v, p),
        }
    }

    /// How deep the base-frame point `p` lies inside the footprint, metres: its distance to
    /// the outline, positive inside (or on it), negative outside.
    pub fn depth_m(&self, p: [f64; 2]) -> f64 {
        match self {
            Footprint::Circle { radius_m } => radius_m - p[0].hypot(p[1]),
            Footprint::Polygon { vertices_m: v } => {
                let d = (0..v.len())
                    .map(|i| point_segment_distance(p, v[i], v[(i + 1) % v.len()]))
                    .fold(f64::INFINITY, f64::min);
                if contains_point(v, p) { d } else { -d }
            }
        }
    }

    /// Axis-aligned bounds in the base frame: `[min_x, min_y, max_x, max_y]`, metres.
    pub fn bounds_m(&self) -> [f64; 4] {
        match self {
            Footprint::Circle { radius_m: r } => [-r, -r, *r, *r],
            Footprint::Polygon { vertices_m } => bounds_of(vertices_m),
        }
    }
}

/// What is wrong with a Nav2 footprint string ([`nav2_points`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Nav2Defect {
    /// Not a list of lists of numbers: where and why.
    Syntax(String),
    /// Point `index` (0-based) has `len` numbers instead of 2.
    Point { index: usize, len: usize },
    /// Fewer than three points.
    TooFew(usize),
}

impl Nav2Defect {
    /// One clause saying what is wrong (the caller names the string).
    pub(crate) fn reason(&self) -> String {
        match self {
            Nav2Defect::Syntax(why) => {
                format!("{why}; expected \"[[x, y], [x, y], ...]\" in metres")
            }
            Nav2Defect::Point { index, len } => {
                format!("point {index} has {len} coordinates, expected 2 ([x, y])")
            }
            Nav2Defect::TooFew(count) => format!(
                "{count} points; a polygon footprint needs at least 3 (Nav2 uses robot_radius when the footprint is empty)"
            ),
        }
    }
}

/// The length of the number that starts `text` as C++'s stream extraction of a float reads
/// it: an optional sign, digits with an optional decimal point (at least one digit), an
/// optional exponent. Zero when no number starts there.
fn number_len(text: &[u8]) -> usize {
    let digits = |from: usize| {
        text[from..]
            .iter()
            .take_while(|c| c.is_ascii_digit())
            .count()
    };
    let mut i = usize::from(matches!(text.first(), Some(b'+' | b'-')));
    let int = digits(i);
    i += int;
    let mut frac = 0;
    if text.get(i) == Some(&b'.') {
        frac = digits(i + 1);
        i += 1 + frac;
    }
    if int + frac == 0 {
        return 0;
    }
    if matches!(text.get(i), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(text.get(i + 1), Some(b'+' | b'-')));
        let exp = digits(i + 1 + sign);
        if exp > 0 {
            i += 1 + sign + exp;
        }
    }
    i
}

/// The points of a Nav2 footprint string (the costmap parameter `footprint`), read as Nav2's
/// own parser (`nav2_util::parseVVF`) reads them: lists nested two deep, numbers inside the
/// inner lists, and commas and blanks as separators anywhere (so `.5`, `+0.5`, `5.`, `1e-1`,
/// a trailing comma and a missing comma between points are all accepted). Unlike Nav2, any
/// whitespace separates (a TOML multi-line string works) and nothing but separators may follow
/// the closing bracket. Needs at least three `[x, y]` points.
pub(crate) fn nav2_points(text: &str) -> Result<Vec<[f64; 2]>, Nav2Defect> {
    let bytes = text.as_bytes();
    let mut lists: Vec<Vec<f64>> = Vec::new();
    let mut current: Vec<f64> = Vec::new();
    let (mut depth, mut closed, mut i) = (0usize, false, 0usize);
    let at = |i: usize| {
        let c = text[i..].chars().next().unwrap_or(' ');
        format!("character {} ({c:?})", text[..i].chars().count() + 1)
    };
    while i < bytes.len() {
        let c = bytes[i];
        if c == b',' || c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if closed {
            let what = if c == b']' {
                "more ] than ["
            } else {
                "text after the closing ]"
            };
            return Err(Nav2Defect::Syntax(format!("{}: {what}", at(i))));
        }
        match c {
            b'[' => {
                if depth == 2 {
                    return Err(Nav2Defect::Syntax(format!(
                        "{}: lists nested deeper than [[x, y]]",
                        at(i)
                    )));
                }
                depth += 1;
                current.clear();
                i += 1;
            }
            b']' => {
                if depth == 0 {
                    return Err(Nav2Defect::Syntax(format!("{}: more ] than [", at(i))));
                }
                depth -= 1;
                if depth == 1 {
                    lists.push(std::mem::take(&mut current));
                }
                closed = depth == 0;
                i += 1;
            }
            _ => {
                let n = number_len(&bytes[i..]);
                if depth != 2 {
                    return Err(Nav2Defect::Syntax(format!(
                        "{}: {} outside a point [x, y]",
                        at(i),
                        if n > 0 { "a number" } else { "a character" }
                    )));
                }
                let value = std::str::from_utf8(&bytes[i..i + n])
                    .ok()
                    .filter(|_| n > 0)
                    .and_then(|s| s.parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| Nav2Defect::Syntax(format!("{}: not a finite number", at(i))))?;
                current.push(value);
                i += n;
            }
        }
    }
    if !closed {
        return Err(Nav2Defect::Syntax(if depth == 0 {
            "no list".to_string()
        } else {
            "unterminated list (a ] is missing)".to_string()
        }));
    }
    let mut points = Vec::with_capacity(lists.len());
    for (index, p) in lists.iter().enumerate() {
        match p.as_slice() {
            [x, y] => points.push([*x, *y]),
            _ => {
                return Err(Nav2Defect::Point {
                    index,
                    len: p.len(),
                });
            }
        }
    }
    if points.len() < 3 {
        return Err(Nav2Defect::TooFew(points.len()));
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clockwise_input_is_stored_ccw() {
        let f = Footprint::polygon(vec![[0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [2.0, 0.0]]).unwrap();
        match &f {
            Footprint::Polygon { vertices_m } => assert!(signed_area(vertices_m) > 0.0),
            _ => unreachable!(),
        }
        assert!((f.area_m2() - 2.0).abs() < 1e-12);
        assert!(f.is_convex());
    }

    #[test]
    fn bowtie_is_rejected() {
        let e =
            Footprint::polygon(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).unwrap_err();
        assert!(e.to_string().contains("intersects itself"), "{e}");
    }

    #[test]
    fn concave_l_shape_is_accepted() {
        let f = Footprint::polygon(vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ])
        .unwrap();
        assert!(!f.is_convex());
        assert!(f.contains_point([0.5, 1.5]));
        assert!(!f.contains_point([1.5, 1.5]));
        assert!((f.max_radius_m() - 5f64.sqrt()).abs() < 1e-12);
        assert_eq!(f.inscribed_radius_m(), 0.0); // the origin is a vertex
        let car = Footprint::rectangle(0.9, 3.6, 0.85, 0.85).unwrap();
        assert!((car.inscribed_radius_m() - 0.85).abs() < 1e-12);
        let behind = Footprint::rectangle(-1.0, 3.0, 1.0, 1.0).unwrap();
        assert_eq!(behind.inscribed_radius_m(), 0.0);
    }

    #[test]
    fn repeated_vertices_are_dropped_and_degenerate_remainders_refused() {
        let f = Footprint::polygon(vec![
            [0.0, 0.0],
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [2.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ])
        .unwrap();
        assert_eq!(f.bounds_m(), [0.0, 0.0, 2.0, 1.0]);
        assert!((f.area_m2() - 2.0).abs() < 1e-12);
        let e = Footprint::polygon(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("footprint_m") && e.contains("2 distinct vertices"),
            "{e}"
        );
    }

    #[test]
    fn degenerate_polygons_are_rejected() {
        assert!(Footprint::polygon(vec![[0.0, 0.0], [1.0, 0.0]]).is_err());
        assert!(Footprint::polygon(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).is_err());
        assert!(Footprint::polygon(vec![[0.0, 0.0], [f64::NAN, 0.0], [2.0, 1.0]]).is_err());
        assert!(Footprint::circle(0.0).is_err());
        assert!(Footprint::circle(f64::INFINITY).is_err());
    }

    #[test]
    fn nav2_strings_are_read_as_nav2_reads_them() {
        let square = vec![[0.5, 0.3], [0.5, -0.3], [-0.5, -0.3], [-0.5, 0.3]];
        for text in [
            "[[0.5, 0.3], [0.5, -0.3], [-0.5, -0.3], [-0.5, 0.3]]",
            "[[.5, .3], [+0.5, -.3], [-.5, -0.3], [-5e-1, 3E-1]]",
            "[[0.5, 0.3], [0.5, -0.3], [-0.5, -0.3], [-0.5, 0.3],]",
            "[[0.5,0.3,],[0.5,-0.3],[-0.5,-0.3],[-0.5,0.3]],",
            "[[0.5 0.3] [0.5 -0.3] [-0.5 -0.3] [-0.5 0.3]]",
            " [\n  [0.5, 0.3],\n  [0.5, -0.3],\n\t[-0.5, -0.3],\n  [-0.5, 0.3]\n] ",
            "[[0.5, 0.3], [0.5,, -0.3], [-0.5, -0.3], [-0.5, 0.3]]",
        ] {
            assert_eq!(nav2_points(text), Ok(square.clone()), "{text}");
        }
        assert_eq!(
            nav2_points("[[5., 1], [0, 1], [0, 0]]"),
            Ok(vec![[5.0, 1.0], [0.0, 1.0], [0.0, 0.0]])
        );
    }

    #[test]
    fn nav2_strings_nav2_refuses_are_refused_with_the_place() {
        let syntax = |t: &str| match nav2_points(t) {
            Err(Nav2Defect::Syntax(why)) => why,
            other => panic!("{t}: {other:?}"),
        };
        assert!(syntax("[[1, 2], [3, 4], [5, 6]").contains("unterminated"));
        assert!(syntax("[1, 2], [3, 4], [5, 6]]").contains("character 2 ('1')"));
        assert!(syntax("[[[1, 2]], [3, 4], [5, 6]]").contains("deeper"));
        assert!(syntax("[[1, 2]]]").contains("more ] than ["));
        assert!(syntax("[[1, a], [3, 4], [5, 6]]").contains("character 6 ('a')"));
        assert!(syntax("[[1, nan], [3, 4], [5, 6]]").contains("not a finite number"));
        assert!(syntax("[[1, 1e999], [3, 4], [5, 6]]").contains("not a finite number"));
        assert!(syntax("[[1, 2], [3, 4], [5, 6]] [[7, 8]]").contains("after the closing"));
        assert!(syntax("").contains("no list"));
        assert_eq!(nav2_points("[]"), Err(Nav2Defect::TooFew(0)));
        assert_eq!(
            nav2_points("[[1, 2], [3], [5, 6]]"),
            Err(Nav2Defect::Point { index: 1, len: 1 })
        );
    }
}

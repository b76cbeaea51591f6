//! The robot's footprint in its base frame: a simple polygon (convex or not) or a circle.

use serde::Serialize;

use super::RobotError;

/// The footprint of a robot in its base frame (x forward, y left), metres.
///
/// Polygons are stored counter-clockwise. The reference point (origin of the base frame) need
/// not lie inside the footprint.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
    /// (it is stored counter-clockwise); a repeated closing vertex is dropped.
    ///
    /// Errors when there are fewer than three distinct vertices, a coordinate is not finite,
    /// the area is zero, or two edges cross (the polygon is not simple).
    pub fn polygon(vertices_m: Vec<[f64; 2]>) -> Result<Self, RobotError> {
        let key = "footprint_m";
        let mut v = vertices_m;
        if v.len() >= 2 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            return Err(RobotError::invalid(
                key,
                format!("{} vertices", v.len()),
                "a polygon needs at least 3 vertices",
            ));
        }
        for (i, p) in v.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(RobotError::invalid(
                    &format!("{key}[{i}]"),
                    format!("[{}, {}]", p[0], p[1]),
                    "vertex coordinates must be finite",
                ));
            }
        }
        for i in 0..v.len() {
            let j = (i + 1) % v.len();
            if v[i] == v[j] {
                return Err(RobotError::invalid(
                    &format!("{key}[{j}]"),
                    format!("[{}, {}]", v[j][0], v[j][1]),
                    "repeats the previous vertex",
                ));
            }
        }
        if let Some((a, b)) = first_crossing(&v) {
            return Err(RobotError::invalid(
                key,
                format!("edges {a} and {b} cross"),
                "the footprint polygon intersects itself",
            ));
        }
        let area = signed_area(&v);
        let scale = v
            .iter()
            .map(|p| p[0].abs().max(p[1].abs()))
            .fold(0.0, f64::max);
        if area.abs() <= 1e-12 * scale * scale || area.abs() == 0.0 {
            return Err(RobotError::invalid(
                key,
                format!("area {area:e} m^2"),
                "the polygon has zero area",
            ));
        }
        if area < 0.0 {
            v.reverse();
        }
        Ok(Footprint::Polygon { vertices_m: v })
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
            Footprint::Polygon { vertices_m: v } => (0..v.len()).all(|i| {
                let a = v[i];
                let b = v[(i + 1) % v.len()];
                let c = v[(i + 2) % v.len()];
                cross(sub(b, a), sub(c, b)) >= 0.0
            }),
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
            Footprint::Polygon { vertices_m: v } => {
                let mut inside = false;
                let n = v.len();
                for i in 0..n {
                    let a = v[i];
                    let b = v[(i + 1) % n];
                    if point_segment_distance(p, a, b) == 0.0 {
                        return true;
                    }
                    if (a[1] > p[1]) != (b[1] > p[1]) {
                        let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                        if p[0] < x {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }

    /// Axis-aligned bounds in the base frame: `[min_x, min_y, max_x, max_y]`, metres.
    pub fn bounds_m(&self) -> [f64; 4] {
        match self {
            Footprint::Circle { radius_m: r } => [-r, -r, *r, *r],
            Footprint::Polygon { vertices_m } => vertices_m.iter().fold(
                [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, p| {
                    [
                        b[0].min(p[0]),
                        b[1].min(p[1]),
                        b[2].max(p[0]),
                        b[3].max(p[1]),
                    ]
                },
            ),
        }
    }
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn signed_area(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    0.5 * (0..n).map(|i| cross(v[i], v[(i + 1) % n])).sum::<f64>()
}

/// Distance from point `p` to segment `ab`.
fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]];
    q[0].hypot(q[1])
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    cross(sub(b, a), sub(c, a))
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// The first pair of non-adjacent edges that touch or cross, if any.
fn first_crossing(v: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = v.len();
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                continue;
            }
            if segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                return Some((i, j));
            }
        }
    }
    None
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
    fn degenerate_polygons_are_rejected() {
        assert!(Footprint::polygon(vec![[0.0, 0.0], [1.0, 0.0]]).is_err());
        assert!(Footprint::polygon(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).is_err());
        assert!(Footprint::polygon(vec![[0.0, 0.0], [f64::NAN, 0.0], [2.0, 1.0]]).is_err());
        assert!(Footprint::circle(0.0).is_err());
        assert!(Footprint::circle(f64::INFINITY).is_err());
    }
}

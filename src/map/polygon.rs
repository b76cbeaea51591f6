//! Solid polygon obstacles (convex or not) and the small planar geometry they need.

use super::MapError;
pub(crate) use crate::geom::polygon::{
    boundary_distance, bounds_of, contains_point, is_convex, segments_intersect, signed_area,
    triangulate,
};

/// A solid simple polygon obstacle in the world frame, vertices stored counter-clockwise.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonObstacle {
    vertices_m: Vec<[f64; 2]>,
}

impl PolygonObstacle {
    /// A validated polygon. Accepts either orientation (stored counter-clockwise) and drops a
    /// repeated closing vertex. `field` names it in errors (e.g. `obstacles[2].polygon_m`).
    ///
    /// Errors when there are fewer than 3 vertices, a coordinate is not finite, two
    /// consecutive vertices repeat, two edges cross, or the area is zero.
    pub fn new(vertices_m: Vec<[f64; 2]>, file: &str, field: &str) -> Result<Self, MapError> {
        let mut v = vertices_m;
        if v.len() >= 2 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            return Err(MapError::invalid(
                file,
                field,
                format!("{} vertices", v.len()),
                "a polygon needs at least 3 vertices",
            ));
        }
        if let Some(p) = v.iter().find(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(MapError::invalid(
                file,
                field,
                format!("[{}, {}]", p[0], p[1]),
                "vertex coordinates must be finite",
            ));
        }
        let n = v.len();
        for i in 0..n {
            if v[i] == v[(i + 1) % n] {
                return Err(MapError::invalid(
                    file,
                    field,
                    format!("[{}, {}]", v[i][0], v[i][1]),
                    "a vertex repeats the previous one",
                ));
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                if (j + 1) % n == i || i + 1 == j {
                    continue;
                }
                if segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                    return Err(MapError::invalid(
                        file,
                        field,
                        format!("edges {i} and {j}"),
                        "the polygon intersects itself",
                    ));
                }
            }
        }
        let area = signed_area(&v);
        if area == 0.0 || !area.is_finite() {
            return Err(MapError::invalid(
                file,
                field,
                format!("area {area}"),
                "the polygon has zero area",
            ));
        }
        if area < 0.0 {
            v.reverse();
        }
        Ok(PolygonObstacle { vertices_m: v })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices_m(&self) -> &[[f64; 2]] {
        &self.vertices_m
    }

    /// `[min_x, min_y, max_x, max_y]`.
    pub fn bounds_m(&self) -> [f64; 4] {
        bounds_of(&self.vertices_m)
    }

    /// True when the polygon is convex.
    pub fn is_convex(&self) -> bool {
        is_convex(&self.vertices_m)
    }

    /// True when the point lies inside or on the polygon.
    pub fn contains_point(&self, p: [f64; 2]) -> bool {
        contains_point(&self.vertices_m, p)
    }

    /// Distance from the point to the polygon (0 inside).
    pub fn distance_to_point_m(&self, p: [f64; 2]) -> f64 {
        if self.contains_point(p) {
            0.0
        } else {
            boundary_distance(&self.vertices_m, p)
        }
    }

    /// The polygon translated by `-origin` (into a local frame).
    pub(crate) fn translated(&self, origin: [f64; 2]) -> Vec<[f64; 2]> {
        self.vertices_m
            .iter()
            .map(|p| [p[0] - origin[0], p[1] - origin[1]])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clockwise_and_bowtie_inputs() {
        let cw = PolygonObstacle::new(
            vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
            "t",
            "p",
        )
        .expect("valid square");
        assert!(signed_area(cw.vertices_m()) > 0.0);
        let bow = PolygonObstacle::new(
            vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
            "t",
            "p",
        );
        assert!(bow.is_err());
    }
}

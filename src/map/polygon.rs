//! Solid polygon obstacles (convex or not) and the small planar geometry they need.

use super::MapError;
use crate::geom::polygon::{PolygonDefect, local_origin, simple_polygon, to_local};
pub(crate) use crate::geom::polygon::{
    boundary_distance, bounds_of, contains_point, is_convex, triangulate,
};

/// A solid simple polygon obstacle in the world frame, vertices stored counter-clockwise.
///
/// Its predicates ([`PolygonObstacle::contains_point`], [`PolygonObstacle::distance_to_point_m`],
/// convexity, area) are computed relative to a local origin, the lower-left corner of its
/// bounds, so that coordinates of 1e9-1e10 m give the same answers as the same polygon near 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonObstacle {
    vertices_m: Vec<[f64; 2]>,
    origin_m: [f64; 2],
    local_m: Vec<[f64; 2]>,
    area_m2: f64,
    repeated_vertices_dropped: usize,
}

impl PolygonObstacle {
    /// A validated polygon. Accepts either orientation (stored counter-clockwise) and drops
    /// exact repeats of the previous vertex, the closing one included (see
    /// [`PolygonObstacle::repeated_vertices_dropped`]). `field` names it in errors (e.g.
    /// `obstacles[2].polygon_m`).
    ///
    /// Errors when a coordinate is not finite, fewer than 3 distinct vertices remain, two
    /// non-adjacent edges touch or cross, or the area is zero (too small for its sign to be
    /// known), all decided relative to the polygon's own lower-left corner.
    pub fn new(vertices_m: Vec<[f64; 2]>, file: &str, field: &str) -> Result<Self, MapError> {
        let p = simple_polygon(vertices_m).map_err(|d| {
            let (value, reason) = match d {
                PolygonDefect::TooFew { distinct, dropped } => (
                    if dropped > 0 {
                        format!("{distinct} distinct vertices after dropping {dropped} repeated")
                    } else {
                        format!("{distinct} vertices")
                    },
                    "a polygon needs at least 3 distinct vertices",
                ),
                PolygonDefect::NonFinite { vertex: p, .. } => (
                    format!("[{}, {}]", p[0], p[1]),
                    "vertex coordinates must be finite",
                ),
                PolygonDefect::Crossing(i, j) => (
                    format!("edges {i} and {j}"),
                    "the polygon intersects itself",
                ),
                PolygonDefect::ZeroArea(a) => {
                    (format!("area {a} m^2"), "the polygon has zero area")
                }
            };
            MapError::invalid(file, field, value, reason)
        })?;
        let origin_m = local_origin(&p.vertices);
        let local_m = to_local(&p.vertices);
        Ok(PolygonObstacle {
            vertices_m: p.vertices,
            origin_m,
            local_m,
            area_m2: p.area,
            repeated_vertices_dropped: p.dropped,
        })
    }

    /// How many exact repeats of the previous vertex (the closing vertex included) were dropped
    /// from the input.
    pub fn repeated_vertices_dropped(&self) -> usize {
        self.repeated_vertices_dropped
    }

    /// The area, square metres (computed relative to the local origin).
    pub fn area_m2(&self) -> f64 {
        self.area_m2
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
        is_convex(&self.local_m)
    }

    /// True when the point lies inside or on the polygon.
    pub fn contains_point(&self, p: [f64; 2]) -> bool {
        contains_point(&self.local_m, self.to_local(p))
    }

    /// Distance from the point to the polygon (0 inside).
    pub fn distance_to_point_m(&self, p: [f64; 2]) -> f64 {
        let q = self.to_local(p);
        if contains_point(&self.local_m, q) {
            0.0
        } else {
            boundary_distance(&self.local_m, q)
        }
    }

    fn to_local(&self, p: [f64; 2]) -> [f64; 2] {
        [p[0] - self.origin_m[0], p[1] - self.origin_m[1]]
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
        assert!(crate::geom::polygon::signed_area(cw.vertices_m()) > 0.0);
        assert_eq!((cw.area_m2(), cw.repeated_vertices_dropped()), (1.0, 0));
        let bow = PolygonObstacle::new(
            vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
            "t",
            "p",
        );
        assert!(bow.is_err());
        let e = PolygonObstacle::new(
            vec![[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 0.0]],
            "f.toml",
            "obstacles[3].polygon_m",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("f.toml")
                && e.contains("obstacles[3].polygon_m")
                && e.contains("2 distinct vertices after dropping 2 repeated"),
            "{e}"
        );
    }
}

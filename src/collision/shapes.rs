//! The parry2d side of the checker: obstacle parts (grid row runs, convex polygon pieces) in
//! a BVH, and the footprint as a parry shape. Every parry type of the crate lives here and in
//! the parent module.

use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::math::{Isometry, Point, Vector};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, Compound, ConvexPolygon, Cuboid, Shape, SharedShape};

use crate::map::polygon::{is_convex, triangulate};

/// What a part of the obstacle set stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PartTag {
    /// A run of occupied grid cells.
    Occupied,
    /// A run of unknown grid cells (unknown space not allowed).
    Unknown,
    /// A piece of polygon obstacle `i`.
    Polygon(usize),
}

pub(crate) enum PartShape {
    Cuboid(Cuboid),
    Convex(ConvexPolygon),
}

pub(crate) struct Part {
    pub iso: Isometry<f64>,
    pub shape: PartShape,
    pub tag: PartTag,
    /// For a grid run: the grid cells `[col0, row0, col1, row1)` it covers.
    pub cells: Option<[usize; 4]>,
}

impl Part {
    fn dyn_shape(&self) -> &dyn Shape {
        match &self.shape {
            PartShape::Cuboid(c) => c,
            PartShape::Convex(c) => c,
        }
    }
}

/// Sorts parts into the canonical order: grid runs by `(row0, col0)` (unique: runs of one row
/// do not overlap), then the other parts in their given order (the sort is stable).
pub(crate) fn sort_canonical(parts: &mut [Part]) {
    parts.sort_by_key(|p| match p.cells {
        Some(c) => (0u8, c[1], c[0]),
        None => (1u8, 0, 0),
    });
}

/// The set of obstacle parts in the local frame, with a BVH over their AABBs.
pub(crate) struct Obstacles {
    parts: Vec<Part>,
    aabbs: Vec<Aabb>,
    bvh: Option<Bvh>,
}

pub(crate) enum FootprintShape {
    /// An axis-aligned rectangle in the body frame: the cuboid and its centre offset.
    Cuboid(Cuboid, Isometry<f64>),
    Convex(ConvexPolygon),
    /// A non-convex polygon as a compound of triangles.
    Compound(Compound),
    Ball(Ball),
}

impl FootprintShape {
    /// The parry shape of a polygon footprint (counter-clockwise vertices) or a circle.
    pub fn polygon(v: &[[f64; 2]]) -> Option<Self> {
        let xs: Vec<f64> = v.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = v.iter().map(|p| p[1]).collect();
        let distinct = |a: &[f64]| {
            let mut s = a.to_vec();
            s.sort_by(f64::total_cmp);
            s.dedup();
            s
        };
        let (dx, dy) = (distinct(&xs), distinct(&ys));
        if v.len() == 4 && dx.len() == 2 && dy.len() == 2 {
            let half = Vector::new((dx[1] - dx[0]) / 2.0, (dy[1] - dy[0]) / 2.0);
            let centre = Vector::new((dx[1] + dx[0]) / 2.0, (dy[1] + dy[0]) / 2.0);
            return Some(FootprintShape::Cuboid(
                Cuboid::new(half),
                Isometry::translation(centre.x, centre.y),
            ));
        }
        let pts: Vec<Point<f64>> = v.iter().map(|p| Point::new(p[0], p[1])).collect();
        if is_convex(v) {
            if let Some(c) = ConvexPolygon::from_convex_polyline(pts.clone()) {
                return Some(FootprintShape::Convex(c));
            }
            return ConvexPolygon::from_convex_hull(&pts).map(FootprintShape::Convex);
        }
        let parts: Vec<(Isometry<f64>, SharedShape)> = triangulate(v)
            .iter()
            .filter_map(|t| {
                let p: Vec<Point<f64>> = t.iter().map(|q| Point::new(q[0], q[1])).collect();
                SharedShape::convex_polyline(p).map(|s| (Isometry::identity(), s))
            })
            .collect();
        if parts.is_empty() {
            return None;
        }
        Some(FootprintShape::Compound(Compound::new(parts)))
    }

    pub fn circle(r: f64) -> Self {
        FootprintShape::Ball(Ball::new(r))
    }

    /// The isometry of the shape for a body pose (local frame).
    #[inline]
    fn iso(&self, x: f64, y: f64, theta: f64) -> Isometry<f64> {
        let body = Isometry::new(Vector::new(x, y), theta);
        match self {
            FootprintShape::Cuboid(_, off) => body * off,
            _ => body,
        }
    }

    fn dyn_shape(&self) -> &dyn Shape {
        match self {
            FootprintShape::Cuboid(c, _) => c,
            FootprintShape::Convex(c) => c,
            FootprintShape::Compound(c) => c,
            FootprintShape::Ball(b) => b,
        }
    }
}

/// Result of an exact distance query near one pose.
pub(crate) struct NearQuery {
    /// A lower bound on the footprint's distance to the obstacles (exact when a part lies
    /// within the search radius); 0 when intersecting.
    pub distance_m: f64,
    /// The first part found intersecting, if any.
    pub hit: Option<PartTag>,
    /// The part nearest to the footprint found within the search radius, if any.
    pub nearest: Option<PartTag>,
}

impl Obstacles {
    pub fn new(parts: Vec<Part>) -> Self {
        let aabbs: Vec<Aabb> = parts
            .iter()
            .map(|p| p.dyn_shape().compute_aabb(&p.iso))
            .collect();
        let bvh = if parts.is_empty() {
            None
        } else {
            Some(Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs))
        };
        Obstacles { parts, aabbs, bvh }
    }

    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Same parts (grid cells, tags, placement and AABBs) in the same order.
    pub fn same_parts_as(&self, other: &Obstacles) -> bool {
        self.parts.len() == other.parts.len()
            && self
                .parts
                .iter()
                .zip(&other.parts)
                .all(|(a, b)| a.cells == b.cells && a.tag == b.tag && a.iso == b.iso)
            && self.aabbs == other.aabbs
    }

    /// Replaces the grid parts for which `remove` holds by `added`, and rebuilds the BVH over
    /// the parts in canonical order (grid parts by `(row0, col0)`, then polygon parts in
    /// their order), the same order [`Obstacles::new`] receives from the checker's build, so
    /// the result equals a rebuild. Returns the number of parts removed.
    pub fn replace_grid_parts(
        &mut self,
        remove: impl Fn(&[usize; 4]) -> bool,
        added: Vec<Part>,
    ) -> usize {
        let before = self.parts.len();
        let mut parts: Vec<Part> = std::mem::take(&mut self.parts)
            .into_iter()
            .filter(|p| p.cells.is_none_or(|c| !remove(&c)))
            .collect();
        let removed = before - parts.len();
        parts.extend(added);
        sort_canonical(&mut parts);
        *self = Obstacles::new(parts);
        removed
    }

    /// A cuboid part for the grid cells `cells = [col0, row0, col1, row1)` of edge `res`
    /// (local frame).
    pub fn cell_run(cells: [usize; 4], res: f64, tag: PartTag) -> Part {
        let (x0, y0) = (cells[0] as f64 * res, cells[1] as f64 * res);
        let (x1, y1) = (cells[2] as f64 * res, cells[3] as f64 * res);
        Part {
            iso: Isometry::translation((x0 + x1) / 2.0, (y0 + y1) / 2.0),
            shape: PartShape::Cuboid(Cuboid::new(Vector::new((x1 - x0) / 2.0, (y1 - y0) / 2.0))),
            tag,
            cells: Some(cells),
        }
    }

    /// Convex parts for a polygon (local frame, counter-clockwise).
    pub fn polygon_parts(v: &[[f64; 2]], tag: PartTag) -> Vec<Part> {
        let to_part = |pts: &[[f64; 2]]| {
            let p: Vec<Point<f64>> = pts.iter().map(|q| Point::new(q[0], q[1])).collect();
            ConvexPolygon::from_convex_polyline(p.clone())
                .or_else(|| ConvexPolygon::from_convex_hull(&p))
                .map(|c| Part {
                    iso: Isometry::identity(),
                    shape: PartShape::Convex(c),
                    tag,
                    cells: None,
                })
        };
        if is_convex(v)
            && let Some(p) = to_part(v)
        {
            return vec![p];
        }
        triangulate(v).iter().filter_map(|t| to_part(t)).collect()
    }

    /// The AABB of the footprint at the local pose, widened by `margin`.
    fn query_box(fp: &FootprintShape, iso: &Isometry<f64>, margin: f64) -> Aabb {
        fp.dyn_shape().compute_aabb(iso).loosened(margin)
    }

    /// Distance between a part and the footprint placed at `iso` (0 when they intersect; a
    /// non-finite or unsupported answer counts as contact, so it can never lengthen a step).
    ///
    /// Two cuboids go through the support-map (GJK) distance: parry2d-f64 0.25.3's dedicated
    /// cuboid-cuboid distance is wrong when the boxes overlap along one axis (a 0.8 m x 0.4 m
    /// box 12 mm beside a 5 cm cell, edges parallel, comes out 0.38 m away), which let the
    /// swept check step through a cell.
    #[inline]
    fn distance(part: &Part, fp: &FootprintShape, iso: &Isometry<f64>) -> f64 {
        let d = if let (PartShape::Cuboid(c), FootprintShape::Cuboid(f, _)) = (&part.shape, fp) {
            let pos12 = part.iso.inv_mul(iso);
            Ok(query::details::distance_support_map_support_map(
                &pos12, c, f,
            ))
        } else {
            query::distance(&part.iso, part.dyn_shape(), iso, fp.dyn_shape())
        };
        d.ok().filter(|d| d.is_finite()).unwrap_or(0.0)
    }

    #[inline]
    fn intersects(part: &Part, fp: &FootprintShape, iso: &Isometry<f64>) -> bool {
        if let (PartShape::Cuboid(c), FootprintShape::Cuboid(f, _)) = (&part.shape, fp) {
            let pos12 = part.iso.inv_mul(iso);
            return query::details::intersection_test_cuboid_cuboid(&pos12, c, f);
        }
        // Unsupported pairs cannot occur for these shapes; count them as contact.
        query::intersection_test(&part.iso, part.dyn_shape(), iso, fp.dyn_shape()).unwrap_or(true)
    }

    /// Exact: does the footprint at the local pose intersect any part? Returns the first tag
    /// found, preferring real obstacles over unknown space when both are hit.
    pub fn first_hit(&self, fp: &FootprintShape, x: f64, y: f64, theta: f64) -> Option<PartTag> {
        let bvh = self.bvh.as_ref()?;
        let iso = fp.iso(x, y, theta);
        let aabb = Self::query_box(fp, &iso, 0.0);
        let mut unknown = None;
        for i in bvh.intersect_aabb(&aabb) {
            let part = &self.parts[i as usize];
            if Self::intersects(part, fp, &iso) {
                if part.tag != PartTag::Unknown {
                    return Some(part.tag);
                }
                unknown = Some(part.tag);
            }
        }
        unknown
    }

    /// Exact: any intersection at all (fast bool).
    pub fn any_hit(&self, fp: &FootprintShape, x: f64, y: f64, theta: f64) -> bool {
        let Some(bvh) = self.bvh.as_ref() else {
            return false;
        };
        let iso = fp.iso(x, y, theta);
        let aabb = Self::query_box(fp, &iso, 0.0);
        bvh.intersect_aabb(&aabb)
            .any(|i| Self::intersects(&self.parts[i as usize], fp, &iso))
    }

    /// Distance from the footprint at the local pose to the parts within `radius_m` of its
    /// AABB; `radius_m` when none is that close (a valid lower bound).
    pub fn near(
        &self,
        fp: &FootprintShape,
        x: f64,
        y: f64,
        theta: f64,
        radius_m: f64,
    ) -> NearQuery {
        let mut out = NearQuery {
            distance_m: radius_m,
            hit: None,
            nearest: None,
        };
        let Some(bvh) = self.bvh.as_ref() else {
            return out;
        };
        let iso = fp.iso(x, y, theta);
        let own = Self::query_box(fp, &iso, 0.0);
        let aabb = own.loosened(radius_m);
        for i in bvh.intersect_aabb(&aabb) {
            let part = &self.parts[i as usize];
            // The AABB gap is a lower bound on the distance: skip parts that cannot be nearer
            // than the best found so far.
            let pb = &self.aabbs[i as usize];
            let gx = (pb.mins.x - own.maxs.x)
                .max(own.mins.x - pb.maxs.x)
                .max(0.0);
            let gy = (pb.mins.y - own.maxs.y)
                .max(own.mins.y - pb.maxs.y)
                .max(0.0);
            if out.distance_m > 0.0 && gx * gx + gy * gy >= out.distance_m * out.distance_m {
                continue;
            }
            // parry's distance is 0 for intersecting shapes; a non-finite or unsupported
            // answer is treated as contact, so it can never lengthen a step.
            let d = Self::distance(part, fp, &iso).max(0.0);
            if d <= 0.0 {
                out.distance_m = 0.0;
                if out.hit.is_none() || part.tag != PartTag::Unknown {
                    out.hit = Some(part.tag);
                }
                if part.tag != PartTag::Unknown {
                    return out;
                }
                continue;
            }
            if d < out.distance_m {
                out.distance_m = d;
                out.nearest = Some(part.tag);
            }
        }
        out
    }

    /// Penetration depth of the deepest contact with parts of the given tag class at the pose
    /// (0 when only touching), `None` when not intersecting them.
    pub fn depth(
        &self,
        fp: &FootprintShape,
        x: f64,
        y: f64,
        theta: f64,
        tag: PartTag,
    ) -> Option<f64> {
        let bvh = self.bvh.as_ref()?;
        let iso = fp.iso(x, y, theta);
        let aabb = Self::query_box(fp, &iso, 0.0);
        let mut best: Option<f64> = None;
        for i in bvh.intersect_aabb(&aabb) {
            let part = &self.parts[i as usize];
            if part.tag != tag {
                continue;
            }
            if let Ok(Some(c)) =
                query::contact(&part.iso, part.dyn_shape(), &iso, fp.dyn_shape(), 0.0)
            {
                let depth = (-c.dist).max(0.0);
                best = Some(best.map_or(depth, |b: f64| b.max(depth)));
            }
        }
        best
    }
}

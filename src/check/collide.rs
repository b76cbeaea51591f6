//! The checker's own collision verdict: a second method, written apart from the planner's
//! swept check ([`crate::collision`]), that shares nothing with it but the loaded map.
//!
//! The planner decides motions by conservative advancement over a distance field and parry2d
//! distances. This module decides them from the map's cells themselves (as sorted runs per
//! grid row, [`RowRuns`]), the polygon obstacles and the bounds, with its own planar geometry:
//!
//! - **A pose** collides when the footprint (a convex polygon, a non-convex one split into
//!   triangles by ear clipping, or a disk) overlaps a blocked cell, a polygon obstacle, or
//!   leaves the bounds. Cells are tested exactly, row by row: the footprint's slice of a
//!   grid row is a convex set whose x-extent is an interval, so it meets a cell of that row
//!   iff the interval meets the cell's columns. Overlaps thinner than [`EPS_M`] count as
//!   touching, which is free.
//! - **A straight** of a convex part sweeps exactly the convex hull of the part at both ends.
//! - **An arc or a rotation** between parameters `u0` and `u1`: every body point moves on a
//!   circle about the instantaneous centre of rotation; its path lies within the sagitta
//!   `R (1 - cos(dtheta / 2))` of its chord (R its distance to the centre, `dtheta <= pi`), and
//!   the chords' points are convex combinations of the part's two end placements. So the swept
//!   set lies in the hull of both placements grown by the largest sagitta (`R` largest at a
//!   vertex).
//!
//! A motion is decided by bisection: an interval whose grown hull meets nothing is free; an
//! interval that does is halved, until no footprint point moves more than the tolerance
//! across it; then its end pose is tested exactly. Guarantees, for a tolerance `tol`:
//! - *collision*: the reported pose truly overlaps (it was tested exactly), and it lies at
//!   most `tol / V` after the first overlap found at that resolution (V: the fastest footprint
//!   point per unit of the motion's parameter);
//! - *free*: no pose of the motion has a footprint point deeper than `tol / 2` inside an
//!   obstacle or outside the bounds (both end poses of every finest interval are free, and
//!   between them no point moves farther than `tol / 2` from one of them).
//!
//! Everything is computed relative to the world's lower-left bounds corner, so coordinates of
//! 1e9-1e10 m lose no more than the poses' own rounding.
//!
//! The planar geometry here (hulls, strip slices, point-in-polygon, segment distances, ear
//! clipping, the arc closed form) is deliberately the module's own and not
//! `geom::polygon` or the collision module's: the two verdicts share no code but the
//! loaded map, so a bug in one cannot hide in the other.

mod cells;
mod planar;

use crate::Footprint;
use crate::map::World;
use crate::map::runs::RowRuns;
use cells::{Found, GridView};
use planar::{
    bbox, convex_hull, convex_polygon_distance_le, ear_clip, is_convex_ccw, place,
    point_in_polygon, polygon_boundary_distance, segment_distance, slice_x,
};

/// Overlaps thinner than this (metres) count as touching, which is free; far from the origin
/// the scene widens it to four units in the last place of its largest coordinate (0.5 um at
/// 1e9 m), the precision the poses themselves carry there.
pub const EPS_M: f64 = 1e-9;

/// What a pose overlaps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Contact {
    /// It leaves the bounds.
    OutOfMap,
    /// An occupied cell, or polygon `Some(index)`.
    Obstacle(Option<usize>),
    /// An unknown cell, unknown space not being allowed.
    Unknown,
}

/// The footprint as the checker sees it: convex parts (counter-clockwise) or a disk.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    parts: Vec<Vec<[f64; 2]>>,
    disk_r: Option<f64>,
}

impl Body {
    pub(crate) fn new(fp: &Footprint) -> Self {
        match fp {
            Footprint::Circle { radius_m } => Body {
                parts: Vec::new(),
                disk_r: Some(*radius_m),
            },
            Footprint::Polygon { vertices_m } => {
                let parts = if is_convex_ccw(vertices_m) {
                    vec![vertices_m.clone()]
                } else {
                    ear_clip(vertices_m)
                };
                Body {
                    parts,
                    disk_r: None,
                }
            }
        }
    }

    /// The fastest speed of any footprint point per unit of the motion's parameter.
    pub(crate) fn max_speed(&self, m: MotionShape) -> f64 {
        let speed = |q: [f64; 2]| match m {
            MotionShape::Straight => 1.0,
            MotionShape::Arc { kappa } => (kappa * q[0]).hypot(1.0 - kappa * q[1]),
            MotionShape::Rotate => q[0].hypot(q[1]),
        };
        match self.disk_r {
            Some(r) => {
                speed([0.0, 0.0])
                    + r * match m {
                        MotionShape::Straight => 0.0,
                        MotionShape::Arc { kappa } => kappa.abs(),
                        MotionShape::Rotate => 1.0,
                    }
            }
            None => self
                .parts
                .iter()
                .flatten()
                .map(|&q| speed(q))
                .fold(0.0, f64::max),
        }
    }
}

/// The shape of a motion: what moves the body per unit of its parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum MotionShape {
    /// Along the heading; the parameter is the signed length.
    Straight,
    /// A circle of curvature `kappa` (positive: left when driving forward); the parameter
    /// is the signed arc length of the reference point.
    Arc {
        /// Curvature, 1/m.
        kappa: f64,
    },
    /// About the reference point; the parameter is the signed angle.
    Rotate,
}

/// A motion from a world pose: its shape and signed extent (length or angle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Motion {
    pub shape: MotionShape,
    pub extent: f64,
}

/// The verdict on one motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SweepVerdict {
    Free,
    Hit {
        /// Signed parameter of the pose found overlapping.
        at: f64,
        /// That pose, world frame `(x, y, theta)` (theta not normalised).
        pose: [f64; 3],
        contact: Contact,
    },
}

struct LocalPolygon {
    v: Vec<[f64; 2]>,
    bb: [f64; 4],
    index: usize,
}

/// The world in the checker's local frame.
pub(crate) struct Scene<'a> {
    /// Overlaps thinner than this count as touching (see [`EPS_M`]).
    eps: f64,
    origin: [f64; 2],
    size: [f64; 2],
    grid: Option<GridView<'a>>,
    polygons: Vec<LocalPolygon>,
}

impl<'a> Scene<'a> {
    /// The scene of `world`, with `runs` the row runs of its grid (built for its
    /// unknown-space policy).
    pub(crate) fn new(world: &World, runs: Option<&'a RowRuns>) -> Self {
        let b = world.bounds_m();
        let origin = [b[0], b[1]];
        let grid = match (world.grid(), runs) {
            (Some(g), Some(runs)) => Some(GridView {
                runs,
                g: [g.origin_m()[0] - origin[0], g.origin_m()[1] - origin[1]],
                h: g.resolution_m(),
            }),
            _ => None,
        };
        let polygons = world
            .polygons()
            .iter()
            .enumerate()
            .map(|(index, p)| {
                let v: Vec<[f64; 2]> = p
                    .vertices_m()
                    .iter()
                    .map(|q| [q[0] - origin[0], q[1] - origin[1]])
                    .collect();
                let bb = bbox(&v);
                LocalPolygon { v, bb, index }
            })
            .collect();
        let largest = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let ulp = if largest > 0.0 {
            2f64.powi(largest.log2().floor() as i32 - 52)
        } else {
            0.0
        };
        Scene {
            eps: EPS_M.max(4.0 * ulp),
            origin,
            size: [b[2] - b[0], b[3] - b[1]],
            grid,
            polygons,
        }
    }

    /// What the footprint at the world pose `(x, y, theta)` overlaps, if anything (out of the
    /// map before obstacles, obstacles before unknown space). A non-finite pose is out of the
    /// map.
    pub(crate) fn pose_contact(&self, body: &Body, x: f64, y: f64, theta: f64) -> Option<Contact> {
        if !(x.is_finite() && y.is_finite() && theta.is_finite()) {
            return Some(Contact::OutOfMap);
        }
        let p = [x - self.origin[0], y - self.origin[1], theta];
        self.local_contact(body, p)
    }

    fn local_contact(&self, body: &Body, p: [f64; 3]) -> Option<Contact> {
        let mut found = Found::default();
        match body.disk_r {
            Some(r) => self.disk_contact([p[0], p[1]], r, &mut found),
            None => {
                let (s, c) = p[2].sin_cos();
                let mut buf = Vec::new();
                for part in &body.parts {
                    place(part, p[0], p[1], c, s, &mut buf);
                    self.convex_contact(&buf, 0.0, &mut found);
                    if found.out {
                        break;
                    }
                }
            }
        }
        found.contact()
    }

    /// Sweeps `motion` from the world pose `start`; see the module docs.
    pub(crate) fn sweep(
        &self,
        body: &Body,
        start: [f64; 3],
        motion: Motion,
        tol_m: f64,
    ) -> SweepVerdict {
        let finite = start.iter().all(|v| v.is_finite())
            && motion.extent.is_finite()
            && match motion.shape {
                MotionShape::Arc { kappa } => kappa.is_finite(),
                _ => true,
            };
        if !finite {
            return SweepVerdict::Hit {
                at: 0.0,
                pose: start,
                contact: Contact::OutOfMap,
            };
        }
        let local = [
            start[0] - self.origin[0],
            start[1] - self.origin[1],
            start[2],
        ];
        let to_world = |q: [f64; 3]| [q[0] + self.origin[0], q[1] + self.origin[1], q[2]];
        let start_hit = || {
            self.local_contact(body, local)
                .map(|contact| SweepVerdict::Hit {
                    at: 0.0,
                    pose: start,
                    contact,
                })
        };
        let sign = if motion.extent < 0.0 { -1.0 } else { 1.0 };
        // The turn rate per unit parameter, and the period after which poses repeat.
        let turn = match motion.shape {
            MotionShape::Straight => 0.0,
            MotionShape::Arc { kappa } => kappa.abs(),
            MotionShape::Rotate => 1.0,
        };
        let total = if turn > 0.0 {
            motion.extent.abs().min(std::f64::consts::TAU / turn)
        } else {
            motion.extent.abs()
        };
        let v_max = body.max_speed(motion.shape);
        if !(v_max.is_finite() && total.is_finite()) {
            return SweepVerdict::Hit {
                at: 0.0,
                pose: start,
                contact: Contact::OutOfMap,
            };
        }
        if total == 0.0 {
            return start_hit().unwrap_or(SweepVerdict::Free);
        }
        let tol = tol_m.max(1e-9);
        // The radius of the fastest point about the centre of rotation.
        let radius = if turn > 0.0 { v_max / turn } else { 0.0 };
        let at = |u: f64| pose_along(local, motion.shape, sign * u);
        // First intervals turn by at most a quarter turn (the sagitta bound needs <= pi).
        let chunks = if turn > 0.0 {
            ((total * turn) / std::f64::consts::FRAC_PI_2)
                .ceil()
                .max(1.0) as usize
        } else {
            1
        };
        let mut stack: Vec<(f64, f64)> = (0..chunks)
            .rev()
            .map(|i| {
                (
                    total * i as f64 / chunks as f64,
                    total * (i + 1) as f64 / chunks as f64,
                )
            })
            .collect();
        let mut a_buf = Vec::new();
        let mut b_buf = Vec::new();
        let mut hull_buf = Vec::new();
        let mut start_done = false;
        while let Some((u0, u1)) = stack.pop() {
            let (pa, pb) = (at(u0), at(u1));
            let half_turn = 0.5 * turn * (u1 - u0);
            let grow = radius * (1.0 - half_turn.min(std::f64::consts::FRAC_PI_2).cos());
            let clear = match body.disk_r {
                Some(r) => self.capsule_clear([pa[0], pa[1]], [pb[0], pb[1]], r + grow),
                None => body.parts.iter().all(|part| {
                    let (sa, ca) = pa[2].sin_cos();
                    let (sb, cb) = pb[2].sin_cos();
                    place(part, pa[0], pa[1], ca, sa, &mut a_buf);
                    place(part, pb[0], pb[1], cb, sb, &mut b_buf);
                    hull_buf.clear();
                    hull_buf.extend_from_slice(&a_buf);
                    hull_buf.extend_from_slice(&b_buf);
                    let hull = convex_hull(&mut hull_buf);
                    let mut found = Found::default();
                    self.convex_contact(&hull, grow, &mut found);
                    found.contact().is_none()
                }),
            };
            if clear {
                continue; // (the first interval's hull holds the start pose: it is free)
            }
            if u0 == 0.0 && !start_done {
                start_done = true;
                if let Some(hit) = start_hit() {
                    return hit;
                }
            }
            if v_max * (u1 - u0) <= tol {
                if let Some(contact) = self.local_contact(body, pb) {
                    return SweepVerdict::Hit {
                        at: sign * u1,
                        pose: to_world(pb),
                        contact,
                    };
                }
                continue;
            }
            let mid = 0.5 * (u0 + u1);
            stack.push((mid, u1));
            stack.push((u0, mid));
        }
        SweepVerdict::Free
    }

    /// Collects what the convex polygon `pts` grown by `grow` meets. With `grow == 0` the
    /// test is exact (overlaps thinner than [`EPS_M`] are touching); with `grow > 0` it may
    /// report more than the grown polygon meets, never less.
    fn convex_contact(&self, pts: &[[f64; 2]], grow: f64, found: &mut Found) {
        if pts.is_empty() {
            return;
        }
        let bb = bbox(pts);
        let (lo, hi) = if grow > 0.0 {
            (grow, -grow)
        } else {
            (-self.eps, self.eps)
        };
        if bb[0] < lo || bb[1] < lo || bb[2] > self.size[0] + hi || bb[3] > self.size[1] + hi {
            found.out = true;
            return;
        }
        if let Some(g) = &self.grid {
            let rows = g.rows_of(bb[1] - grow, bb[3] + grow);
            for row in rows {
                let (b0, b1) = g.band(row);
                let (y0, y1) = if grow > 0.0 {
                    (b0 - grow, b1 + grow)
                } else {
                    (b0 + self.eps, b1 - self.eps)
                };
                let Some((a, b)) = slice_x(pts, y0, y1) else {
                    continue;
                };
                g.collect(row, a - grow, b + grow, self.eps, found);
                if found.blocked() {
                    break;
                }
            }
        }
        if !found.obstacle {
            for q in &self.polygons {
                if q.bb[0] > bb[2] + grow
                    || q.bb[2] < bb[0] - grow
                    || q.bb[1] > bb[3] + grow
                    || q.bb[3] < bb[1] - grow
                {
                    continue;
                }
                if convex_polygon_distance_le(pts, &q.v, grow) {
                    found.polygon(q.index);
                    break;
                }
            }
        }
    }

    /// Exact contact of a disk at local `c`.
    fn disk_contact(&self, c: [f64; 2], r: f64, found: &mut Found) {
        if c[0] - r < -self.eps
            || c[1] - r < -self.eps
            || c[0] + r > self.size[0] + self.eps
            || c[1] + r > self.size[1] + self.eps
        {
            found.out = true;
            return;
        }
        if let Some(g) = &self.grid {
            for row in g.rows_of(c[1] - r, c[1] + r) {
                let (b0, b1) = g.band(row);
                let dy = if c[1] < b0 {
                    b0 - c[1]
                } else if c[1] > b1 {
                    c[1] - b1
                } else {
                    0.0
                };
                let r_in = r - self.eps;
                if dy >= r_in {
                    continue;
                }
                let half = (r_in * r_in - dy * dy).sqrt();
                g.collect(row, c[0] - half, c[0] + half, self.eps, found);
                if found.blocked() {
                    break;
                }
            }
        }
        if !found.obstacle {
            for q in &self.polygons {
                if point_in_polygon(&q.v, c) || polygon_boundary_distance(&q.v, c) < r - self.eps {
                    found.polygon(q.index);
                    break;
                }
            }
        }
    }

    /// True when the capsule of radius `r` around the segment `a`-`b` (local) provably meets
    /// nothing.
    fn capsule_clear(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        let bb = [
            a[0].min(b[0]) - r,
            a[1].min(b[1]) - r,
            a[0].max(b[0]) + r,
            a[1].max(b[1]) + r,
        ];
        if bb[0] < 0.0 || bb[1] < 0.0 || bb[2] > self.size[0] || bb[3] > self.size[1] {
            return false;
        }
        if let Some(g) = &self.grid {
            let mut found = Found::default();
            for row in g.rows_of(bb[1], bb[3]) {
                let (b0, b1) = g.band(row);
                let Some((x0, x1)) = slice_x(&[a, b], b0 - r, b1 + r) else {
                    continue;
                };
                g.collect(row, x0 - r, x1 + r, self.eps, &mut found);
                if found.contact().is_some() {
                    return false;
                }
            }
        }
        self.polygons.iter().all(|q| {
            q.bb[0] > bb[2] || q.bb[2] < bb[0] || q.bb[1] > bb[3] || q.bb[3] < bb[1] || {
                !point_in_polygon(&q.v, a)
                    && (0..q.v.len())
                        .all(|i| segment_distance(a, b, q.v[i], q.v[(i + 1) % q.v.len()]) > r)
            }
        })
    }
}

/// The pose at signed parameter `s` along a motion from the local pose `p` (closed form; arcs
/// through their chord: length `2 sin(k s / 2) / k` along the mean heading).
fn pose_along(p: [f64; 3], shape: MotionShape, s: f64) -> [f64; 3] {
    match shape {
        MotionShape::Straight => {
            let (sn, cs) = p[2].sin_cos();
            [p[0] + s * cs, p[1] + s * sn, p[2]]
        }
        MotionShape::Rotate => [p[0], p[1], p[2] + s],
        MotionShape::Arc { kappa } => {
            let turn = kappa * s;
            let chord = if turn.abs() < 1e-4 {
                s * (1.0 - turn * turn / 24.0)
            } else {
                2.0 * (0.5 * turn).sin() / kappa
            };
            let (sn, cs) = (p[2] + 0.5 * turn).sin_cos();
            [p[0] + chord * cs, p[1] + chord * sn, p[2] + turn]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::planar::cross;
    use super::*;

    #[test]
    fn hull_and_slices() {
        let mut pts = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [2.0, 2.0], [0.0, 2.0]];
        let h = convex_hull(&mut pts);
        assert_eq!(h.len(), 4);
        assert_eq!(slice_x(&h, 0.5, 1.0), Some((0.0, 2.0)));
        assert_eq!(slice_x(&h, 3.0, 4.0), None);
        let tri = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(slice_x(&tri, 1.0, 1.5), Some((0.0, 1.0)));
    }

    #[test]
    fn ear_clipping_covers_an_l_shape() {
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        assert!(!is_convex_ccw(&l));
        let tris = ear_clip(&l);
        assert_eq!(tris.len(), 4);
        let area: f64 = tris.iter().map(|t| 0.5 * cross(t[0], t[1], t[2])).sum();
        assert!((area - 3.0).abs() < 1e-12);
    }

    #[test]
    fn arc_poses_stay_on_the_circle() {
        let p = [1.0, 2.0, 0.3];
        for s in [1e-7, 0.01, 1.0, -2.5] {
            let q = pose_along(p, MotionShape::Arc { kappa: 0.5 }, s);
            let (cx, cy) = (p[0] - 2.0 * p[2].sin(), p[1] + 2.0 * p[2].cos());
            assert!(((q[0] - cx).hypot(q[1] - cy) - 2.0).abs() < 1e-12, "{s}");
            assert!((q[2] - (0.3 + 0.5 * s)).abs() < 1e-15);
        }
    }
}

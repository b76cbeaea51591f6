//! The footprint as the checker sees it: its parry shape, a disk cover, and the bounds a
//! pose check needs.

use super::CollisionError;
use super::Primitive;
use super::shapes::FootprintShape;
use crate::map::polygon::{boundary_distance, contains_point};
use crate::robot::Footprint;

/// The most disks in a footprint's cover.
pub(super) const MAX_COVER: usize = 8;

#[derive(Debug, Clone, Copy)]
pub(super) struct Disk {
    pub(super) c: [f64; 2],
    pub(super) r: f64,
}

pub(super) struct FootprintModel {
    /// Polygon vertices in the body frame (empty for a circle).
    pub(super) vertices: Vec<[f64; 2]>,
    pub(super) circle_r: Option<f64>,
    pub(super) circ: Disk,
    pub(super) inscribed: Option<Disk>,
    pub(super) cover: Vec<Disk>,
    pub(super) shape: FootprintShape,
}

impl FootprintModel {
    pub(super) fn new(fp: &Footprint) -> Result<Self, CollisionError> {
        match fp {
            Footprint::Circle { radius_m } => {
                let r = *radius_m;
                if !(r.is_finite() && r > 0.0) {
                    return Err(CollisionError::Footprint {
                        reason: format!("circle radius {r} m"),
                    });
                }
                let d = Disk { c: [0.0, 0.0], r };
                Ok(FootprintModel {
                    vertices: Vec::new(),
                    circle_r: Some(r),
                    circ: d,
                    inscribed: Some(d),
                    cover: vec![d],
                    shape: FootprintShape::circle(r),
                })
            }
            Footprint::Polygon { vertices_m } => {
                let v = vertices_m.clone();
                let shape =
                    FootprintShape::polygon(&v).ok_or_else(|| CollisionError::Footprint {
                        reason: "the polygon is degenerate".to_string(),
                    })?;
                let b = crate::map::polygon::bounds_of(&v);
                let centre = [(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0];
                let circ_r = v
                    .iter()
                    .map(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]))
                    .fold(0.0, f64::max);
                let (lx, ly) = (b[2] - b[0], b[3] - b[1]);
                let (long, short) = (lx.max(ly), lx.min(ly));
                let k = ((long / short).round() as usize + 1).clamp(1, MAX_COVER);
                let seg = long / k as f64;
                let r = (seg / 2.0).hypot(short / 2.0);
                let cover = (0..k)
                    .map(|i| {
                        let t = (i as f64 + 0.5) * seg;
                        let c = if lx >= ly {
                            [b[0] + t, centre[1]]
                        } else {
                            [centre[0], b[1] + t]
                        };
                        Disk { c, r }
                    })
                    .collect();
                let inscribed = if matches!(shape, FootprintShape::Cuboid(..)) {
                    Some(Disk {
                        c: centre,
                        r: short / 2.0,
                    })
                } else {
                    let mut best: Option<Disk> = None;
                    let n = 24;
                    for i in 0..=n {
                        for j in 0..=n {
                            let p = [
                                b[0] + lx * i as f64 / n as f64,
                                b[1] + ly * j as f64 / n as f64,
                            ];
                            if contains_point(&v, p) {
                                let r = boundary_distance(&v, p);
                                if r > best.map_or(0.0, |d| d.r) {
                                    best = Some(Disk { c: p, r });
                                }
                            }
                        }
                    }
                    best
                };
                Ok(FootprintModel {
                    vertices: v,
                    circle_r: None,
                    circ: Disk {
                        c: centre,
                        r: circ_r,
                    },
                    inscribed,
                    cover,
                    shape,
                })
            }
        }
    }

    /// The largest speed of any footprint point under the primitive.
    pub(super) fn max_speed(&self, p: &Primitive) -> f64 {
        match self.circle_r {
            Some(r) => p.point_speed([0.0, 0.0]) + p.yaw_rate() * r,
            None => self
                .vertices
                .iter()
                .map(|&q| p.point_speed(q))
                .fold(0.0, f64::max),
        }
    }
}

#[inline]
pub(super) fn tf(x: f64, y: f64, c: f64, s: f64, q: [f64; 2]) -> [f64; 2] {
    [x + c * q[0] - s * q[1], y + s * q[0] + c * q[1]]
}

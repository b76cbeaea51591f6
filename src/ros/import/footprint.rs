//! The footprint of an imported robot: a Nav2 string, a radius, or a URDF link's collision
//! geometry, moved into kinoplan's reference frame.

use super::urdf::Urdf;
use super::{FootprintSource, ImportError};
use crate::robot::Footprint;

/// The footprint in kinoplan's reference frame (the driven axle's midpoint `axle`, given in
/// the base frame), with its source.
pub(super) fn footprint(
    source: &FootprintSource,
    urdf: Option<&Urdf>,
    base: &str,
    axle: [f64; 2],
    notes: &mut Vec<String>,
) -> Result<(Footprint, String), ImportError> {
    let shift = |p: [f64; 2]| [p[0] - axle[0], p[1] - axle[1]];
    if urdf.is_none() {
        notes.push(format!(
            "no URDF: the base frame `{base}` is assumed to be at the driven axle's midpoint (kinoplan's reference point)"
        ));
    } else if axle != [0.0, 0.0] {
        notes.push(format!(
            "the driven axle's midpoint is at ({:?}, {:?}) in `{base}`: the footprint is moved there",
            axle[0], axle[1]
        ));
    }
    match source {
        FootprintSource::Nav2(text) => {
            let fp = crate::ros::parse_footprint(text)
                .map_err(|e| ImportError::new("--footprint", "footprint", text, &e.to_string()))?;
            match fp {
                Footprint::Polygon { vertices_m } => {
                    let v = vertices_m.into_iter().map(shift).collect();
                    let fp = Footprint::polygon(v).map_err(|e| {
                        ImportError::new("--footprint", "footprint", text, &e.to_string())
                    })?;
                    Ok((fp, format!("--footprint in `{base}`")))
                }
                circle => Ok((circle, format!("--footprint in `{base}`"))),
            }
        }
        FootprintSource::Radius(r) => {
            let bad_radius = |e: crate::robot::RobotError| {
                ImportError::new(
                    "--footprint-radius-m",
                    "radius",
                    &format!("{r:?}"),
                    &e.to_string(),
                )
            };
            if axle != [0.0, 0.0] {
                let v = circle_points([0.0, 0.0], *r)
                    .into_iter()
                    .map(shift)
                    .collect();
                let fp = Footprint::polygon(v).map_err(bad_radius)?;
                return Ok((
                    fp,
                    format!("--footprint-radius-m {r:?} about `{base}` (circumscribed 16-gon)"),
                ));
            }
            let fp = Footprint::circle(*r).map_err(bad_radius)?;
            Ok((fp, format!("--footprint-radius-m {r:?}")))
        }
        FootprintSource::UrdfLink(link) => {
            let Some(u) = urdf else {
                return Err(ImportError::new(
                    "--footprint-from-urdf",
                    link,
                    "",
                    "needs --urdf",
                ));
            };
            let (points, circles) = u.footprint_points(base, link)?;
            let src = format!("{}: link `{link}` collision geometry", u.origin);
            if points.is_empty() && circles.len() == 1 {
                let (c, r) = circles[0];
                let c = shift(c);
                if c[0].abs() < 1e-12 && c[1].abs() < 1e-12 {
                    let fp = Footprint::circle(r).map_err(|e| {
                        ImportError::new(&u.origin, link, &format!("{r:?}"), &e.to_string())
                    })?;
                    return Ok((fp, src));
                }
            }
            let mut all: Vec<[f64; 2]> = points.into_iter().map(shift).collect();
            for (c, r) in circles {
                all.extend(circle_points(shift(c), r));
            }
            let hull = convex_hull(all);
            let fp = Footprint::polygon(hull).map_err(|e| {
                ImportError::new(&u.origin, &format!("link `{link}`"), "", &e.to_string())
            })?;
            Ok((fp, format!("{src}, convex hull of its projection")))
        }
    }
}

/// A 16-gon that contains the circle (its edges touch it).
fn circle_points(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = 16;
    let rr = r / (std::f64::consts::PI / n as f64).cos();
    (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            [c[0] + rr * a.cos(), c[1] + rr * a.sin()]
        })
        .collect()
}

/// The convex hull, counter-clockwise (Andrew's monotone chain).
fn convex_hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let chain = |points: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in points {
            while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        h
    };
    let mut lower = chain(&mut p.iter().copied());
    let upper = chain(&mut p.iter().rev().copied());
    lower.extend(upper);
    lower
}

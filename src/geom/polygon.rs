//! Planar polygon predicates shared by obstacle polygons ([`crate::map::PolygonObstacle`]) and
//! robot footprints ([`crate::robot::Footprint`]): validation into a simple counter-clockwise
//! polygon ([`simple_polygon`]), area, convexity, segment intersection, point in polygon,
//! distances and ear-clipping triangulation. Vertices are `[x_m, y_m]`.
//!
//! Validation works relative to a local origin (the lower-left corner of the polygon's bounds):
//! raw world coordinates of 1e9-1e10 m make the shoelace terms ~1e19 m^2 with an ulp of
//! thousands of m^2, which would cancel a real obstacle's area to zero or flip its sign.
//! Differences of nearby coordinates are exact (Sterbenz), so the local polygon is the same
//! bit for bit wherever the scene is placed, and so are the verdicts.

/// Why a vertex list is not a simple polygon.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum PolygonDefect {
    /// Fewer than three vertices remain after dropping exact repeats.
    TooFew {
        /// Distinct vertices left.
        distinct: usize,
        /// Repeated consecutive vertices dropped.
        dropped: usize,
    },
    /// A coordinate is NaN or infinite (index into the input list).
    NonFinite {
        /// Index of the vertex in the input.
        index: usize,
        /// The vertex.
        vertex: [f64; 2],
    },
    /// Two non-adjacent edges touch or cross (edge indices after dropping repeats).
    Crossing(usize, usize),
    /// The area is zero, or too small for its sign to be known in f64 (m^2).
    ZeroArea(f64),
}

/// A validated simple polygon.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SimplePolygon {
    /// The input vertices, counter-clockwise, exact repeats dropped.
    pub vertices: Vec<[f64; 2]>,
    /// How many repeated consecutive vertices (the closing one included) were dropped.
    pub dropped: usize,
    /// The area, computed in the local frame, m^2 (positive).
    pub area: f64,
}

/// Drops exact repeats of the previous vertex, cyclically (a closing vertex equal to the first
/// one is a repeat too). Returns the distinct vertices in order and how many were dropped.
pub(crate) fn drop_repeats(v: Vec<[f64; 2]>) -> (Vec<[f64; 2]>, usize) {
    let n = v.len();
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(n);
    for p in v {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() >= 2 && out.first() == out.last() {
        out.pop();
    }
    let dropped = n - out.len();
    (out, dropped)
}

/// Validates `v` as a simple polygon of either winding: drops exact consecutive repeats, then
/// refuses fewer than three distinct vertices, non-finite coordinates, touching or crossing
/// edges and zero area. Every test runs relative to the lower-left corner of the bounds.
pub(crate) fn simple_polygon(v: Vec<[f64; 2]>) -> Result<SimplePolygon, PolygonDefect> {
    if let Some((index, p)) = v
        .iter()
        .enumerate()
        .find(|(_, p)| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(PolygonDefect::NonFinite { index, vertex: *p });
    }
    let (mut v, dropped) = drop_repeats(v);
    if v.len() < 3 {
        return Err(PolygonDefect::TooFew {
            distinct: v.len(),
            dropped,
        });
    }
    let local = to_local(&v);
    if let Some((i, j)) = first_crossing(&local) {
        return Err(PolygonDefect::Crossing(i, j));
    }
    let (area, bound) = signed_area_and_bound(&local);
    // Coordinates so far apart that their differences overflow are refused too.
    if !(area.is_finite() && bound.is_finite()) || area.abs() <= bound {
        return Err(PolygonDefect::ZeroArea(area));
    }
    if area < 0.0 {
        v.reverse();
    }
    Ok(SimplePolygon {
        vertices: v,
        dropped,
        area: area.abs(),
    })
}

/// The local origin of a polygon: the lower-left corner of its bounds.
pub(crate) fn local_origin(v: &[[f64; 2]]) -> [f64; 2] {
    let b = bounds_of(v);
    [b[0], b[1]]
}

/// The vertices relative to [`local_origin`].
pub(crate) fn to_local(v: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let o = local_origin(v);
    v.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect()
}

/// The shoelace area of `v` relative to its first vertex, and a bound on its rounding error
/// (both m^2): when `|area| <= bound` the sign is not known.
fn signed_area_and_bound(v: &[[f64; 2]]) -> (f64, f64) {
    let n = v.len();
    if n < 3 {
        return (0.0, 0.0);
    }
    let o = v[0];
    let mut sum = 0.0;
    let mut abs = 0.0;
    for i in 1..n - 1 {
        let a = [v[i][0] - o[0], v[i][1] - o[1]];
        let b = [v[i + 1][0] - o[0], v[i + 1][1] - o[1]];
        sum += a[0] * b[1] - b[0] * a[1];
        abs += (a[0] * b[1]).abs() + (b[0] * a[1]).abs();
    }
    (sum / 2.0, (n + 2) as f64 * f64::EPSILON * abs / 2.0)
}

/// `[min_x, min_y, max_x, max_y]` of the vertices.
pub(crate) fn bounds_of(v: &[[f64; 2]]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in v {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    b
}

/// The signed area (positive counter-clockwise), m^2, computed relative to the first vertex so
/// that large coordinates do not cancel it.
pub(crate) fn signed_area(v: &[[f64; 2]]) -> f64 {
    signed_area_and_bound(v).0
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// True when segments `ab` and `cd` touch or cross.
pub(crate) fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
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

/// The first pair of non-adjacent edges (edge `i` runs from vertex `i` to `i + 1`) that touch
/// or cross, if any.
pub(crate) fn first_crossing(v: &[[f64; 2]]) -> Option<(usize, usize)> {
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

/// True when every turn of the counter-clockwise polygon is to the left (or straight).
pub(crate) fn is_convex(v: &[[f64; 2]]) -> bool {
    let n = v.len();
    (0..n).all(|i| orient(v[i], v[(i + 1) % n], v[(i + 2) % n]) >= 0.0)
}

/// Distance from point `p` to segment `ab`, metres.
pub(crate) fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1])
}

/// Distance from `p` to the polygon's boundary, metres.
pub(crate) fn boundary_distance(v: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| point_segment_distance(p, v[i], v[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

/// Point in polygon (boundary counts as inside).
pub(crate) fn contains_point(v: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = v.len();
    let mut inside = false;
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        if orient(a, b, p) == 0.0 && on_segment(a, b, p) {
            return true;
        }
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Ear-clipping triangulation of a simple counter-clockwise polygon (Meisters' two-ears
/// theorem). Returns triangles as vertex triples, counter-clockwise. O(n^3) worst case,
/// which is fine for footprints and obstacle outlines of tens of vertices.
pub(crate) fn triangulate(v: &[[f64; 2]]) -> Vec<[[f64; 2]; 3]> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * v.len() * v.len() + 10 {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let ia = idx[(k + m - 1) % m];
            let ib = idx[k];
            let ic = idx[(k + 1) % m];
            let (a, b, c) = (v[ia], v[ib], v[ic]);
            if orient(a, b, c) <= 0.0 {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                j != ia && j != ib && j != ic && {
                    let p = v[j];
                    orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0
                }
            });
            if blocked {
                continue;
            }
            out.push([a, b, c]);
            idx.remove(k);
            clipped = true;
            break;
        }
        if !clipped {
            // Numerically degenerate remainder (collinear runs): drop a flat vertex.
            let m = idx.len();
            let flat = (0..m)
                .find(|&k| orient(v[idx[(k + m - 1) % m]], v[idx[k]], v[idx[(k + 1) % m]]) == 0.0);
            match flat {
                Some(k) => {
                    idx.remove(k);
                }
                None => break,
            }
        }
    }
    if idx.len() == 3 && orient(v[idx[0]], v[idx[1]], v[idx[2]]) > 0.0 {
        out.push([v[idx[0]], v[idx[1]], v[idx[2]]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_shape_triangulates_into_its_area() {
        let l = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let tris = triangulate(&l);
        assert_eq!(tris.len(), 4);
        let area: f64 = tris.iter().map(|t| signed_area(t)).sum();
        assert!((area - 3.0).abs() < 1e-12, "area {area}");
        assert!(contains_point(&l, [0.5, 1.5]));
        assert!(!contains_point(&l, [1.5, 1.5]));
    }

    #[test]
    fn repeats_are_dropped_cyclically() {
        let a = [1.0, 1.0];
        let (v, n) = drop_repeats(vec![a, a, [2.0, 1.0], [2.0, 2.0], [2.0, 2.0], a, a]);
        assert_eq!((v, n), (vec![a, [2.0, 1.0], [2.0, 2.0]], 4));
        let (v, n) = drop_repeats(vec![a, a, a]);
        assert_eq!((v, n), (vec![a], 2));
        assert_eq!(drop_repeats(Vec::new()), (Vec::new(), 0));
    }

    #[test]
    fn validation_is_the_same_near_zero_and_at_1e10() {
        let wall = [[19.0, 6.0], [19.0, 18.0], [21.0, 18.0], [21.0, 6.0]];
        for shift in [0.0, 1e9, 4_484_378_810.0, 1e10, -1e10] {
            let v: Vec<[f64; 2]> = wall.iter().map(|p| [p[0] + shift, p[1] + shift]).collect();
            let p = simple_polygon(v.clone()).expect("valid wall");
            assert_eq!(p.area, 24.0, "shift {shift}");
            assert_eq!(
                to_local(&p.vertices),
                to_local(&simple_polygon(wall.to_vec()).unwrap().vertices)
            );
            assert!(signed_area(&to_local(&p.vertices)) > 0.0);
            // A collinear triangle has zero area at every shift.
            let flat: Vec<[f64; 2]> = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]
                .iter()
                .map(|p| [p[0] + shift, p[1] + shift])
                .collect();
            assert!(matches!(
                simple_polygon(flat),
                Err(PolygonDefect::ZeroArea(_))
            ));
        }
        assert_eq!(
            simple_polygon(vec![[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]),
            Err(PolygonDefect::TooFew {
                distinct: 2,
                dropped: 2
            })
        );
        assert!(matches!(
            simple_polygon(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonDefect::Crossing(0, 2))
        ));
        // Differences that overflow to infinity are refused, not trusted.
        assert!(simple_polygon(vec![[-1e308, 0.0], [1e308, 0.0], [0.0, 1e308]]).is_err());
        assert!(matches!(
            simple_polygon(vec![[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]]),
            Err(PolygonDefect::NonFinite { index: 1, .. })
        ));
    }
}

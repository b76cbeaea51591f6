//! The checker's own planar geometry: placing, bounding, hulls, slices, triangulation,
//! point and segment distances. It shares no code with the collision module on purpose.

/// Body-frame `part` placed at local `(x, y)` with heading cosine `c` and sine `s`, into `out`.
pub(super) fn place(part: &[[f64; 2]], x: f64, y: f64, c: f64, s: f64, out: &mut Vec<[f64; 2]>) {
    out.clear();
    out.extend(
        part.iter()
            .map(|q| [x + c * q[0] - s * q[1], y + s * q[0] + c * q[1]]),
    );
}

pub(super) fn bbox(v: &[[f64; 2]]) -> [f64; 4] {
    v.iter().fold(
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
    )
}

#[inline]
pub(super) fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// The convex hull, counter-clockwise (Andrew's monotone chain); sorts `pts` in place.
pub(super) fn convex_hull(pts: &mut [[f64; 2]]) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(pts.len() + 1);
    let push = |hull: &mut Vec<[f64; 2]>, start: usize, p: [f64; 2]| {
        while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    };
    for &p in pts.iter() {
        push(&mut hull, 0, p);
    }
    hull.pop();
    let start = hull.len();
    for &p in pts.iter().rev() {
        push(&mut hull, start, p);
    }
    hull.pop();
    if hull.is_empty() && !pts.is_empty() {
        hull.push(pts[0]);
    }
    hull
}

/// The x-extent of the convex polygon `pts` (any vertex order) inside the strip
/// `y0 <= y <= y1`, or `None` when they do not meet.
pub(super) fn slice_x(pts: &[[f64; 2]], y0: f64, y1: f64) -> Option<(f64, f64)> {
    if y0 > y1 {
        return None;
    }
    let mut a = f64::INFINITY;
    let mut b = f64::NEG_INFINITY;
    let n = pts.len();
    for i in 0..n {
        let p = pts[i];
        if p[1] >= y0 && p[1] <= y1 {
            a = a.min(p[0]);
            b = b.max(p[0]);
        }
        if n < 2 {
            continue;
        }
        let q = pts[(i + 1) % n];
        for y in [y0, y1] {
            if (p[1] - y) * (q[1] - y) < 0.0 {
                let x = p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
                a = a.min(x);
                b = b.max(x);
            }
        }
    }
    (a <= b).then_some((a, b))
}

pub(super) fn is_convex_ccw(v: &[[f64; 2]]) -> bool {
    let n = v.len();
    (0..n).all(|i| cross(v[i], v[(i + 1) % n], v[(i + 2) % n]) >= 0.0)
}

pub(super) fn point_in_triangle(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Triangles of a simple counter-clockwise polygon (ear clipping).
pub(super) fn ear_clip(v: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    let mut out = Vec::new();
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&i| {
            let (a, b, c) = (v[idx[(i + n - 1) % n]], v[idx[i]], v[idx[(i + 1) % n]]);
            cross(a, b, c) > 0.0
                && idx.iter().all(|&j| {
                    let p = v[j];
                    p == a || p == b || p == c || !point_in_triangle(p, a, b, c)
                })
        });
        // A simple polygon always has an ear; rounding may hide it: cut the sharpest corner.
        let i = ear.unwrap_or(0);
        out.push(vec![
            v[idx[(i + n - 1) % n]],
            v[idx[i]],
            v[idx[(i + 1) % n]],
        ]);
        idx.remove(i);
    }
    out.push(idx.iter().map(|&i| v[i]).collect());
    out
}

/// Crossing-number test; points on the boundary count as inside.
pub(super) fn point_in_polygon(v: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = v.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if point_segment_distance(p, a, b) == 0.0 {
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

pub(super) fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

pub(super) fn polygon_boundary_distance(v: &[[f64; 2]], p: [f64; 2]) -> f64 {
    (0..v.len())
        .map(|i| point_segment_distance(p, v[i], v[(i + 1) % v.len()]))
        .fold(f64::INFINITY, f64::min)
}

pub(super) fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

pub(super) fn segment_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// True when the convex polygon `p` and the simple polygon `q` come within `grow` of each
/// other (they overlap, or an edge of one passes within `grow` of the other).
pub(super) fn convex_polygon_distance_le(p: &[[f64; 2]], q: &[[f64; 2]], grow: f64) -> bool {
    if point_in_polygon(q, p[0]) || point_in_polygon(p, q[0]) {
        return true;
    }
    let (n, m) = (p.len(), q.len());
    (0..n).any(|i| {
        let (a, b) = (p[i], p[(i + 1) % n]);
        (0..m).any(|j| segment_distance(a, b, q[j], q[(j + 1) % m]) <= grow)
    })
}

//! Exact Euclidean distance transform of blocked cells (Felzenszwalb & Huttenlocher,
//! "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012): for every cell,
//! the distance from its centre to the nearest blocked cell centre, in metres.

/// A distance field on a `width x height` grid of square cells of edge `h_m`, local frame
/// with cell (0, 0) at `[0, h] x [0, h]`.
#[derive(Debug, Clone)]
pub(crate) struct DistanceField {
    pub width: usize,
    pub height: usize,
    pub h_m: f64,
    inv_h: f64,
    /// Distance between cell centres to the nearest blocked cell centre; infinite when no
    /// cell is blocked.
    dist_m: Vec<f32>,
}

const FAR: f64 = 1e20;

fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let p = v[k];
            let s =
                ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k] && k > 0 {
                k -= 1;
                continue;
            }
            if s <= z[k] {
                // k == 0 and the new parabola dominates from -inf: replace it.
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for (q, out) in d.iter_mut().enumerate().take(n) {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f64 - p as f64;
        *out = dq * dq + f[p];
    }
}

impl DistanceField {
    /// Builds the field from a row-major blocked mask (row 0 at the bottom).
    pub fn new(width: usize, height: usize, h_m: f64, blocked: &[bool]) -> Self {
        let n = width * height;
        let mut sq = vec![FAR; n];
        for (s, &b) in sq.iter_mut().zip(blocked) {
            if b {
                *s = 0.0;
            }
        }
        let m = width.max(height);
        let mut f = vec![0.0; m];
        let mut d = vec![0.0; m];
        let mut v = vec![0usize; m];
        let mut z = vec![0.0; m + 1];
        // Columns.
        for col in 0..width {
            for row in 0..height {
                f[row] = sq[row * width + col];
            }
            edt_1d(&f[..height], &mut d[..height], &mut v, &mut z);
            for row in 0..height {
                sq[row * width + col] = d[row];
            }
        }
        // Rows.
        for row in 0..height {
            f[..width].copy_from_slice(&sq[row * width..(row + 1) * width]);
            edt_1d(&f[..width], &mut d[..width], &mut v, &mut z);
            sq[row * width..(row + 1) * width].copy_from_slice(&d[..width]);
        }
        let dist_m = sq
            .iter()
            .map(|&s| {
                if s >= FAR * 0.5 {
                    f32::INFINITY
                } else {
                    (s.sqrt() * h_m) as f32
                }
            })
            .collect();
        DistanceField {
            width,
            height,
            h_m,
            inv_h: 1.0 / h_m,
            dist_m,
        }
    }

    /// The cell-centre distance stored for cell `(col, row)`.
    #[cfg(test)]
    pub fn at(&self, col: usize, row: usize) -> f64 {
        self.dist_m[row * self.width + col] as f64
    }

    /// `(D, |p - c|)` for the cell containing the local point `p` (clamped into the grid),
    /// where D is the stored distance of that cell and c its centre.
    #[inline]
    fn lookup(&self, p: [f64; 2]) -> (f64, f64) {
        let col = ((p[0] * self.inv_h) as isize).clamp(0, self.width as isize - 1) as usize;
        let row = ((p[1] * self.inv_h) as isize).clamp(0, self.height as isize - 1) as usize;
        let cx = (col as f64 + 0.5) * self.h_m;
        let cy = (row as f64 + 0.5) * self.h_m;
        let d = self.dist_m[row * self.width + col] as f64;
        let (dx, dy) = (p[0] - cx, p[1] - cy);
        (d, (dx * dx + dy * dy).sqrt())
    }

    /// A lower bound on the distance from `p` to the union of blocked cell squares:
    /// `D - |p - c| - h / sqrt(2)` (the f32 rounding of D is covered by a 1e-6 relative
    /// slack).
    #[inline]
    pub fn lower_bound_m(&self, p: [f64; 2]) -> f64 {
        let (d, off) = self.lookup(p);
        d * (1.0 - 1e-6) - off - self.h_m * std::f64::consts::FRAC_1_SQRT_2
    }

    /// An upper bound on the distance from `p` to the nearest blocked cell *centre*:
    /// `D + |p - c|`.
    #[inline]
    pub fn upper_bound_to_center_m(&self, p: [f64; 2]) -> f64 {
        let (d, off) = self.lookup(p);
        d * (1.0 + 1e-6) + off
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force_on_a_random_mask() {
        let (w, h) = (37, 23);
        let mut state = 12345u64;
        let blocked: Vec<bool> = (0..w * h)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 33).is_multiple_of(17)
            })
            .collect();
        let field = DistanceField::new(w, h, 0.1, &blocked);
        for row in 0..h {
            for col in 0..w {
                let mut best = f64::INFINITY;
                for r2 in 0..h {
                    for c2 in 0..w {
                        if blocked[r2 * w + c2] {
                            let dx = col as f64 - c2 as f64;
                            let dy = row as f64 - r2 as f64;
                            best = best.min(dx.hypot(dy) * 0.1);
                        }
                    }
                }
                let got = field.at(col, row);
                assert!(
                    (got - best).abs() < 1e-5,
                    "cell ({col},{row}): {got} vs {best}"
                );
            }
        }
    }

    #[test]
    fn empty_mask_is_infinite() {
        let field = DistanceField::new(4, 3, 0.5, &[false; 12]);
        assert!(field.at(2, 1).is_infinite());
        assert!(field.lower_bound_m([1.0, 1.0]).is_infinite());
    }
}

//! Exact Euclidean distance transform of blocked cells: for every cell, the distance from its
//! centre to the nearest blocked cell centre, in metres. Columns by the linear two-scan first
//! phase of Meijster, Roerdink & Hesselink ("A General Algorithm for Computing Distance
//! Transforms in Linear Time", 2000), rows by the lower envelope of parabolas of
//! Felzenszwalb & Huttenlocher ("Distance Transforms of Sampled Functions", Theory of
//! Computing 8, 2012).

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
    /// Phase-1 result kept for local updates: the vertical distance in cells to the nearest
    /// blocked cell of the same column (`u32::MAX` for none; 0 exactly at blocked cells).
    col_cells: Vec<u32>,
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

/// Phase 1 for the columns `c0..c1` (all rows): the vertical distance (in cells) from each
/// cell to the nearest blocked cell of the same column, `u32::MAX` when the column has none,
/// written into `col_cells` (row-major, `w` per row). Each column is independent of the
/// others; the band is swept row by row (a forward and a backward scan per column, as in
/// the first phase of Meijster et al. 2000) so that memory is read in row order. Rows whose
/// stored value changed are flagged in `dirty`. `blocked(col, row)` is read in the forward
/// scan only, before anything is written.
fn column_band(
    col_cells: &mut [u32],
    w: usize,
    h: usize,
    c0: usize,
    c1: usize,
    blocked: impl Fn(usize, usize) -> bool,
    dirty: &mut [bool],
) {
    let bw = c1 - c0;
    if bw == 0 {
        return;
    }
    let mut fwd = vec![0u32; bw * h];
    let mut g = vec![u32::MAX; bw];
    for row in 0..h {
        let out = &mut fwd[row * bw..(row + 1) * bw];
        for (j, (gj, o)) in g.iter_mut().zip(out.iter_mut()).enumerate() {
            *gj = if blocked(c0 + j, row) {
                0
            } else {
                gj.saturating_add(1)
            };
            *o = *gj;
        }
    }
    g.fill(u32::MAX);
    for row in (0..h).rev() {
        let f = &fwd[row * bw..(row + 1) * bw];
        let dst = &mut col_cells[row * w + c0..row * w + c1];
        let mut changed = false;
        for ((gj, &fj), d) in g.iter_mut().zip(f).zip(dst.iter_mut()) {
            *gj = if fj == 0 { 0 } else { gj.saturating_add(1) };
            let v = fj.min(*gj);
            if *d != v {
                *d = v;
                changed = true;
            }
        }
        if changed {
            dirty[row] = true;
        }
    }
}

/// The squared phase-1 distance fed to the row pass.
#[inline]
fn squared(g: u32) -> f64 {
    if g == u32::MAX {
        FAR
    } else {
        let b = g as f64;
        b * b
    }
}

/// The stored metric distance of a squared cell distance.
#[inline]
fn metric(s: f64, h_m: f64) -> f32 {
    if s >= FAR * 0.5 {
        f32::INFINITY
    } else {
        (s.sqrt() * h_m) as f32
    }
}

/// Scratch buffers of the row pass.
struct RowScratch {
    f: Vec<f64>,
    d: Vec<f64>,
    v: Vec<usize>,
    z: Vec<f64>,
}

impl RowScratch {
    fn new(width: usize) -> Self {
        RowScratch {
            f: vec![0.0; width],
            d: vec![0.0; width],
            v: vec![0usize; width],
            z: vec![0.0; width + 1],
        }
    }
}

/// What [`DistanceField::update`] changed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct FieldChange {
    /// Rows whose row pass was re-run.
    pub rows_recomputed: usize,
    /// Cells whose stored distance changed.
    pub cells_changed: usize,
    /// The smallest box `[col0, row0, col1, row1)` holding every changed cell, when any.
    pub changed_box: Option<[usize; 4]>,
}

impl DistanceField {
    /// Builds the field from a row-major blocked mask (row 0 at the bottom).
    pub fn new(width: usize, height: usize, h_m: f64, blocked: &[bool]) -> Self {
        let n = width * height;
        // Columns: for a binary mask the 1-D distance is a forward and a backward scan
        // (the first phase of Meijster et al. 2000).
        let mut col_cells = vec![u32::MAX; n];
        let mut dirty = vec![false; height];
        column_band(
            &mut col_cells,
            width,
            height,
            0,
            width,
            |col, row| blocked[row * width + col],
            &mut dirty,
        );
        let mut field = DistanceField {
            width,
            height,
            h_m,
            inv_h: 1.0 / h_m,
            dist_m: vec![f32::INFINITY; n],
            col_cells,
        };
        // Rows.
        let mut scratch = RowScratch::new(width);
        for row in 0..height {
            field.row_pass(row, &mut scratch);
        }
        field
    }

    /// Runs the row pass (Felzenszwalb & Huttenlocher) of `row` from the stored column
    /// distances; returns the columns whose stored distance changed, as `[first, last]`,
    /// and their number.
    fn row_pass(&mut self, row: usize, s: &mut RowScratch) -> Option<(usize, usize, usize)> {
        let w = self.width;
        for (f, &g) in s.f.iter_mut().zip(&self.col_cells[row * w..(row + 1) * w]) {
            *f = squared(g);
        }
        edt_1d(&s.f, &mut s.d, &mut s.v, &mut s.z);
        let mut changed: Option<(usize, usize, usize)> = None;
        for (col, (out, &sq)) in self.dist_m[row * w..(row + 1) * w]
            .iter_mut()
            .zip(&s.d)
            .enumerate()
        {
            let m = metric(sq, self.h_m);
            if m.to_bits() != out.to_bits() {
                *out = m;
                changed = Some(match changed {
                    None => (col, col, 1),
                    Some((a, _, k)) => (a, col, k + 1),
                });
            }
        }
        changed
    }

    /// The row pass of `row` after column values changed only in the columns `a..b` (`a < b`),
    /// doing work only near them. Exact: with `d(q)` the column distance from q to `a..b`, an
    /// old squared distance `D(q)` (an exact integer) below `d(q)^2` came from a column outside
    /// the band, and every band column contributes at least `d(q)^2` before and after, so
    /// `D(q)` is unchanged. The remaining columns `lo..=hi` are recomputed by the same 1-D
    /// transform over a window around them; a window value `v` at q is the row's true
    /// minimum when no column outside the window can beat it (`v <= m^2`, m the distance
    /// from q to the nearest column outside), and the values are exact integers, so they are
    /// bit-equal to the full pass. Otherwise (or when an old distance is infinite) the whole
    /// row is redone with [`DistanceField::row_pass`].
    fn row_pass_band(
        &mut self,
        row: usize,
        a: usize,
        b: usize,
        s: &mut RowScratch,
    ) -> Option<(usize, usize, usize)> {
        let w = self.width;
        if a >= b || b > w {
            return self.row_pass(row, s);
        }
        let base = row * w;
        let inv = 1.0 / self.h_m;
        // An upper bound on the exact squared cell distance behind each stored f32 value;
        // `None` for an infinite one.
        let ub = |q: usize| {
            let old = self.dist_m[base + q] as f64;
            old.is_finite().then(|| {
                let c = old * inv * (1.0 + 1e-6) + 1e-6;
                c * c
            })
        };
        let mut r2max = 0.0f64;
        for q in a..b {
            match ub(q) {
                Some(u) => r2max = r2max.max(u),
                None => return self.row_pass(row, s),
            }
        }
        // Walk outwards while columns may change. The distance is 1-Lipschitz along the row
        // and d(q) grows by 1 per column, so once `ub(q) < d(q)^2` holds it holds for every
        // column further out: the walk may stop there.
        let mut lo = a;
        while lo > 0 {
            let d = (a - (lo - 1)) as f64;
            match ub(lo - 1) {
                None => return self.row_pass(row, s),
                Some(u) if u >= d * d => {
                    r2max = r2max.max(u);
                    lo -= 1;
                }
                Some(_) => break,
            }
        }
        let mut hi = b - 1;
        while hi + 1 < w {
            let d = (hi + 2 - b) as f64;
            match ub(hi + 1) {
                None => return self.row_pass(row, s),
                Some(u) if u >= d * d => {
                    r2max = r2max.max(u);
                    hi += 1;
                }
                Some(_) => break,
            }
        }
        let r = (r2max.sqrt().ceil() as usize)
            .saturating_add(b - a)
            .saturating_add(2);
        let wl = lo.saturating_sub(r);
        let wr = hi.saturating_add(1).saturating_add(r).min(w);
        if wl == 0 && wr == w {
            return self.row_pass(row, s);
        }
        let n = wr - wl;
        for (f, &g) in s.f[..n]
            .iter_mut()
            .zip(&self.col_cells[base + wl..base + wr])
        {
            *f = squared(g);
        }
        edt_1d(&s.f[..n], &mut s.d[..n], &mut s.v, &mut s.z);
        for q in lo..=hi {
            let left = if wl == 0 {
                f64::INFINITY
            } else {
                (q + 1 - wl) as f64
            };
            let right = if wr == w {
                f64::INFINITY
            } else {
                (wr - q) as f64
            };
            let m = left.min(right);
            if s.d[q - wl] > m * m {
                return self.row_pass(row, s);
            }
        }
        let mut changed: Option<(usize, usize, usize)> = None;
        for q in lo..=hi {
            let m = metric(s.d[q - wl], self.h_m);
            let out = &mut self.dist_m[base + q];
            if m.to_bits() != out.to_bits() {
                *out = m;
                changed = Some(match changed {
                    None => (q, q, 1),
                    Some((x, _, k)) => (x, q, k + 1),
                });
            }
        }
        changed
    }

    /// Whether cell `(col, row)` is blocked.
    #[inline]
    pub fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.col_cells[row * self.width + col] == 0
    }

    /// Re-blocks the cells of the box `[col0, col1) x [row0, row1)` by `blocked(col, row)`
    /// and brings the field to exactly the state [`DistanceField::new`] gives on the new mask.
    ///
    /// Why it is exact: phase 1 is independent per column, so the columns of the box are
    /// re-run in full (from the stored mask outside the box, which `col_cells == 0`
    /// encodes); every other column keeps its phase-1 values, which depend on its own column
    /// only. Phase 2 is independent per row and reads that row's phase-1 values only, so it
    /// is re-run exactly on the rows where some phase-1 value changed (near the box's
    /// columns only, see [`DistanceField::row_pass_band`]); all other rows have
    /// unchanged inputs and keep their outputs. Each pass is the same code as in `new`, so the
    /// stored values are bit-equal to a rebuild.
    pub fn update(
        &mut self,
        col0: usize,
        row0: usize,
        col1: usize,
        row1: usize,
        blocked: impl Fn(usize, usize) -> bool,
    ) -> FieldChange {
        let (w, h) = (self.width, self.height);
        let (col1, row1) = (col1.min(w), row1.min(h));
        let mut dirty = vec![false; h];
        // The band's mask: the new cells inside the box, the stored ones elsewhere.
        let bw = col1.saturating_sub(col0);
        let mut mask = vec![false; bw * h];
        for row in 0..h {
            for (j, m) in mask[row * bw..(row + 1) * bw].iter_mut().enumerate() {
                let col = col0 + j;
                *m = if (row0..row1).contains(&row) {
                    blocked(col, row)
                } else {
                    self.col_cells[row * w + col] == 0
                };
            }
        }
        column_band(
            &mut self.col_cells,
            w,
            h,
            col0,
            col1,
            |col, row| mask[row * bw + col - col0],
            &mut dirty,
        );
        let mut change = FieldChange::default();
        let mut scratch = RowScratch::new(w);
        let mut bx: Option<[usize; 4]> = None;
        for (row, _) in dirty.iter().enumerate().filter(|(_, d)| **d) {
            change.rows_recomputed += 1;
            if let Some((a, b, k)) = self.row_pass_band(row, col0, col1, &mut scratch) {
                change.cells_changed += k;
                bx = Some(match bx {
                    None => [a, row, b + 1, row + 1],
                    Some(q) => [q[0].min(a), q[1].min(row), q[2].max(b + 1), row + 1],
                });
            }
        }
        change.changed_box = bx;
        change
    }

    /// The stored values, row-major (for equality checks against a rebuild).
    pub fn values(&self) -> &[f32] {
        &self.dist_m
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

    fn lcg_mask(w: usize, h: usize, seed: u64, one_in: u64) -> Vec<bool> {
        let mut state = seed;
        (0..w * h)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 33).is_multiple_of(one_in)
            })
            .collect()
    }

    #[test]
    fn local_updates_equal_a_rebuild_bit_for_bit() {
        let (w, h) = (61, 47);
        let mut mask = lcg_mask(w, h, 7, 23);
        let mut field = DistanceField::new(w, h, 0.05, &mask);
        let mut state = 99u64;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        for round in 0..60 {
            let (c0, r0) = (next(w), next(h));
            let (c1, r1) = ((c0 + 1 + next(12)).min(w), (r0 + 1 + next(12)).min(h));
            // Alternate: fill, clear, random.
            let patch = lcg_mask(c1 - c0, r1 - r0, round as u64, 3);
            for row in r0..r1 {
                for col in c0..c1 {
                    mask[row * w + col] = match round % 3 {
                        0 => true,
                        1 => false,
                        _ => patch[(row - r0) * (c1 - c0) + col - c0],
                    };
                }
            }
            let change = field.update(c0, r0, c1, r1, |c, r| mask[r * w + c]);
            let fresh = DistanceField::new(w, h, 0.05, &mask);
            let bits = |f: &DistanceField| f.dist_m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&field), bits(&fresh), "round {round}");
            assert_eq!(field.col_cells, fresh.col_cells, "round {round}");
            assert!(change.rows_recomputed <= h);
        }
        // Clearing everything makes the field infinite, then one cell brings it back.
        field.update(0, 0, w, h, |_, _| false);
        assert!(field.values().iter().all(|v| v.is_infinite()));
        let c = field.update(5, 5, 6, 6, |_, _| true);
        assert_eq!(c.cells_changed, w * h);
        assert!((field.at(0, 0) - 0.05 * 50f64.sqrt()).abs() < 1e-6);
    }

    #[test]
    fn banded_row_updates_on_a_wide_grid_equal_a_rebuild() {
        // Wide rows with obstacles everywhere (finite distances): the banded row pass works
        // on windows much narrower than the row.
        let (w, h) = (420, 36);
        let mut mask = lcg_mask(w, h, 3, 40);
        let mut field = DistanceField::new(w, h, 0.1, &mask);
        let mut state = 5u64;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) as usize) % n
        };
        let mut narrow = 0;
        for round in 0..80 {
            let (c0, r0) = (next(w - 8), next(h - 4));
            let (c1, r1) = (c0 + 1 + next(8), r0 + 1 + next(4));
            for row in r0..r1 {
                for col in c0..c1 {
                    mask[row * w + col] = round % 2 == 0;
                }
            }
            let c = field.update(c0, r0, c1, r1, |c, r| mask[r * w + c]);
            if let Some(b) = c.changed_box {
                narrow += usize::from(b[2] - b[0] < w / 2);
            }
            let fresh = DistanceField::new(w, h, 0.1, &mask);
            let bits = |f: &DistanceField| f.dist_m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&field), bits(&fresh), "round {round}");
        }
        assert!(narrow > 40, "only {narrow} updates stayed local");
    }

    #[test]
    fn empty_mask_is_infinite() {
        let field = DistanceField::new(4, 3, 0.5, &[false; 12]);
        assert!(field.at(2, 1).is_infinite());
        assert!(field.lower_bound_m([1.0, 1.0]).is_infinite());
    }
}

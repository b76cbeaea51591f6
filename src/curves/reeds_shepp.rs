//! Reeds-Shepp curves: shortest paths of curvature at most `1 / radius_m` for a vehicle that
//! drives forwards and in reverse.
//!
//! Entry points: [`reeds_shepp_shortest`], [`reeds_shepp_all`], [`reeds_shepp_length`],
//! [`reeds_shepp_length_bounded`]; normalised, allocation-free forms
//! [`reeds_shepp_length_normalized`] and [`reeds_shepp_visit_normalized`].
//!
//! Reeds & Shepp (1990) proved that a shortest path is one of 48 words in five families,
//! `C|C|C`, `CC|C`, `C|CC` (together `CCC`), `CSC`, `CC_u|C_uC`, `C|C_uC_u|C` (`CCCC`),
//! `C|C_{pi/2}SC`, `CSC_{pi/2}|C`, `C|C_{pi/2}SC_{pi/2}|C` (`CCSC`, `CSCC`, `CCSCC`).
//! Each family is solved in closed form (formulas 8.1-8.11 of the paper) for the `L+` words
//! in the normalised start frame (start at the origin, heading 0, goal `(x, y, phi)` in
//! units of the radius); the other words follow by the paper's three symmetries:
//! time-flip `(x, y, phi) -> (-x, y, -phi)` (every gear reversed), reflection
//! `(x, y, phi) -> (x, -y, -phi)` (left and right swapped), and backwards
//! `(x, y, phi) -> (x cos phi + y sin phi, x sin phi - y cos phi, phi)` (segment order
//! reversed).
//!
//! Speed: the length-only search passes the best length found so far into every formula,
//! which returns as soon as a lower bound (straight part, forced quarter turns, required net
//! heading change, or Euclidean distance) shows that it cannot win; CSC words are tried
//! first because they are shortest for most far-apart queries.

use super::{Curve, Steer, mod_pi, normalized_goal};
use crate::geom::Pose2;

mod formulas;

use formulas::{
    G, lp_rm_l, lp_rm_s_lm_rp, lp_rm_sm_lm, lp_rm_sm_rm, lp_rum_lum_rp, lp_rup_lum_rm, lp_sp_lp,
    lp_sp_lp_lower_bound, lp_sp_rp, lp_sp_rp_lower_bound, pruned,
};

/// Segment directions of a word, up to five; unused slots are `Straight` past `len`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RsShape {
    /// Directions, in driving order.
    pub steers: [Steer; 5],
    /// Number of segments (3, 4 or 5).
    pub len: usize,
}

/// A candidate word: its shape and signed normalised segment values (sign = gear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RsSolution {
    /// Segment directions.
    pub shape: RsShape,
    /// Signed segment lengths in units of the radius (`> 0` forwards, `< 0` reverse).
    pub vals: [f64; 5],
}

impl RsSolution {
    /// Total normalised length (multiply by the radius for metres).
    #[inline]
    pub fn normalized_length(&self) -> f64 {
        self.vals[..self.shape.len].iter().map(|v| v.abs()).sum()
    }

    /// The curve with radius `radius_m`.
    pub fn to_curve(&self, radius_m: f64) -> Curve {
        Curve::from_signed(
            radius_m,
            &self.shape.steers[..self.shape.len],
            &self.vals[..self.shape.len],
            true,
        )
    }
}

use Steer::{Left as L, Right as R, Straight as S};

/// Base `L+` shapes of the formulas.
const LSL: [Steer; 3] = [L, S, L];
const LSR: [Steer; 3] = [L, S, R];
const LRL: [Steer; 3] = [L, R, L];
const LRLR: [Steer; 4] = [L, R, L, R];
const LRSL: [Steer; 4] = [L, R, S, L];
const LRSR: [Steer; 4] = [L, R, S, R];
const LRSLR: [Steer; 5] = [L, R, S, L, R];

/// Receives candidate words during a search.
trait Sink {
    /// The length to beat (candidates longer than this may be skipped).
    fn best(&self) -> f64;
    /// A feasible word with L+-frame shape `steers` and values `vals`, after symmetry.
    fn offer(&mut self, steers: &[Steer], vals: &[f64]);
}

/// The four time-flip/reflection variants of a goal: (goal, time-flipped, reflected).
#[inline]
fn variants(g: G) -> [(G, bool, bool); 4] {
    let tf = G {
        x: -g.x,
        y: g.y,
        phi: -g.phi,
        sp: -g.sp,
        cp: g.cp,
    };
    let rf = G {
        x: g.x,
        y: -g.y,
        phi: -g.phi,
        sp: -g.sp,
        cp: g.cp,
    };
    let both = G {
        x: -g.x,
        y: -g.y,
        phi: g.phi,
        sp: g.sp,
        cp: g.cp,
    };
    [
        (g, false, false),
        (tf, true, false),
        (rf, false, true),
        (both, true, true),
    ]
}

/// Applies the symmetries to a base solution and hands it to the sink.
#[inline]
fn emit<const N: usize>(
    sink: &mut impl Sink,
    base: &[Steer; N],
    vals: [f64; N],
    timeflip: bool,
    reflect: bool,
    backwards: bool,
) {
    let mut st = *base;
    let mut vv = vals;
    if timeflip {
        for v in &mut vv {
            *v = -*v;
        }
    }
    if reflect {
        for s in &mut st {
            *s = s.mirrored();
        }
    }
    if backwards {
        st.reverse();
        vv.reverse();
    }
    sink.offer(&st, &vv);
}

/// Runs every one of the 48 words (subject to the sink's bound) for the normalised goal.
fn search(x: f64, y: f64, phi: f64, sink: &mut impl Sink) {
    let (sp, cp) = phi.sin_cos();
    let need = mod_pi(phi).abs();
    let g = G { x, y, phi, sp, cp };
    let gb = G {
        x: x * cp + y * sp,
        y: x * sp - y * cp,
        phi,
        sp,
        cp,
    };
    let fw = variants(g);
    let bw = variants(gb);
    // CSC: 8 words, solved in order of their lower bounds so that the best is found first
    // and prunes the rest (and the other families).
    let mut lbs = [f64::INFINITY; 8];
    for (k, &(v, _, _)) in fw.iter().enumerate() {
        lbs[2 * k] = lp_sp_lp_lower_bound(v);
        lbs[2 * k + 1] = lp_sp_rp_lower_bound(v, need);
    }
    loop {
        let mut k = 0;
        for i in 1..8 {
            if lbs[i] < lbs[k] {
                k = i;
            }
        }
        if lbs[k] == f64::INFINITY || pruned(lbs[k], sink.best()) {
            break;
        }
        lbs[k] = f64::INFINITY;
        let (v, tf, rf) = fw[k / 2];
        if k % 2 == 0 {
            if let Some(p) = lp_sp_lp(v, need, sink.best()) {
                emit(sink, &LSL, p, tf, rf, false);
            }
        } else if let Some(p) = lp_sp_rp(v, need, sink.best()) {
            emit(sink, &LSR, p, tf, rf, false);
        }
    }
    // CCSC and CSCC: 16 words.
    for &(v, tf, rf) in &fw {
        if let Some(p) = lp_rm_sm_lm(v, need, sink.best()) {
            emit(sink, &LRSL, p, tf, rf, false);
        }
        if let Some(p) = lp_rm_sm_rm(v, need, sink.best()) {
            emit(sink, &LRSR, p, tf, rf, false);
        }
    }
    for &(v, tf, rf) in &bw {
        if let Some(p) = lp_rm_sm_lm(v, need, sink.best()) {
            emit(sink, &LRSL, p, tf, rf, true);
        }
        if let Some(p) = lp_rm_sm_rm(v, need, sink.best()) {
            emit(sink, &LRSR, p, tf, rf, true);
        }
    }
    // CCC: 12 words (C|C|C, C|CC, CC|C) from 8 evaluations.
    for &(v, tf, rf) in &fw {
        if let Some(p) = lp_rm_l(v, need, sink.best()) {
            emit(sink, &LRL, p, tf, rf, false);
        }
    }
    for &(v, tf, rf) in &bw {
        if let Some(p) = lp_rm_l(v, need, sink.best()) {
            emit(sink, &LRL, p, tf, rf, true);
        }
    }
    // CCCC: 8 words.
    for &(v, tf, rf) in &fw {
        if let Some(p) = lp_rup_lum_rm(v, need, sink.best()) {
            emit(sink, &LRLR, p, tf, rf, false);
        }
        if let Some(p) = lp_rum_lum_rp(v, need, sink.best()) {
            emit(sink, &LRLR, p, tf, rf, false);
        }
    }
    // CCSCC: 4 words.
    for &(v, tf, rf) in &fw {
        if let Some(p) = lp_rm_s_lm_rp(v, need, sink.best()) {
            emit(sink, &LRSLR, p, tf, rf, false);
        }
    }
}

fn to_solution(steers: &[Steer], vals: &[f64]) -> RsSolution {
    let mut s = RsSolution {
        shape: RsShape {
            steers: [S; 5],
            len: steers.len().min(5),
        },
        vals: [0.0; 5],
    };
    for (i, (&st, &v)) in steers.iter().zip(vals).take(5).enumerate() {
        s.shape.steers[i] = st;
        s.vals[i] = v;
    }
    s
}

/// Keeps the shortest word (first found on ties).
struct Shortest {
    bound: f64,
    best: Option<RsSolution>,
}

impl Sink for Shortest {
    #[inline]
    fn best(&self) -> f64 {
        self.bound
    }
    #[inline]
    fn offer(&mut self, steers: &[Steer], vals: &[f64]) {
        let len: f64 = vals.iter().map(|v| v.abs()).sum();
        if len < self.bound || (self.best.is_none() && len <= self.bound) {
            self.bound = len;
            self.best = Some(to_solution(steers, vals));
        }
    }
}

/// Keeps only the shortest length.
struct LengthOnly {
    bound: f64,
    found: bool,
}

impl Sink for LengthOnly {
    #[inline]
    fn best(&self) -> f64 {
        self.bound
    }
    #[inline]
    fn offer(&mut self, _steers: &[Steer], vals: &[f64]) {
        let len: f64 = vals.iter().map(|v| v.abs()).sum();
        if len < self.bound || (!self.found && len <= self.bound) {
            self.bound = len;
            self.found = true;
        }
    }
}

/// Visits every feasible word.
struct Visit<F>(F);

impl<F: FnMut(&RsSolution)> Sink for Visit<F> {
    fn best(&self) -> f64 {
        f64::INFINITY
    }
    fn offer(&mut self, steers: &[Steer], vals: &[f64]) {
        (self.0)(&to_solution(steers, vals));
    }
}

/// Calls `f` with every feasible word of the 48 for the normalised goal `(x, y, phi)`
/// (in units of the radius), in a fixed order: CSC, CCSC/CSCC, CCC, CCCC, CCSCC.
/// Allocation-free. A word may appear more than once when two formulas coincide (for
/// example zero-length segments).
pub fn reeds_shepp_visit_normalized(x: f64, y: f64, phi: f64, f: impl FnMut(&RsSolution)) {
    if !(x.is_finite() && y.is_finite() && phi.is_finite()) {
        return;
    }
    search(x, y, phi, &mut Visit(f));
}

/// The shortest word for the normalised goal, if any is at most `bound` long.
pub fn reeds_shepp_shortest_normalized(x: f64, y: f64, phi: f64, bound: f64) -> Option<RsSolution> {
    if !(x.is_finite() && y.is_finite() && phi.is_finite()) || pruned(x.hypot(y), bound) {
        return None;
    }
    let mut sink = Shortest { bound, best: None };
    search(x, y, phi, &mut sink);
    sink.best
}

/// Length of the shortest word for the normalised goal (units of the radius) if it is at
/// most `bound`, else `INFINITY`. Allocation-free.
#[inline]
pub fn reeds_shepp_length_normalized(x: f64, y: f64, phi: f64, bound: f64) -> f64 {
    if !(x.is_finite() && y.is_finite() && phi.is_finite())
        || (bound < f64::INFINITY && pruned((x * x + y * y).sqrt(), bound))
    {
        return f64::INFINITY;
    }
    let mut sink = LengthOnly {
        bound,
        found: false,
    };
    search(x, y, phi, &mut sink);
    if sink.found {
        sink.bound
    } else {
        f64::INFINITY
    }
}

/// The shortest Reeds-Shepp curve from `start` to `goal` with turning radius `radius_m`;
/// `None` only for invalid input (non-finite pose, radius not finite and positive).
pub fn reeds_shepp_shortest(start: &Pose2, goal: &Pose2, radius_m: f64) -> Option<Curve> {
    let [x, y, phi] = normalized_goal(start, goal, radius_m)?;
    reeds_shepp_shortest_normalized(x, y, phi, f64::INFINITY).map(|s| s.to_curve(radius_m))
}

/// Every feasible Reeds-Shepp curve among the 48 words (in the order of
/// [`reeds_shepp_visit_normalized`]); empty only for invalid input.
pub fn reeds_shepp_all(start: &Pose2, goal: &Pose2, radius_m: f64) -> Vec<Curve> {
    let mut out = Vec::new();
    if let Some([x, y, phi]) = normalized_goal(start, goal, radius_m) {
        reeds_shepp_visit_normalized(x, y, phi, |s| out.push(s.to_curve(radius_m)));
    }
    out
}

/// Length of the shortest Reeds-Shepp curve, metres; `INFINITY` for invalid input.
/// Allocation-free.
#[inline]
pub fn reeds_shepp_length(start: &Pose2, goal: &Pose2, radius_m: f64) -> f64 {
    match normalized_goal(start, goal, radius_m) {
        Some([x, y, phi]) => reeds_shepp_length_normalized(x, y, phi, f64::INFINITY) * radius_m,
        None => f64::INFINITY,
    }
}

/// Length of the shortest Reeds-Shepp curve, metres, if it is at most `bound_m`; otherwise
/// (and for invalid input) `INFINITY`. Faster than [`reeds_shepp_length`] when the bound
/// prunes: a search with a good incumbent (A*'s cost to beat) passes it here.
#[inline]
pub fn reeds_shepp_length_bounded(start: &Pose2, goal: &Pose2, radius_m: f64, bound_m: f64) -> f64 {
    if bound_m.is_nan() {
        return f64::INFINITY;
    }
    match normalized_goal(start, goal, radius_m) {
        Some([x, y, phi]) => {
            reeds_shepp_length_normalized(x, y, phi, bound_m / radius_m) * radius_m
        }
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::angle_diff;

    fn goals() -> Vec<[f64; 3]> {
        let mut g = Vec::new();
        for i in -7..=7 {
            for j in -7..=7 {
                for k in 0..13 {
                    g.push([i as f64 * 0.61, j as f64 * 0.53, k as f64 * 0.49 - 3.0]);
                }
            }
        }
        g
    }

    #[test]
    fn every_word_reaches_the_goal() {
        let mut seen = std::collections::BTreeSet::new();
        for g in goals() {
            reeds_shepp_visit_normalized(g[0], g[1], g[2], |s| {
                let c = s.to_curve(1.0);
                let e = c.local_end_pose();
                let dp = (e.x - g[0]).hypot(e.y - g[1]);
                let dh = angle_diff(e.theta, g[2]).abs();
                assert!(dp < 1e-9 && dh < 1e-9, "{} {g:?}: {dp} {dh}", c.word);
                // Word with gears but without zero-length ambiguity: use the shape letters.
                let letters: String = c.segments.iter().map(|s| s.steer.letter()).collect();
                let gears: String = s.vals[..s.shape.len]
                    .iter()
                    .map(|v| {
                        if *v > 1e-9 {
                            '+'
                        } else if *v < -1e-9 {
                            '-'
                        } else {
                            '0'
                        }
                    })
                    .collect();
                seen.insert(format!("{letters}{gears}"));
            });
        }
        // Distinct word patterns with nonzero segments seen on the grid: all 48 families
        // with their gear patterns (CCC yields C|C|C, C|CC and CC|C with both hands).
        let full: Vec<&String> = seen.iter().filter(|w| !w.contains('0')).collect();
        assert!(full.len() >= 48, "only {} patterns: {full:?}", full.len());
    }

    #[test]
    fn fast_length_equals_shortest_word_and_minimum_of_all() {
        for g in goals() {
            let fast = reeds_shepp_length_normalized(g[0], g[1], g[2], f64::INFINITY);
            let mut min = f64::INFINITY;
            reeds_shepp_visit_normalized(g[0], g[1], g[2], |s| {
                min = min.min(s.normalized_length())
            });
            let sh = reeds_shepp_shortest_normalized(g[0], g[1], g[2], f64::INFINITY)
                .map(|s| s.normalized_length())
                .unwrap_or(f64::NAN);
            assert!(
                (fast - min).abs() <= 1e-12 * (1.0 + min),
                "{g:?}: {fast} vs {min}"
            );
            assert!(
                (sh - min).abs() <= 1e-12 * (1.0 + min),
                "{g:?}: {sh} vs {min}"
            );
        }
    }

    #[test]
    fn bounded_length_is_exact_below_the_bound_and_infinite_above() {
        for g in goals().into_iter().step_by(7) {
            let l = reeds_shepp_length_normalized(g[0], g[1], g[2], f64::INFINITY);
            assert_eq!(
                reeds_shepp_length_normalized(g[0], g[1], g[2], l * 1.001),
                l
            );
            assert_eq!(reeds_shepp_length_normalized(g[0], g[1], g[2], l), l);
            assert_eq!(
                reeds_shepp_length_normalized(g[0], g[1], g[2], l * 0.999),
                f64::INFINITY
            );
        }
    }
}

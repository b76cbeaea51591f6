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

use std::f64::consts::{FRAC_PI_2, PI};

use super::{Curve, Steer, mod_pi, normalized_goal};
use crate::geom::Pose2;

/// Tolerance on the sign conditions of the formulas (as in common implementations).
const ZERO: f64 = 10.0 * f64::EPSILON;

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

/// True when a word whose length is at least `lower_bound` cannot beat `best`; the slack
/// absorbs rounding so that a word exactly as long as `best` is never pruned.
#[inline]
fn pruned(lower_bound: f64, best: f64) -> bool {
    lower_bound > best + 1e-12 * (1.0 + best)
}

/// A lower bound on |a| for an angle `a` in [-pi, pi] with cosine `c`: the chord
/// `2 |sin(a / 2)| = sqrt(2 (1 - c))`, slightly reduced to absorb rounding.
#[inline]
fn chord(c: f64) -> f64 {
    (2.0 * (1.0 - c)).max(0.0).sqrt() * (1.0 - 1e-12) - 1e-12
}

/// True when `s`, a sine scaled by `m` (a positive magnitude), is clearly negative: the
/// angle is then clearly inside (-pi, 0), so a sign condition `angle >= 0` fails without an
/// `atan2`. Conservative: doubtful cases are left to the exact test.
#[inline]
fn clearly_negative(s: f64, m: f64) -> bool {
    s < -1e-12 * m
}

/// The goal of one symmetry variant, with its sine and cosine of the heading.
#[derive(Clone, Copy)]
struct G {
    x: f64,
    y: f64,
    phi: f64,
    sp: f64,
    cp: f64,
}

// ---- The base formulas. Each takes the variant goal and the lower-bound context: `need`
// is the least arc sum any path needs (|net heading change|), `best` the length to beat.
// Each returns the signed values, or None when infeasible or provably not shorter.

/// 8.1: L+ S+ L+.
#[inline]
fn lp_sp_lp(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
    let xi = g.x - g.sp;
    let eta = g.y - 1.0 + g.cp;
    let u2 = xi * xi + eta * eta;
    let u = u2.sqrt();
    if pruned(u + need, best) {
        return None;
    }
    // t = angle(xi, eta) >= 0 needs eta >= 0; v = phi - t >= 0 needs sin(phi - t) >= 0.
    let m = xi.abs() + eta.abs();
    if clearly_negative(eta, m) || clearly_negative(g.sp * xi - g.cp * eta, m) {
        return None;
    }
    let t = eta.atan2(xi);
    if t >= -ZERO {
        let v = mod_pi(g.phi - t);
        if v >= -ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

/// A lower bound on the length of L+ S+ L+ (`INFINITY` when clearly infeasible), from a
/// square root only: both arcs lie in [0, pi] and add up to phi (mod 2 pi).
#[inline]
fn lp_sp_lp_lower_bound(g: G) -> f64 {
    let xi = g.x - g.sp;
    let eta = g.y - 1.0 + g.cp;
    let m = xi.abs() + eta.abs();
    if clearly_negative(eta, m) || clearly_negative(g.sp * xi - g.cp * eta, m) {
        return f64::INFINITY;
    }
    (xi * xi + eta * eta).sqrt() + super::mod_two_pi(g.phi)
}

/// A lower bound on the length of L+ S+ R+ (`INFINITY` when infeasible).
#[inline]
fn lp_sp_rp_lower_bound(g: G, need: f64) -> f64 {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let u1sq = xi * xi + eta * eta;
    if u1sq < 4.0 {
        return f64::INFINITY;
    }
    (u1sq - 4.0).sqrt() + need
}

/// 8.2: L+ S+ R+.
#[inline]
fn lp_sp_rp(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let u1sq = xi * xi + eta * eta;
    if u1sq < 4.0 {
        return None;
    }
    let u = (u1sq - 4.0).sqrt();
    if pruned(u + need, best) {
        return None;
    }
    // angle(xi, eta) + atan2(2, u), as one atan2 of the rotated vector (X, Y).
    let (bx, by) = (u * xi - 2.0 * eta, 2.0 * xi + u * eta);
    let m = bx.abs() + by.abs();
    if clearly_negative(by, m) || clearly_negative(by * g.cp - bx * g.sp, m) {
        return None;
    }
    let t = mod_pi(by.atan2(bx));
    let v = mod_pi(t - g.phi);
    if t >= -ZERO && v >= -ZERO {
        Some([t, u, v])
    } else {
        None
    }
}

/// 8.3/8.4: L+ R- L (the last arc of either gear): C|C|C and C|CC.
#[inline]
fn lp_rm_l(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
    let xi = g.x - g.sp;
    let eta = g.y - 1.0 + g.cp;
    let u1sq = xi * xi + eta * eta;
    if u1sq > 16.0 {
        return None;
    }
    let u1 = u1sq.sqrt();
    if u1 > 1e-9 {
        // Algebraic lower bound before any asin/atan2: with theta = angle(xi, eta) and
        // sin(u/2) = -u1/4, t = theta + u/2 + pi and v = phi - t + u have known cosines;
        // |u| >= u1/2 and each arc is at least its chord.
        let (c_th, s_th) = (xi / u1, eta / u1);
        let s_h = -0.25 * u1;
        let c_h = (1.0 - u1sq / 16.0).max(0.0).sqrt();
        let ct = -(c_th * c_h - s_th * s_h);
        let st = -(s_th * c_h + c_th * s_h);
        if clearly_negative(st, 1.0) {
            return None; // t >= 0 fails
        }
        let (cu, su) = (1.0 - u1sq / 8.0, 2.0 * s_h * c_h);
        let (c_pt, s_pt) = (g.cp * ct + g.sp * st, g.sp * ct - g.cp * st);
        let cv = c_pt * cu - s_pt * su;
        if pruned(0.5 * u1 + chord(ct) + chord(cv), best) {
            return None;
        }
    }
    let u = -2.0 * (0.25 * u1).min(1.0).asin();
    // Heading: t + |u| + v = phi (mod 2 pi), so t + |v| >= |phi - |u|| (mod 2 pi).
    let _ = need;
    if pruned(-u + mod_pi(g.phi + u).abs(), best) {
        return None;
    }
    let theta = eta.atan2(xi);
    let t = mod_pi(theta + 0.5 * u + PI);
    let v = mod_pi(g.phi - t + u);
    if t >= -ZERO && u <= ZERO {
        Some([t, u, v])
    } else {
        None
    }
}

/// The last two parameters of the CCCC formulas (Reeds & Shepp's tau and omega).
#[inline]
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod_pi(u - v);
    let (su, cu) = u.sin_cos();
    let (sd, cd) = delta.sin_cos();
    let a = su - sd;
    let b = cu - cd - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (cd - v.cos() - cu) + 3.0;
    let tau = if t2 < 0.0 {
        mod_pi(t1 + PI)
    } else {
        mod_pi(t1)
    };
    let omega = mod_pi(tau - u + v - phi);
    (tau, omega)
}

/// 8.7: L+ R+ L- R- (CC_u|C_uC).
#[inline]
fn lp_rup_lum_rm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let rho = 0.25 * (2.0 + (xi * xi + eta * eta).sqrt());
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    if pruned((2.0 * u).max(need), best) {
        return None;
    }
    let (t, v) = tau_omega(u, -u, xi, eta, g.phi);
    if t >= -ZERO && v <= ZERO {
        Some([t, u, -u, v])
    } else {
        None
    }
}

/// 8.8: L+ R- L- R+ (C|C_uC_u|C).
#[inline]
fn lp_rum_lum_rp(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -FRAC_PI_2 || pruned((-2.0 * u).max(need), best) {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, g.phi);
    if t >= -ZERO && v >= -ZERO {
        Some([t, u, u, v])
    } else {
        None
    }
}

/// 8.9: L+ R-(pi/2) S- L- (C|C_{pi/2}SC).
#[inline]
fn lp_rm_sm_lm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
    let xi = g.x - g.sp;
    let eta = g.y - 1.0 + g.cp;
    let rho2 = xi * xi + eta * eta;
    if rho2 < 4.0 {
        return None;
    }
    let r = (rho2 - 4.0).sqrt();
    let u = 2.0 - r;
    // Heading: t + pi/2 - |v| = phi (mod 2 pi), so t + |v| >= |phi - pi/2| (mod 2 pi).
    let _ = need;
    if pruned(-u + FRAC_PI_2 + mod_pi(g.phi - FRAC_PI_2).abs(), best) {
        return None;
    }
    // angle(xi, eta) + atan2(r, -2), as one atan2 of the rotated vector (X, Y).
    let (bx, by) = (-2.0 * xi - r * eta, r * xi - 2.0 * eta);
    let m = bx.abs() + by.abs();
    // t >= 0 needs Y >= 0; v = phi - pi/2 - t <= 0 needs cos(phi - t) >= 0.
    if clearly_negative(by, m) || clearly_negative(g.cp * bx + g.sp * by, m) {
        return None;
    }
    // |(X, Y)| = rho2: cos t = X / rho2, cos v = sin(phi - t); arcs are at least chords.
    let (ct, st) = (bx / rho2, by / rho2);
    if pruned(
        -u + FRAC_PI_2 + chord(ct) + chord(g.sp * ct - g.cp * st),
        best,
    ) {
        return None;
    }
    let t = mod_pi(by.atan2(bx));
    let v = mod_pi(g.phi - FRAC_PI_2 - t);
    if t >= -ZERO && u <= ZERO && v <= ZERO {
        Some([t, -FRAC_PI_2, u, v])
    } else {
        None
    }
}

/// 8.10: L+ R-(pi/2) S- R- (C|C_{pi/2}SC).
#[inline]
fn lp_rm_sm_rm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let rho2 = xi * xi + eta * eta;
    if rho2 < 4.0 {
        return None;
    }
    let rho = rho2.sqrt();
    let u = 2.0 - rho;
    // Heading: t + pi/2 + |v| = phi (mod 2 pi) with all three turns counted positive, so
    // the arcs add up to pi/2 + (phi - pi/2 mod 2 pi), up to the sign tolerance.
    let _ = need;
    if pruned(
        -u + FRAC_PI_2 + super::mod_two_pi(g.phi - FRAC_PI_2) - 4.0 * ZERO,
        best,
    ) {
        return None;
    }
    // The straight runs parallel to the line of centres, so t = angle(xi, eta) + pi/2
    // = angle(-eta, xi). t >= 0 needs xi >= 0; v = t + pi/2 - phi <= 0 needs
    // cos(t - phi) <= 0.
    let m = xi.abs() + eta.abs();
    if clearly_negative(xi, m) || clearly_negative(eta * g.cp - xi * g.sp, m) {
        return None;
    }
    let t = mod_pi(eta.atan2(xi) + FRAC_PI_2);
    let v = mod_pi(t + FRAC_PI_2 - g.phi);
    if t >= -ZERO && u <= ZERO && v <= ZERO {
        Some([t, -FRAC_PI_2, u, v])
    } else {
        None
    }
}

/// 8.11: L+ R-(pi/2) S- L-(pi/2) R+ (C|C_{pi/2}SC_{pi/2}|C).
#[inline]
fn lp_rm_s_lm_rp(g: G, need: f64, best: f64) -> Option<[f64; 5]> {
    let xi = g.x + g.sp;
    let eta = g.y - 1.0 - g.cp;
    let rho2 = xi * xi + eta * eta;
    if rho2 < 4.0 {
        return None;
    }
    let u = 4.0 - (rho2 - 4.0).sqrt();
    // Heading: t - v = phi (mod 2 pi), so t + v >= |phi| (mod 2 pi), plus two quarter turns.
    if u > ZERO || pruned(-u + PI + need, best) {
        return None;
    }
    let (bx, by) = (-2.0 * xi + (u - 4.0) * eta, (4.0 - u) * xi - 2.0 * eta);
    let m = bx.abs() + by.abs();
    if clearly_negative(by, m) || clearly_negative(by * g.cp - bx * g.sp, m) {
        return None;
    }
    let t = mod_pi(by.atan2(bx));
    let v = mod_pi(t - g.phi);
    if t >= -ZERO && v >= -ZERO {
        Some([t, -FRAC_PI_2, u, -FRAC_PI_2, v])
    } else {
        None
    }
}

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

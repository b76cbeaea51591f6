//! The closed-form Reeds-Shepp formulas (8.1-8.11 of Reeds & Shepp 1990) for the `L+` words
//! in the normalised start frame, each with the lower bounds that let the length-only search
//! skip it; the search over the symmetries and the public entry points are in the parent.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::curves::{mod_pi, mod_two_pi};

/// Tolerance on the sign conditions of the formulas (as in common implementations).
const ZERO: f64 = 10.0 * f64::EPSILON;

/// True when a word whose length is at least `lower_bound` cannot beat `best`; the slack
/// absorbs rounding so that a word exactly as long as `best` is never pruned.
#[inline]
pub(super) fn pruned(lower_bound: f64, best: f64) -> bool {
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
pub(super) struct G {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) phi: f64,
    pub(super) sp: f64,
    pub(super) cp: f64,
}

// ---- The base formulas. Each takes the variant goal and the lower-bound context: `need`
// is the least arc sum any path needs (|net heading change|), `best` the length to beat.
// Each returns the signed values, or None when infeasible or provably not shorter.

/// 8.1: L+ S+ L+.
#[inline]
pub(super) fn lp_sp_lp(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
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
pub(super) fn lp_sp_lp_lower_bound(g: G) -> f64 {
    let xi = g.x - g.sp;
    let eta = g.y - 1.0 + g.cp;
    let m = xi.abs() + eta.abs();
    if clearly_negative(eta, m) || clearly_negative(g.sp * xi - g.cp * eta, m) {
        return f64::INFINITY;
    }
    (xi * xi + eta * eta).sqrt() + mod_two_pi(g.phi)
}

/// A lower bound on the length of L+ S+ R+ (`INFINITY` when infeasible).
#[inline]
pub(super) fn lp_sp_rp_lower_bound(g: G, need: f64) -> f64 {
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
pub(super) fn lp_sp_rp(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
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
pub(super) fn lp_rm_l(g: G, need: f64, best: f64) -> Option<[f64; 3]> {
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
pub(super) fn lp_rup_lum_rm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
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
pub(super) fn lp_rum_lum_rp(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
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
pub(super) fn lp_rm_sm_lm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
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
pub(super) fn lp_rm_sm_rm(g: G, need: f64, best: f64) -> Option<[f64; 4]> {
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
        -u + FRAC_PI_2 + mod_two_pi(g.phi - FRAC_PI_2) - 4.0 * ZERO,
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
pub(super) fn lp_rm_s_lm_rp(g: G, need: f64, best: f64) -> Option<[f64; 5]> {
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

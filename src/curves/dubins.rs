//! Dubins curves: shortest forward-only paths of curvature at most `1 / radius_m`.
//!
//! Entry points: [`dubins_shortest`], [`dubins_all`], [`dubins_length`], and the
//! allocation-free [`dubins_words`] for callers that want every word's length.
//!
//! Dubins (1957) proved that a shortest path is one of six words: `CSC` (`LSL`, `LSR`,
//! `RSL`, `RSR`) or `CCC` (`RLR`, `LRL`), with arcs of the minimum radius. The closed forms
//! below follow the tangent-line construction (as classified by Shkel & Lumelsky 2001),
//! written in the normalised start frame: start at the origin with heading 0, goal at
//! `(x, y, phi)` with lengths in units of the radius. `R..` words are the mirror images of
//! `L..` words (reflect `y` and `phi`). For `CCC` only the solution with a middle arc longer
//! than pi is returned: the other one is never shortest.

use std::f64::consts::PI;

use super::{Curve, SNAP_RAD, Steer, mod_pi, mod_two_pi, normalized_goal};
use crate::geom::Pose2;

/// The six Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, straight, right.
    Rsr,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

impl DubinsWord {
    /// All six, in the order `LSL, LSR, RSL, RSR, RLR, LRL`.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::Lsl,
        DubinsWord::Lsr,
        DubinsWord::Rsl,
        DubinsWord::Rsr,
        DubinsWord::Rlr,
        DubinsWord::Lrl,
    ];

    /// The segment directions.
    pub fn steers(self) -> [Steer; 3] {
        use Steer::{Left as L, Right as R, Straight as S};
        match self {
            DubinsWord::Lsl => [L, S, L],
            DubinsWord::Lsr => [L, S, R],
            DubinsWord::Rsl => [R, S, L],
            DubinsWord::Rsr => [R, S, R],
            DubinsWord::Rlr => [R, L, R],
            DubinsWord::Lrl => [L, R, L],
        }
    }

    /// The word as three letters, e.g. `"LSL"`.
    pub fn name(self) -> &'static str {
        match self {
            DubinsWord::Lsl => "LSL",
            DubinsWord::Lsr => "LSR",
            DubinsWord::Rsl => "RSL",
            DubinsWord::Rsr => "RSR",
            DubinsWord::Rlr => "RLR",
            DubinsWord::Lrl => "LRL",
        }
    }

    fn mirrored(self) -> DubinsWord {
        match self {
            DubinsWord::Lsl => DubinsWord::Rsr,
            DubinsWord::Lsr => DubinsWord::Rsl,
            DubinsWord::Rsl => DubinsWord::Lsr,
            DubinsWord::Rsr => DubinsWord::Lsl,
            DubinsWord::Rlr => DubinsWord::Lrl,
            DubinsWord::Lrl => DubinsWord::Rlr,
        }
    }
}

/// One feasible word with its three normalised segment lengths (units of the radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DubinsSolution {
    /// Which word.
    pub word: DubinsWord,
    /// Segment lengths divided by the radius (arc angles in radians for arcs), all >= 0.
    pub params: [f64; 3],
}

impl DubinsSolution {
    /// Total normalised length (multiply by the radius for metres).
    #[inline]
    pub fn normalized_length(&self) -> f64 {
        self.params[0] + self.params[1] + self.params[2]
    }

    /// The curve with radius `radius_m`.
    pub fn to_curve(&self, radius_m: f64) -> Curve {
        Curve::from_signed(radius_m, &self.word.steers(), &self.params, false)
    }
}

/// The three `L`-first words of the normalised goal `(x, y, phi)` with `sp = sin phi`,
/// `cp = cos phi`: `[LSL, LSR, LRL]`, `None` where infeasible.
#[inline]
fn left_words(x: f64, y: f64, phi: f64, sp: f64, cp: f64) -> [Option<[f64; 3]>; 3] {
    // Start left circle centre (0, 1) to goal left circle centre (x - sp, y + cp).
    let ax = x - sp;
    let ay = y + cp - 1.0;
    let a2 = ax * ax + ay * ay;
    let lsl = if y.abs() <= SNAP_RAD && mod_pi(phi).abs() <= SNAP_RAD && x >= 0.0 {
        // Goal straight ahead up to rounding: the straight line ends within SNAP_RAD radii
        // of it, where the exact word would loop around (arcs of 2 pi - tiny).
        [0.0, x, 0.0]
    } else {
        let t = mod_two_pi(ay.atan2(ax));
        [t, a2.sqrt(), mod_two_pi(phi - t)]
    };
    // Start left circle centre (0, 1) to goal right circle centre (x + sp, y - cp).
    let bx = x + sp;
    let by = y - cp - 1.0;
    let b2 = bx * bx + by * by;
    let lsr = if b2 >= 4.0 {
        let u = (b2 - 4.0).sqrt();
        // angle(b) + atan2(2, u) as one atan2 of the rotated vector.
        let t = mod_two_pi((2.0 * bx + u * by).atan2(u * bx - 2.0 * by));
        Some([t, u, mod_two_pi(t - phi)])
    } else {
        None
    };
    let lrl = if a2 <= 16.0 {
        Some(lrl(ax, ay, a2, phi))
    } else {
        None
    };
    [Some(lsl), lsr, lrl]
}

/// The arc sum of LSL for the centre vector `a = (ax, ay)` and goal heading `P` (in
/// `[0, 2 pi)`, with `(cp, sp)` its cosine and sine), without an `atan2`: the arcs add up
/// to `P` when the first arc's angle `t = angle(a)` does not exceed `P`, else `P + 2 pi`.
/// `None` when the comparison is too close to call (then the caller uses `atan2`, whose
/// snapping rules decide).
#[inline]
fn same_side_arcs(ax: f64, ay: f64, cp: f64, sp: f64, p: f64) -> Option<f64> {
    let m = ax.abs() + ay.abs();
    let cross = ax * sp - ay * cp; // |a| sin(P - t)
    let tol = 1e-9 * m;
    if ay.abs() <= tol || sp.abs() <= 1e-9 || cross.abs() <= tol {
        return None;
    }
    let (lower_a, lower_p) = (ay > 0.0, sp > 0.0); // angle in (0, pi)
    let t_below_p = if lower_a == lower_p {
        cross > 0.0
    } else {
        lower_a
    };
    Some(if t_below_p { p } else { p + 2.0 * PI })
}

/// LRL for the centre vector `(ax, ay)` (squared length `a2 <= 16`) between the start's and
/// the goal's left circles.
#[inline]
fn lrl(ax: f64, ay: f64, a2: f64, phi: f64) -> [f64; 3] {
    // Triangle of centres with sides 2, 2, |a|: gamma is the angle at the middle centre,
    // which lies to the left of the line of the outer centres.
    let gamma = (1.0 - a2 / 8.0).clamp(-1.0, 1.0).acos();
    let u = 2.0 * PI - gamma;
    let t = mod_two_pi(ay.atan2(ax) + 0.5 * (PI - gamma) + 0.5 * PI);
    [t, u, mod_two_pi(phi - t + u)]
}

/// Every feasible Dubins word of the normalised goal `(x, y, phi)`, in [`DubinsWord::ALL`]
/// order with infeasible words as `None`. Allocation-free.
pub fn dubins_words(x: f64, y: f64, phi: f64) -> [Option<DubinsSolution>; 6] {
    let (sp, cp) = phi.sin_cos();
    let l = left_words(x, y, phi, sp, cp);
    // Mirror image: reflect y and phi, then swap L and R in the answers.
    let r = left_words(x, -y, -phi, -sp, cp);
    let mk =
        |w: DubinsWord, p: Option<[f64; 3]>| p.map(|params| DubinsSolution { word: w, params });
    [
        mk(DubinsWord::Lsl, l[0]),
        mk(DubinsWord::Lsr, l[1]),
        mk(DubinsWord::Lsr.mirrored(), r[1]),
        mk(DubinsWord::Lsl.mirrored(), r[0]),
        mk(DubinsWord::Lrl.mirrored(), r[2]),
        mk(DubinsWord::Lrl, l[2]),
    ]
}

/// The shortest of the six words of the normalised goal (first in [`DubinsWord::ALL`] order
/// on ties).
pub fn dubins_shortest_normalized(x: f64, y: f64, phi: f64) -> Option<DubinsSolution> {
    let mut best: Option<DubinsSolution> = None;
    for s in dubins_words(x, y, phi).into_iter().flatten() {
        if best.is_none_or(|b| s.normalized_length() < b.normalized_length()) {
            best = Some(s);
        }
    }
    best
}

/// Length of the shortest Dubins path of the normalised goal, in units of the radius.
/// Allocation-free. Each CSC word first gets a lower bound from square roots only (its
/// straight part plus the least turning it needs); the words are then solved in order of
/// their bounds, and solving stops when no bound can beat the best length found, so most
/// queries need one or two `atan2`. CCC words (at least pi long) are solved only when the
/// best CSC word is longer than pi and the circles are close enough.
#[inline]
pub fn dubins_length_normalized(x: f64, y: f64, phi: f64) -> f64 {
    let (sp, cp) = phi.sin_cos();
    let need = mod_pi(phi).abs();
    if y.abs() <= SNAP_RAD && need <= SNAP_RAD && x >= 0.0 {
        return x; // straight ahead (see left_words)
    }
    // Hand 0: L-first words; hand 1: the mirror image (y -> -y, phi -> -phi).
    let hands = [(y, phi, sp), (-y, -phi, -sp)];
    // Same-side words (LSL, RSR): centre vector a, arcs sum to P or P + 2 pi.
    let mut a = [(0.0, 0.0, 0.0); 2];
    // Opposite-side words (LSR, RSL): centre vector b with |b| >= 2.
    let mut b = [(0.0, 0.0, 0.0); 2];
    // Lower bounds: [LSL, RSR, LSR, RSL].
    let mut lb = [f64::INFINITY; 4];
    // Whether lb[i] is already the exact length.
    let mut exact = [false; 4];
    for (h, &(yh, ph, sph)) in hands.iter().enumerate() {
        let ax = x - sph;
        let ay = yh + cp - 1.0;
        let u = (ax * ax + ay * ay).sqrt();
        a[h] = (ax, ay, u);
        let p = mod_two_pi(ph);
        match same_side_arcs(ax, ay, cp, sph, p) {
            Some(arcs) => {
                lb[h] = u + arcs;
                exact[h] = true;
            }
            None => lb[h] = u + p,
        }
        let bx = x + sph;
        let by = yh - cp - 1.0;
        let b2 = bx * bx + by * by;
        if b2 >= 4.0 {
            let u = (b2 - 4.0).sqrt();
            b[h] = (bx, by, u);
            lb[2 + h] = u + need;
        }
    }
    let mut best = f64::INFINITY;
    loop {
        let mut k = 0;
        for i in 1..4 {
            if lb[i] < lb[k] {
                k = i;
            }
        }
        if lb[k] >= best || lb[k].is_nan() {
            break;
        }
        let ph = hands[k % 2].1;
        let len = if exact[k] {
            lb[k]
        } else if k < 2 {
            let (ax, ay, u) = a[k];
            let t = mod_two_pi(ay.atan2(ax));
            t + u + mod_two_pi(ph - t)
        } else {
            let (bx, by, u) = b[k - 2];
            let t = mod_two_pi((2.0 * bx + u * by).atan2(u * bx - 2.0 * by));
            t + u + mod_two_pi(t - ph)
        };
        lb[k] = f64::INFINITY;
        best = best.min(len);
    }
    // A CCC word is at least pi long (its middle arc exceeds pi).
    if best > PI {
        for (h, &(_, ph, _)) in hands.iter().enumerate() {
            let (ax, ay, u) = a[h];
            // Middle arc 2 pi - gamma with gamma = 2 asin(u / 4) <= pi u / 4.
            if u <= 4.0 && 2.0 * PI - 0.25 * PI * u < best {
                let [t, m, v] = lrl(ax, ay, u * u, ph);
                best = best.min(t + m + v);
            }
        }
    }
    best
}

/// The shortest Dubins curve from `start` to `goal` with turning radius `radius_m`; `None`
/// only for invalid input (non-finite pose, radius not finite and positive).
pub fn dubins_shortest(start: &Pose2, goal: &Pose2, radius_m: f64) -> Option<Curve> {
    let [x, y, phi] = normalized_goal(start, goal, radius_m)?;
    dubins_shortest_normalized(x, y, phi).map(|s| s.to_curve(radius_m))
}

/// Every feasible Dubins curve (at most six, in [`DubinsWord::ALL`] order); empty only for
/// invalid input.
pub fn dubins_all(start: &Pose2, goal: &Pose2, radius_m: f64) -> Vec<Curve> {
    let Some([x, y, phi]) = normalized_goal(start, goal, radius_m) else {
        return Vec::new();
    };
    dubins_words(x, y, phi)
        .into_iter()
        .flatten()
        .map(|s| s.to_curve(radius_m))
        .collect()
}

/// Length of the shortest Dubins curve, metres; `INFINITY` for invalid input.
/// Allocation-free.
#[inline]
pub fn dubins_length(start: &Pose2, goal: &Pose2, radius_m: f64) -> f64 {
    match normalized_goal(start, goal, radius_m) {
        Some([x, y, phi]) => dubins_length_normalized(x, y, phi) * radius_m,
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end_error(sol: &DubinsSolution, goal: [f64; 3]) -> (f64, f64) {
        let e = sol.to_curve(1.0).local_end_pose();
        (
            (e.x - goal[0]).hypot(e.y - goal[1]),
            crate::geom::angle_diff(e.theta, goal[2]).abs(),
        )
    }

    #[test]
    fn every_word_reaches_the_goal_on_a_grid() {
        let mut counts = [0usize; 6];
        for i in -6..=6 {
            for j in -6..=6 {
                for k in 0..12 {
                    let g = [i as f64 * 0.7, j as f64 * 0.6, k as f64 * 0.5 - 3.0];
                    for (w, s) in dubins_words(g[0], g[1], g[2]).iter().enumerate() {
                        if let Some(s) = s {
                            counts[w] += 1;
                            let (dp, dh) = end_error(s, g);
                            assert!(dp < 1e-9 && dh < 1e-9, "{:?} {g:?}: {dp} {dh}", s.word);
                            assert!(s.params.iter().all(|p| *p >= 0.0));
                        }
                    }
                }
            }
        }
        assert!(counts.iter().all(|&c| c > 100), "{counts:?}");
    }

    #[test]
    fn fast_length_equals_shortest_word() {
        for i in -8..=8 {
            for j in -8..=8 {
                for k in 0..9 {
                    let g = [i as f64 * 0.45, j as f64 * 0.35, k as f64 * 0.7 - 3.1];
                    let a = dubins_length_normalized(g[0], g[1], g[2]);
                    let b = dubins_shortest_normalized(g[0], g[1], g[2])
                        .map(|s| s.normalized_length())
                        .unwrap_or(f64::NAN);
                    assert!((a - b).abs() <= 1e-12 * (1.0 + b), "{g:?}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn straight_ahead_is_a_straight_line() {
        let c = dubins_shortest(
            &Pose2::new(1.0, 2.0, 0.5),
            &Pose2::new(1.0 + 3.0 * 0.5f64.cos(), 2.0 + 3.0 * 0.5f64.sin(), 0.5),
            2.0,
        );
        let c = c.expect("valid input");
        assert!((c.length_m() - 3.0).abs() < 1e-12);
        assert_eq!(c.word, "LSL");
    }

    #[test]
    fn invalid_input_gives_none_and_infinity() {
        let p = Pose2::default();
        assert!(dubins_shortest(&p, &p, 0.0).is_none());
        assert!(dubins_all(&p, &Pose2::new(f64::NAN, 0.0, 0.0), 1.0).is_empty());
        assert_eq!(dubins_length(&p, &p, -1.0), f64::INFINITY);
        assert_eq!(
            dubins_length(&p, &Pose2::new(0.0, f64::INFINITY, 0.0), 1.0),
            f64::INFINITY
        );
    }
}

//! The project's Dubins curves against an independent implementation, the `dubins_paths`
//! crate: 10,000 seeded random queries plus edge cases; lengths equal to 1e-9 relative
//! (either word where the shortest is tied), and every one of the six words agrees where
//! both find it feasible.

use std::f64::consts::PI;

use dubins_paths::PathType;
use dubins_paths::f64::{DubinsPath, PosRot};
use kinoplan::Pose2;
use kinoplan::curves::dubins::{DubinsWord, dubins_words};
use kinoplan::curves::{dubins_length, dubins_shortest};

/// SplitMix64: a small seeded generator, so the panel is the same on every machine.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

fn peer_length(a: &Pose2, b: &Pose2, r: f64) -> f64 {
    let q0 = PosRot::from_floats(a.x, a.y, a.theta);
    let q1 = PosRot::from_floats(b.x, b.y, b.theta);
    DubinsPath::shortest_from(q0, q1, r)
        .map(|p| p.length())
        .unwrap_or(f64::INFINITY)
}

fn peer_type(w: DubinsWord) -> PathType {
    match w {
        DubinsWord::Lsl => PathType::LSL,
        DubinsWord::Lsr => PathType::LSR,
        DubinsWord::Rsl => PathType::RSL,
        DubinsWord::Rsr => PathType::RSR,
        DubinsWord::Rlr => PathType::RLR,
        DubinsWord::Lrl => PathType::LRL,
    }
}

fn agree(a: f64, b: f64, r: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.max(b) + 1e-12 * r
}

#[test]
fn ten_thousand_random_queries_agree_with_dubins_paths() {
    let mut rng = Rng(20_261_213);
    let mut ties = 0;
    let mut words_compared = 0;
    for i in 0..10_000 {
        let r = if i % 2 == 0 {
            1.5
        } else {
            10f64.powf(rng.uniform(-1.0, 1.0))
        };
        let a = Pose2::new(
            rng.uniform(-10.0, 10.0),
            rng.uniform(-10.0, 10.0),
            rng.uniform(-PI, PI),
        );
        let b = Pose2::new(
            rng.uniform(-10.0, 10.0),
            rng.uniform(-10.0, 10.0),
            rng.uniform(-PI, PI),
        );
        let ours = dubins_length(&a, &b, r);
        let peer = peer_length(&a, &b, r);
        assert!(
            agree(ours, peer, r),
            "query {i}: {a:?} -> {b:?} r={r}: {ours} vs {peer}"
        );
        let curve = dubins_shortest(&a, &b, r).expect("valid input");
        assert!(agree(curve.length_m(), peer, r));
        // Word by word, in the normalised frame (both libraries see the same goal).
        let rel = a.relative(&b);
        let q1 = PosRot::from_floats(rel.x, rel.y, rel.theta);
        let q0 = PosRot::from_floats(0.0, 0.0, 0.0);
        for s in dubins_words(rel.x / r, rel.y / r, rel.theta)
            .into_iter()
            .flatten()
        {
            if let Ok(p) = DubinsPath::new(q0, q1, r, peer_type(s.word)) {
                let l = s.normalized_length() * r;
                // The peer may wrap an arc of 2 pi - tiny to the other side of zero.
                if (l - p.length()).abs() < PI * r {
                    assert!(
                        agree(l, p.length(), r),
                        "{:?}: {l} vs {}",
                        s.word,
                        p.length()
                    );
                    words_compared += 1;
                }
            }
        }
        if curve.word
            != DubinsPath::shortest_from(
                PosRot::from_floats(a.x, a.y, a.theta),
                PosRot::from_floats(b.x, b.y, b.theta),
                r,
            )
            .map(|p| format!("{:?}", p.path_type))
            .unwrap_or_default()
        {
            ties += 1;
        }
    }
    assert!(words_compared > 30_000, "{words_compared}");
    // Different words of equal length are rare on a random panel.
    assert!(ties < 100, "{ties}");
}

#[test]
fn edge_cases_agree_with_dubins_paths() {
    let r = 1.5;
    let mut cases = vec![
        (Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 0.0, 0.0)),
        (Pose2::new(1.0, 2.0, 0.5), Pose2::new(1.0, 2.0, 0.5)),
        (Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 2.0 * r, PI)),
        (Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, -2.0 * r, PI)),
        (Pose2::new(0.0, 0.0, 0.0), Pose2::new(1e4 * r, 0.0, 0.0)),
        (Pose2::new(0.0, 0.0, 0.0), Pose2::new(-1e4 * r, 3.0, 1.0)),
    ];
    for k in 1..12 {
        let th = -PI + k as f64 * PI / 6.0;
        cases.push((Pose2::new(3.0, -1.0, 0.2), Pose2::new(3.0, -1.0, 0.2 + th)));
        cases.push((Pose2::new(0.0, 0.0, th), Pose2::new(2.0, 1.0, th + PI)));
    }
    for (a, b) in cases {
        let ours = dubins_length(&a, &b, r);
        let peer = peer_length(&a, &b, r);
        assert!(agree(ours, peer, r), "{a:?} -> {b:?}: {ours} vs {peer}");
    }
}

#[test]
fn tiny_displacement_is_exact_where_the_peer_cancels() {
    // dubins_paths computes the straight part as sqrt(2 + d^2 - 2 cos(..) + ..): d^2 vanishes
    // next to 2 below d ~ 1e-8, so its answer has an absolute error up to ~sqrt(eps) R.
    let r = 1.5;
    let (a, b) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(1e-9, 0.0, 0.0));
    let ours = dubins_length(&a, &b, r);
    let peer = peer_length(&a, &b, r);
    assert!((ours - 1e-9).abs() <= 1e-24, "{ours}");
    assert!(
        (ours - peer).abs() <= 2.0 * f64::EPSILON.sqrt() * r,
        "{ours} vs {peer}"
    );
}

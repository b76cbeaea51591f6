//! The Reeds-Shepp search produces exactly the 48 words of Reeds & Shepp (1990), and every
//! one of them is the shortest for some goal; the pruned length-only searches equal the
//! minimum over every word.

use std::collections::BTreeSet;
use std::f64::consts::PI;

use kinoplan::curves::reeds_shepp::{
    reeds_shepp_shortest_normalized, reeds_shepp_visit_normalized,
};

#[test]
fn all_48_words_occur_and_each_is_shortest_somewhere() {
    let mut state: u64 = 1;
    let mut uniform = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut all = BTreeSet::new();
    let mut shortest = BTreeSet::new();
    for _ in 0..200_000 {
        let (x, y, phi) = (uniform(-6.0, 6.0), uniform(-6.0, 6.0), uniform(-PI, PI));
        reeds_shepp_visit_normalized(x, y, phi, |s| {
            all.insert(s.to_curve(1.0).word);
        });
        if let Some(s) = reeds_shepp_shortest_normalized(x, y, phi, f64::INFINITY) {
            shortest.insert(s.to_curve(1.0).word);
        }
    }
    assert_eq!(all.len(), 48, "{all:?}");
    assert_eq!(shortest.len(), 48, "{shortest:?}");
    // Families by segment count: CSC and CCC (3), CCCC, CCSC and CSCC (4), CCSCC (5).
    let by_len = |n: usize| all.iter().filter(|w| w.len() == 2 * n).count();
    assert_eq!((by_len(3), by_len(4), by_len(5)), (20, 24, 4));
}

#[test]
fn length_only_search_equals_the_full_search_on_50000_queries() {
    use kinoplan::curves::reeds_shepp::reeds_shepp_length_normalized;
    let mut state: u64 = 99;
    let mut uniform = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    };
    for i in 0..50_000 {
        let half = if i % 2 == 0 { 4.0 } else { 15.0 };
        let (x, y, phi) = (uniform(-half, half), uniform(-half, half), uniform(-PI, PI));
        let mut min = f64::INFINITY;
        reeds_shepp_visit_normalized(x, y, phi, |s| min = min.min(s.normalized_length()));
        let fast = reeds_shepp_length_normalized(x, y, phi, f64::INFINITY);
        assert!(
            (fast - min).abs() <= 1e-12 * (1.0 + min),
            "({x}, {y}, {phi}): {fast} vs {min}"
        );
        let dubins = kinoplan::curves::dubins::dubins_length_normalized(x, y, phi);
        let dubins_min = kinoplan::curves::dubins::dubins_words(x, y, phi)
            .iter()
            .flatten()
            .map(|s| s.normalized_length())
            .fold(f64::INFINITY, f64::min);
        assert!(
            (dubins - dubins_min).abs() <= 1e-12 * (1.0 + dubins_min),
            "({x}, {y}, {phi}): {dubins} vs {dubins_min}"
        );
    }
}

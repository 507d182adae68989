//! Dubins curves: the six words (LSL, RSR, LSR, RSL, RLR, LRL) joining two poses with
//! forward motion only and turns of radius `r` (Shkel & Lumelsky's closed forms). Every
//! candidate is integrated and checked against the goal before it is returned.

#[cfg(test)]
use super::word::reaches;
use super::word::{Pose3, Steer, Word, checked, min_length, mod2pi, relative};
use std::f64::consts::TAU;

use Steer::{Left as L, Right as R, Straight as S};

/// Every Dubins word from `from` to `to` (turning radius `r > 0`), shortest first.
pub fn words(from: Pose3, to: Pose3, r: f64) -> Vec<Word> {
    checked(candidates(from, to, r).into_iter().flatten(), from, to, r)
}

/// The shortest Dubins word, if any (there always is one for `r > 0` and finite poses).
pub fn shortest(from: Pose3, to: Pose3, r: f64) -> Option<Word> {
    words(from, to, r).into_iter().next()
}

/// The shortest length (m), without the end-pose check of [`words`].
pub fn shortest_length(from: Pose3, to: Pose3, r: f64) -> f64 {
    min_length(candidates(from, to, r).into_iter().flatten(), r)
}

fn candidates(from: Pose3, to: Pose3, r: f64) -> [Option<Word>; 6] {
    let (x, y, phi) = relative(from, to, r);
    let d = x.hypot(y);
    let th = y.atan2(x);
    let a = mod2pi(-th);
    let b = mod2pi(phi - th);
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let cab = (a - b).cos();
    let mut out = [None; 6];
    // LSL
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if p2 >= 0.0 {
        let t0 = (cb - ca).atan2(d + sa - sb);
        out[0] = Some(Word::new(&[(L, mod2pi(t0 - a)), (S, p2.sqrt()), (L, mod2pi(b - t0))]));
    }
    // RSR
    let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if p2 >= 0.0 {
        let t0 = (ca - cb).atan2(d - sa + sb);
        out[1] = Some(Word::new(&[(R, mod2pi(a - t0)), (S, p2.sqrt()), (R, mod2pi(t0 - b))]));
    }
    // LSR
    let p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let t0 = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
        out[2] = Some(Word::new(&[(L, mod2pi(t0 - a)), (S, p), (R, mod2pi(t0 - b))]));
    }
    // RSL
    let p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
    if p2 >= 0.0 {
        let p = p2.sqrt();
        let t0 = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
        out[3] = Some(Word::new(&[(R, mod2pi(a - t0)), (S, p), (L, mod2pi(b - t0))]));
    }
    // RLR
    let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if c.abs() <= 1.0 {
        let p = mod2pi(TAU - c.acos());
        let t = mod2pi(a - (ca - cb).atan2(d - sa + sb) + p / 2.0);
        out[4] = Some(Word::new(&[(R, t), (L, p), (R, mod2pi(a - b - t + p))]));
    }
    // LRL
    let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if c.abs() <= 1.0 {
        let p = mod2pi(TAU - c.acos());
        let t = mod2pi(-a - (ca - cb).atan2(d + sa - sb) + p / 2.0);
        out[5] = Some(Word::new(&[(L, t), (R, p), (L, mod2pi(b - a - t + p))]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn straight_ahead_and_u_turn() {
        let w = shortest((0.0, 0.0, 0.0), (10.0, 0.0, 0.0), 1.0).unwrap();
        assert!((w.length() - 10.0).abs() < 1e-9);
        // A U-turn onto the parallel lane 2r away: a half circle.
        let w = shortest((0.0, 0.0, 0.0), (0.0, 2.0, std::f64::consts::PI), 1.0).unwrap();
        assert!((w.length() - std::f64::consts::PI).abs() < 1e-9, "{w:?}");
    }

    #[test]
    fn every_family_is_used() {
        // Each family is the shortest somewhere: a grid of goals finds all six.
        let mut seen = std::collections::HashSet::new();
        for i in -6..=6 {
            for j in -6..=6 {
                for k in 0..8 {
                    let to = (i as f64 * 0.7, j as f64 * 0.7, k as f64 * 0.785);
                    if let Some(w) = shortest((0.0, 0.0, 0.0), to, 1.0) {
                        let key: Vec<_> = w.pieces().iter().map(|p| format!("{:?}", p.steer)).collect();
                        seen.insert(key.join(""));
                    }
                }
            }
        }
        assert_eq!(seen.len(), 6, "{seen:?}");
    }

    #[test]
    fn lengths_match_ompl() {
        // DubinsStateSpace(1).distance from (0, 0, 0) in OMPL 2.0.1 (300 random goals
        // agreed to 1e-6 when this was written; six kept here).
        let cases = [
            (4.784975, 5.101964, 2.14733, 7.460231),
            (-1.399006, -0.427624, 1.834627, 5.387795),
            (-1.528404, 2.992366, -0.115194, 8.564328),
            (-1.961504, -0.526221, -2.377641, 6.497792),
            (-1.746039, -1.017667, -2.987386, 5.512053),
            (-3.935112, -2.877203, 2.218881, 7.450769),
        ];
        crate::vehicle::word::assert_lengths(shortest, &cases);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn shortest_reaches_and_bounds(x in -20.0..20.0f64, y in -20.0..20.0f64, a in -4.0..4.0f64,
                                       b in -4.0..4.0f64, r in 0.2..5.0f64) {
            let from = (1.0, -2.0, a);
            let to = (x, y, b);
            let w = shortest(from, to, r).expect("LSL always exists");
            prop_assert!(reaches(&w, from, to, r, 1e-6));
            prop_assert!(w.pieces().iter().all(|p| p.length >= 0.0));
            let euclid = (x - 1.0).hypot(y + 2.0);
            prop_assert!(w.length() * r >= euclid - 1e-9);
            prop_assert!((shortest_length(from, to, r) - w.length() * r).abs() < 1e-6 || shortest_length(from, to, r) < w.length() * r);
        }
    }
}

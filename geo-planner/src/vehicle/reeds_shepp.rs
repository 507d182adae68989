//! Reeds-Shepp curves: forward and reverse motion with turns of radius `r`. The five
//! families of Reeds & Shepp (CSC, CCC, CCCC, CCSC, CCSCC), each under the time-flip and
//! reflection symmetries and read backwards (48 words), as in the classic formulas 8.1-8.11
//! of the paper (with the corrections OMPL documents for 8.3/8.4 and 8.11). Every
//! candidate is integrated and checked against the goal before it is returned, so a
//! formula that does not apply can never yield a wrong curve.

#[cfg(test)]
use super::word::reaches;
use super::word::{Pose3, Steer, Word, checked, min_length, relative};
use std::f64::consts::{FRAC_PI_2, PI};

use Steer::{Left as L, Right as R, Straight as S};

const ZERO: f64 = 1e-10;

/// `x` in `[-pi, pi]`: the formulas' sign tests (`t >= 0`, `u <= 0`) rely on this range,
/// not on `[0, 2 pi)`.
fn mod2pi(x: f64) -> f64 {
    let v = x % std::f64::consts::TAU;
    if v < -PI {
        v + std::f64::consts::TAU
    } else if v > PI {
        v - std::f64::consts::TAU
    } else {
        v
    }
}

/// Every Reeds-Shepp word from `from` to `to` (turning radius `r > 0`), shortest first.
pub fn words(from: Pose3, to: Pose3, r: f64) -> Vec<Word> {
    checked(candidates(from, to, r), from, to, r)
}

/// The shortest Reeds-Shepp word (the CSC family always has one for finite poses).
pub fn shortest(from: Pose3, to: Pose3, r: f64) -> Option<Word> {
    words(from, to, r).into_iter().next()
}

/// The shortest length (m), without the end-pose check of [`words`].
pub fn shortest_length(from: Pose3, to: Pose3, r: f64) -> f64 {
    min_length(candidates(from, to, r), r)
}

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 { mod2pi(t1 + PI) } else { mod2pi(t1) };
    (tau, mod2pi(tau - u + v - phi))
}

// 8.1
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t >= -ZERO {
        let v = mod2pi(phi - t);
        if v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.2
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 >= 4.0 {
        let u = (u1 - 4.0).sqrt();
        let theta = 2.0f64.atan2(u);
        let t = mod2pi(t1 + theta);
        let v = mod2pi(t - phi);
        if t >= -ZERO && v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.3 / 8.4
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 <= 4.0 {
        let u = -2.0 * (0.25 * u1).asin();
        let t = mod2pi(theta + 0.5 * u + PI);
        let v = mod2pi(phi - t + u);
        if t >= -ZERO && u <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.7
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + xi.hypot(eta));
    if rho <= 1.0 {
        let u = rho.acos();
        let (t, v) = tau_omega(u, -u, xi, eta, phi);
        if t >= -ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.8
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (0.0..=1.0).contains(&rho) {
        let u = -rho.acos();
        if u >= -0.5 * PI {
            let (t, v) = tau_omega(u, u, xi, eta, phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

// 8.9
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho >= 2.0 {
        let r = (rho * rho - 4.0).sqrt();
        let u = 2.0 - r;
        let t = mod2pi(theta + r.atan2(-2.0));
        let v = mod2pi(phi - 0.5 * PI - t);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.10
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, theta) = polar(-eta, xi);
    if rho >= 2.0 {
        let t = theta;
        let u = 2.0 - rho;
        let v = mod2pi(t + 0.5 * PI - phi);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// 8.11
fn lp_rm_slm_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, _) = polar(xi, eta);
    if rho >= 2.0 {
        let u = 4.0 - (rho * rho - 4.0).sqrt();
        if u <= ZERO {
            let t = mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
            let v = mod2pi(t - phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

type Formula = fn(f64, f64, f64) -> Option<(f64, f64, f64)>;

/// Swaps left and right (the reflection symmetry).
fn mirror(s: &[Steer]) -> Vec<Steer> {
    s.iter()
        .map(|x| match x {
            L => R,
            R => L,
            S => S,
        })
        .collect()
}

fn candidates(from: Pose3, to: Pose3, r: f64) -> Vec<Word> {
    let (x, y, phi) = relative(from, to, r);
    let (xb, yb) = (x * phi.cos() + y * phi.sin(), x * phi.sin() - y * phi.cos());
    let mut out = Vec::with_capacity(48);
    // (formula, steering of the base word, lengths from (t, u, v), read backwards?)
    type Lens = fn(f64, f64, f64) -> Vec<f64>;
    let fams: [(Formula, &[Steer], Lens, bool); 11] = [
        (lp_sp_lp, &[L, S, L], |t, u, v| vec![t, u, v], false),
        (lp_sp_rp, &[L, S, R], |t, u, v| vec![t, u, v], false),
        (lp_rm_l, &[L, R, L], |t, u, v| vec![t, u, v], false),
        (lp_rm_l, &[L, R, L], |t, u, v| vec![v, u, t], true),
        (lp_rup_lum_rm, &[L, R, L, R], |t, u, v| vec![t, u, -u, v], false),
        (lp_rum_lum_rp, &[L, R, L, R], |t, u, v| vec![t, u, u, v], false),
        (lp_rm_sm_lm, &[L, R, S, L], |t, u, v| vec![t, -FRAC_PI_2, u, v], false),
        (lp_rm_sm_rm, &[L, R, S, R], |t, u, v| vec![t, -FRAC_PI_2, u, v], false),
        (lp_rm_sm_lm, &[L, S, R, L], |t, u, v| vec![v, u, -FRAC_PI_2, t], true),
        (lp_rm_sm_rm, &[R, S, R, L], |t, u, v| vec![v, u, -FRAC_PI_2, t], true),
        (lp_rm_slm_rp, &[L, R, S, L, R], |t, u, v| vec![t, -FRAC_PI_2, u, -FRAC_PI_2, v], false),
    ];
    for (f, steer, lens, backwards) in fams {
        let (bx, by) = if backwards { (xb, yb) } else { (x, y) };
        // identity, time-flip, reflection, both
        for (sx, sy, sphi, flip, refl) in [
            (1.0, 1.0, 1.0, false, false),
            (-1.0, 1.0, -1.0, true, false),
            (1.0, -1.0, -1.0, false, true),
            (-1.0, -1.0, 1.0, true, true),
        ] {
            let Some((t, u, v)) = f(sx * bx, sy * by, sphi * phi) else { continue };
            let ls = lens(t, u, v);
            let st: Vec<Steer> = if refl { mirror(steer) } else { steer.to_vec() };
            let pieces: Vec<(Steer, f64)> =
                st.iter().zip(ls).map(|(s, l)| (*s, if flip { -l } else { l })).collect();
            out.push(Word::new(&pieces));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::dubins;
    use proptest::prelude::*;

    #[test]
    fn parallel_parking_reverses() {
        // 3 m sideways with the same heading: cheaper with a reverse than forward only.
        let (a, b) = ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0));
        let rs = shortest(a, b, 1.0).unwrap();
        let du = dubins::shortest(a, b, 1.0).unwrap();
        assert!(rs.reverses(), "{rs:?}");
        assert!(rs.length() < du.length() - 1.0, "{} vs {}", rs.length(), du.length());
        // Straight back.
        let w = shortest((0.0, 0.0, 0.0), (-5.0, 0.0, 0.0), 1.0).unwrap();
        assert!((w.length() - 5.0).abs() < 1e-9, "{w:?}");
    }

    #[test]
    fn families_beyond_csc_are_found() {
        let mut kinds = std::collections::HashSet::new();
        for i in -5..=5 {
            for j in -5..=5 {
                for k in 0..8 {
                    let to = (i as f64 * 0.6, j as f64 * 0.6, k as f64 * 0.785);
                    if let Some(w) = shortest((0.0, 0.0, 0.0), to, 1.0) {
                        kinds.insert(w.pieces().len());
                    }
                }
            }
        }
        assert!(kinds.contains(&4) && kinds.contains(&3), "{kinds:?}");
    }

    #[test]
    fn lengths_match_ompl() {
        // ReedsSheppStateSpace(1).distance from (0, 0, 0) in OMPL 2.0.1 (300 random goals
        // agreed to 1e-6 when this was written; six kept here).
        let cases = [
            (-4.387629, 4.169205, 1.635403, 7.214811),
            (-2.939172, -0.054779, -0.313155, 2.946317),
            (1.819116, 3.46468, -2.518071, 4.890463),
            (-5.65983, 4.029181, -0.416844, 6.99104),
            (3.147361, -5.974727, -0.338599, 7.084507),
            (2.65848, -3.254853, 2.760678, 5.260479),
        ];
        crate::vehicle::word::assert_lengths(shortest, &cases);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn never_longer_than_dubins(x in -15.0..15.0f64, y in -15.0..15.0f64, a in -4.0..4.0f64,
                                    b in -4.0..4.0f64, r in 0.2..5.0f64) {
            let from = (2.0, 1.0, a);
            let to = (x, y, b);
            let w = shortest(from, to, r).expect("CSC always exists");
            prop_assert!(reaches(&w, from, to, r, 1e-6));
            let du = dubins::shortest(from, to, r).unwrap();
            prop_assert!(w.length() <= du.length() + 1e-9);
            prop_assert!(w.length() * r >= (x - 2.0).hypot(y - 1.0) - 1e-9);
        }
    }
}

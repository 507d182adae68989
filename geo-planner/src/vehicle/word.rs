//! Words of steering pieces (left, straight, right) in units of the turning radius: the
//! common form of Dubins and Reeds-Shepp curves, with the integration that checks them and
//! turns them into [`Segment`]s.

use super::segment::Segment;
use crate::geom::wrap_angle;
use nalgebra::Point2;
use std::f64::consts::TAU;

/// How the wheels are set during one piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Steer {
    /// Full left (counter-clockwise while driving forward).
    Left,
    /// Straight.
    Straight,
    /// Full right.
    Right,
}

/// One piece: a steering and a signed length in units of the turning radius (radians for
/// turns); negative lengths are driven in reverse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Steering.
    pub steer: Steer,
    /// Signed length / turning radius.
    pub length: f64,
}

/// At most five pieces (the longest Reeds-Shepp word), kept inline so that measuring
/// thousands of candidate connections allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Word {
    pieces: [Piece; 5],
    n: usize,
}

/// A pose as `(x, y, heading)`.
pub type Pose3 = (f64, f64, f64);

impl Word {
    /// A word from pieces (extra pieces beyond five are ignored: no family has them).
    pub fn new(pieces: &[(Steer, f64)]) -> Self {
        let mut w = Word { pieces: [Piece { steer: Steer::Straight, length: 0.0 }; 5], n: 0 };
        for &(steer, length) in pieces.iter().take(5) {
            w.pieces[w.n] = Piece { steer, length };
            w.n += 1;
        }
        w
    }

    /// The pieces.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces[..self.n]
    }

    /// Total length in units of the turning radius.
    pub fn length(&self) -> f64 {
        self.pieces().iter().map(|p| p.length.abs()).sum()
    }

    /// Does any piece drive in reverse?
    pub fn reverses(&self) -> bool {
        self.pieces().iter().any(|p| p.length < 0.0)
    }

    /// The pose reached from `from` with turning radius `r`.
    pub fn end(&self, from: Pose3, r: f64) -> Pose3 {
        self.pieces().iter().fold(from, |q, p| advance(q, p.steer, p.length, r))
    }

    /// The word as line and arc segments from `from` (pieces shorter than 1e-12 dropped).
    pub fn segments(&self, from: Pose3, r: f64) -> Vec<Segment> {
        let mut out = Vec::with_capacity(self.n);
        let mut q = from;
        for p in self.pieces() {
            let next = advance(q, p.steer, p.length, r);
            if p.length.abs() > 1e-12 {
                let reverse = p.length < 0.0;
                out.push(match p.steer {
                    Steer::Straight => Segment::Line {
                        from: Point2::new(q.0, q.1),
                        to: Point2::new(next.0, next.1),
                        reverse,
                    },
                    Steer::Left | Steer::Right => {
                        let side = if p.steer == Steer::Left { 1.0 } else { -1.0 };
                        let c = (q.0 - side * r * q.2.sin(), q.1 + side * r * q.2.cos());
                        Segment::Arc {
                            center: Point2::new(c.0, c.1),
                            radius: r,
                            start_deg: (q.1 - c.1).atan2(q.0 - c.0).to_degrees(),
                            sweep_deg: (side * p.length).to_degrees(),
                            reverse,
                        }
                    }
                });
            }
            q = next;
        }
        out
    }
}

/// Drives `length` (in radius units, signed) with steering `s` from `q`.
pub(crate) fn advance(q: Pose3, s: Steer, length: f64, r: f64) -> Pose3 {
    let (x, y, th) = q;
    match s {
        Steer::Straight => (x + r * length * th.cos(), y + r * length * th.sin(), th),
        Steer::Left => {
            let t = th + length;
            (x + r * (t.sin() - th.sin()), y + r * (th.cos() - t.cos()), t)
        }
        Steer::Right => {
            let t = th - length;
            (x + r * (th.sin() - t.sin()), y + r * (t.cos() - th.cos()), t)
        }
    }
}

/// `a` in `[0, 2 pi)`.
pub(crate) fn mod2pi(a: f64) -> f64 {
    let m = a.rem_euclid(TAU);
    if m >= TAU { 0.0 } else { m }
}

/// Does `w` lead from `from` to `to` (position within `tol * (1 + r)`, heading within `tol`)?
/// Every candidate of the closed-form families is checked this way, so a family formula
/// that does not apply (or a sign slip in one) can never yield a wrong curve.
pub(crate) fn reaches(w: &Word, from: Pose3, to: Pose3, r: f64, tol: f64) -> bool {
    let e = w.end(from, r);
    (e.0 - to.0).hypot(e.1 - to.1) <= tol * (1.0 + r) && wrap_angle(e.2 - to.2).abs() <= tol
}

/// The candidates that really lead from `from` to `to` (see [`reaches`]), shortest first.
pub(crate) fn checked(cands: impl IntoIterator<Item = Word>, from: Pose3, to: Pose3, r: f64) -> Vec<Word> {
    let mut out: Vec<Word> = cands.into_iter().filter(|w| reaches(w, from, to, r, 1e-6)).collect();
    out.sort_by(|a, b| a.length().total_cmp(&b.length()));
    out
}

/// Length (m) of the shortest unchecked candidate: the search's cheap ordering estimate
/// (exact whenever the formulas apply, which the length tests against OMPL confirm).
pub(crate) fn min_length(cands: impl IntoIterator<Item = Word>, r: f64) -> f64 {
    cands.into_iter().map(|w| w.length()).fold(f64::INFINITY, f64::min) * r
}

/// `to` in the frame of `from`, scaled by `1 / r`: `(x, y, phi)`.
pub(crate) fn relative(from: Pose3, to: Pose3, r: f64) -> (f64, f64, f64) {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let (s, c) = from.2.sin_cos();
    ((c * dx + s * dy) / r, (-s * dx + c * dy) / r, to.2 - from.2)
}

/// Test helper: the shortest word from the origin to each `(x, y, heading)` has the
/// reference length (radius 1).
#[cfg(test)]
pub(crate) fn assert_lengths(
    shortest: fn(Pose3, Pose3, f64) -> Option<Word>,
    cases: &[(f64, f64, f64, f64)],
) {
    for &(x, y, h, d) in cases {
        let l = shortest((0.0, 0.0, 0.0), (x, y, h), 1.0).map_or(f64::INFINITY, |w| w.length());
        assert!((l - d).abs() < 1e-5, "({x}, {y}, {h}): {l} vs reference {d}");
    }
}

//! The local search's moves, each priced in O(1) (O(route) for a crossing or a move
//! within one route) from the routes' service-done times, and taken at once when they
//! make the finishes better in the leximax order (latest first).

use std::time::Instant;

use crate::instance::Instance;
use crate::routes::Routes;

/// Evaluations between two looks at the clock.
const CLOCK_EVERY: usize = 4_096;

/// What the routes are worth and what moves are priced from.
struct Priced<'i> {
    instance: &'i Instance,
    /// Per robot, per task of its route: when its service is done.
    done: Vec<Vec<f64>>,
    finish: Vec<f64>,
    /// The latest finish.
    makespan: f64,
    evaluations: usize,
    deadline: Instant,
}

impl<'i> Priced<'i> {
    fn new(instance: &'i Instance, routes: &Routes, deadline: Instant) -> Self {
        let mut priced =
            Self { instance, done: Vec::new(), finish: Vec::new(), makespan: 0.0, evaluations: 0, deadline };
        for r in 0..routes.routes.len() {
            priced.done.push(Vec::new());
            priced.finish.push(0.0);
            priced.retime(routes, r);
        }
        priced.rank();
        priced
    }

    fn retime(&mut self, routes: &Routes, r: usize) {
        let (inst, s) = (self.instance, &self.instance.service);
        let mut at = self.instance.depots[r];
        let mut clock = 0.0;
        self.done[r].clear();
        for &v in &routes.routes[r] {
            clock += inst.travel(r, at, v) + s[v];
            self.done[r].push(clock);
            at = v;
        }
        self.finish[r] = clock;
    }

    fn rank(&mut self) {
        self.makespan = self.finish.iter().copied().fold(0.0, f64::max);
    }

    /// Whether robots `a` and `b` finishing at `fa` and `fb` (the others as they are) is
    /// better, in the leximax order: the finishes sorted latest first, compared one by
    /// one. The others' being the same, that is the two new finishes (latest first)
    /// against the two old ones: the makespan never grows, and a move that only brings
    /// the second latest robot in is taken too (the plateaus of a min-max objective).
    /// Counts an evaluation.
    fn better(&mut self, a: usize, fa: f64, b: usize, fb: f64) -> bool {
        self.evaluations += 1;
        let eps = 1e-9 * self.makespan.max(1.0);
        let (new, old) = if a == b {
            ((fa, 0.0), (self.finish[a], 0.0))
        } else {
            let (oa, ob) = (self.finish[a], self.finish[b]);
            ((fa.max(fb), fa.min(fb)), (oa.max(ob), oa.min(ob)))
        };
        new.0 < old.0 - eps || (new.0 <= old.0 + eps && new.1 < old.1 - eps)
    }

    fn out_of_time(&self) -> bool {
        self.evaluations.is_multiple_of(CLOCK_EVERY) && Instant::now() >= self.deadline
    }

    /// When robot `r`'s service of its `k`-th task is done (0 before its first).
    fn done_before(&self, r: usize, k: usize) -> f64 {
        if k == 0 { 0.0 } else { self.done[r][k - 1] }
    }

    /// The node robot `r` is at before its `k`-th task.
    fn before(&self, routes: &Routes, r: usize, k: usize) -> usize {
        if k == 0 { self.instance.depots[r] } else { routes.routes[r][k - 1] }
    }

    fn taken(&mut self, routes: &Routes, a: usize, b: usize) {
        self.retime(routes, a);
        if b != a {
            self.retime(routes, b);
        }
        self.rank();
    }
}

/// One pass over every move, each better one taken at once; whether any was.
pub(crate) fn improve_once(instance: &Instance, routes: &mut Routes, deadline: Instant) -> bool {
    let mut p = Priced::new(instance, routes, deadline);
    let mut improved = false;
    improved |= relocate(&mut p, routes);
    improved |= exchange(&mut p, routes);
    improved |= two_opt_star(&mut p, routes);
    improved |= crossed(&mut p, routes);
    improved |= within(&mut p, routes);
    improved
}

/// A task moved to another robot's route, at any place.
fn relocate(p: &mut Priced<'_>, routes: &mut Routes) -> bool {
    let (inst, s) = (p.instance, &p.instance.service);
    let robots = routes.routes.len();
    let mut improved = false;
    for a in 0..robots {
        let mut i = 0;
        while i < routes.routes[a].len() {
            if p.out_of_time() {
                return improved;
            }
            let v = routes.routes[a][i];
            let prev = p.before(routes, a, i);
            let ta = |x: usize, y: usize| inst.travel(a, x, y);
            let without = match routes.routes[a].get(i + 1) {
                Some(&next) => p.finish[a] - ta(prev, v) - s[v] - ta(v, next) + ta(prev, next),
                None => p.finish[a] - ta(prev, v) - s[v],
            };
            let mut moved = false;
            'robots: for b in (0..robots).filter(|&b| b != a) {
                let tb = |x: usize, y: usize| inst.travel(b, x, y);
                for k in 0..=routes.routes[b].len() {
                    let before = p.before(routes, b, k);
                    let with = match routes.routes[b].get(k) {
                        Some(&next) => p.finish[b] - tb(before, next) + tb(before, v) + s[v] + tb(v, next),
                        None => p.finish[b] + tb(before, v) + s[v],
                    };
                    if p.better(a, without, b, with) {
                        routes.routes[a].remove(i);
                        routes.routes[b].insert(k, v);
                        p.taken(routes, a, b);
                        moved = true;
                        break 'robots;
                    }
                }
            }
            improved |= moved;
            if !moved {
                i += 1;
            }
        }
    }
    improved
}

/// Two tasks of two robots exchanged, each at the other's place.
fn exchange(p: &mut Priced<'_>, routes: &mut Routes) -> bool {
    let (inst, s) = (p.instance, &p.instance.service);
    let robots = routes.routes.len();
    let mut improved = false;
    // The time a route spends at its `k`-th task (arriving, serving, leaving), were `x`
    // there instead.
    let around = |routes: &Routes, r: usize, k: usize, x: usize, prev: usize| -> f64 {
        inst.travel(r, prev, x)
            + s[x]
            + routes.routes[r].get(k + 1).map_or(0.0, |&next| inst.travel(r, x, next))
    };
    for a in 0..robots {
        for b in a + 1..robots {
            for i in 0..routes.routes[a].len() {
                for j in 0..routes.routes[b].len() {
                    if p.out_of_time() {
                        return improved;
                    }
                    let (v, w) = (routes.routes[a][i], routes.routes[b][j]);
                    let (pa, pb) = (p.before(routes, a, i), p.before(routes, b, j));
                    let fa = p.finish[a] - around(routes, a, i, v, pa) + around(routes, a, i, w, pa);
                    let fb = p.finish[b] - around(routes, b, j, w, pb) + around(routes, b, j, v, pb);
                    if p.better(a, fa, b, fb) {
                        routes.routes[a][i] = w;
                        routes.routes[b][j] = v;
                        p.taken(routes, a, b);
                        improved = true;
                    }
                }
            }
        }
    }
    improved
}

/// Every pair of robots (`a < b`, or every `a != b` when `both_ways`) and every pair of
/// cut points (`i` in `a`'s route, `j` in `b`'s, ends included), offered to `take`,
/// which makes its move and says so when it is better; after a move the same `i` is
/// offered again on the changed routes. Whether any move was taken; stops at the
/// time limit.
fn cuts(
    p: &mut Priced<'_>,
    routes: &mut Routes,
    both_ways: bool,
    mut take: impl FnMut(&mut Priced<'_>, &mut Routes, usize, usize, usize, usize) -> bool,
) -> bool {
    let robots = routes.routes.len();
    let mut improved = false;
    for a in 0..robots {
        for b in (if both_ways { 0 } else { a + 1 }..robots).filter(|&b| b != a) {
            let mut i = 0;
            while i <= routes.routes[a].len() {
                let mut cut = false;
                for j in 0..=routes.routes[b].len() {
                    if p.out_of_time() {
                        return improved;
                    }
                    if take(p, routes, a, i, b, j) {
                        improved = true;
                        cut = true;
                        break;
                    }
                }
                if !cut {
                    i += 1;
                }
            }
        }
    }
    improved
}

/// Two robots' routes cut and their tails swapped (2-opt*): `a` keeps its first `i`
/// tasks and goes on with `b`'s from its `j`-th, and the other way round.
fn two_opt_star(p: &mut Priced<'_>, routes: &mut Routes) -> bool {
    let (inst, s) = (p.instance, &p.instance.service);
    // The finish of `r`'s first `i` tasks followed by `o`'s from its `j`-th on (the
    // tail driven at `r`'s pace: with paces, its travel summed again at `r`'s).
    let joined = |p: &Priced<'_>, routes: &Routes, r: usize, i: usize, o: usize, j: usize| -> f64 {
        let head = p.done_before(r, i);
        let Some(&first) = routes.routes[o].get(j) else { return head };
        let to_tail = head + inst.travel(r, p.before(routes, r, i), first);
        if inst.pace.is_empty() {
            return to_tail + s[first] + (p.finish[o] - p.done[o][j]);
        }
        let tail = &routes.routes[o][j..];
        let travel: f64 = tail.windows(2).map(|w| inst.travel(r, w[0], w[1])).sum();
        let served: f64 = tail.iter().map(|&v| s[v]).sum();
        to_tail + travel + served
    };
    cuts(p, routes, false, |p, routes, a, i, b, j| {
        let fa = joined(p, routes, a, i, b, j);
        let fb = joined(p, routes, b, j, a, i);
        if !p.better(a, fa, b, fb) {
            return false;
        }
        let tail_a = routes.routes[a].split_off(i);
        let tail_b = routes.routes[b].split_off(j);
        routes.routes[a].extend(tail_b);
        routes.routes[b].extend(tail_a);
        p.taken(routes, a, b);
        true
    })
}

/// Two robots' routes cut and crossed the other way: `a` keeps its first `i` tasks and
/// goes on with `b`'s first `j` backwards; `b` takes `a`'s last ones backwards, then
/// its own last ones (with `i = 0`, `j` = all: the routes swapped, one reversed).
fn crossed(p: &mut Priced<'_>, routes: &mut Routes) -> bool {
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    cuts(p, routes, true, |p, routes, a, i, b, j| {
        ta.clear();
        ta.extend_from_slice(&routes.routes[a][..i]);
        ta.extend(routes.routes[b][..j].iter().rev());
        tb.clear();
        tb.extend(routes.routes[a][i..].iter().rev());
        tb.extend_from_slice(&routes.routes[b][j..]);
        let (fa, fb) = (p.instance.finish(a, &ta), p.instance.finish(b, &tb));
        if !p.better(a, fa, b, fb) {
            return false;
        }
        std::mem::swap(&mut routes.routes[a], &mut ta);
        std::mem::swap(&mut routes.routes[b], &mut tb);
        p.taken(routes, a, b);
        true
    })
}

/// Within one route: a task moved to another place, or a stretch reversed (2-opt).
fn within(p: &mut Priced<'_>, routes: &mut Routes) -> bool {
    let mut improved = false;
    let mut trial = Vec::new();
    for r in 0..routes.routes.len() {
        let n = routes.routes[r].len();
        for i in 0..n {
            for j in 0..n {
                if i == j || p.out_of_time() {
                    continue;
                }
                for reverse in [false, true] {
                    if reverse && j < i + 1 {
                        continue;
                    }
                    trial.clear();
                    trial.extend_from_slice(&routes.routes[r]);
                    if reverse {
                        trial[i..=j].reverse();
                    } else {
                        let v = trial.remove(i);
                        trial.insert(j, v);
                    }
                    let f = p.instance.finish(r, &trial);
                    if p.better(r, f, r, f) {
                        std::mem::swap(&mut routes.routes[r], &mut trial);
                        p.taken(routes, r, r);
                        improved = true;
                    }
                }
            }
        }
    }
    improved
}

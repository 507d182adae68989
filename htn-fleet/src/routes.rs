//! Routes: the first allocation by regret insertion, and [`allocate`], which improves it.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::instance::Instance;
use crate::moves;

/// One route per robot: the task nodes it visits, in order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Routes {
    /// Per robot (in the instance's depot order), its task nodes in visiting order.
    pub routes: Vec<Vec<usize>>,
}

impl Routes {
    /// When each robot is done.
    pub fn finishes(&self, instance: &Instance) -> Vec<f64> {
        self.routes.iter().enumerate().map(|(r, route)| instance.finish(r, route)).collect()
    }

    /// When the last robot is done (0 with no task).
    pub fn makespan(&self, instance: &Instance) -> f64 {
        self.finishes(instance).into_iter().fold(0.0, f64::max)
    }

    /// Every robot's time added up (the routing solvers' total duration).
    pub fn total(&self, instance: &Instance) -> f64 {
        self.finishes(instance).into_iter().sum()
    }
}

/// How long [`allocate`]'s improvement may go on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Wall-clock time for the improvement (the first allocation is always made).
    pub time: Duration,
    /// Passes of the local search over every move at most, each time it runs (a pass
    /// that finds no better routes ends it anyway).
    pub passes: usize,
    /// Rounds of large neighbourhood search after the first local search: a region's
    /// tasks taken out and inserted again, then the local search, kept when better.
    pub rounds: usize,
    /// The seed of the regions' choice.
    pub seed: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self { time: Duration::from_secs(1), passes: 1_000, rounds: 2_000, seed: 1 }
    }
}

/// The first allocation: regret insertion for min-max makespan. While tasks are left,
/// each is priced on every robot at its best place in that robot's route (the route's
/// finish with it); the task whose best robot is furthest ahead of its second best (the
/// regret; of equal regrets, the one that finishes earliest; then the first task) goes
/// to its best robot, at its best place. O(tasks² x route length), plus the robots for
/// the tasks whose two best robots changed.
pub fn regret_insertion(instance: &Instance) -> Routes {
    let mut routes = Routes { routes: vec![Vec::new(); instance.depots.len()] };
    insert(instance, &mut routes, instance.tasks.clone());
    routes
}

/// Regret insertion of the task nodes `left` into `routes`.
fn insert(instance: &Instance, routes: &mut Routes, mut left: Vec<usize>) {
    let robots = routes.routes.len();
    if robots == 0 {
        return;
    }
    // Per task left, per robot: the best finish with it and where.
    let mut price: Vec<Vec<(f64, usize)>> = left
        .iter()
        .map(|&v| (0..robots).map(|r| best_place(instance, r, &routes.routes[r], v)).collect())
        .collect();
    let mut top: Vec<(usize, usize)> = price.iter().map(|p| two_best(p)).collect();
    while !left.is_empty() {
        let mut chosen = 0;
        let mut key = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for (i, (prices, &(best, second))) in price.iter().zip(&top).enumerate() {
            let regret = prices[second].0 - prices[best].0;
            let here = (regret, -prices[best].0);
            if here.0 > key.0 || (here.0 == key.0 && here.1 > key.1) {
                key = here;
                chosen = i;
            }
        }
        let robot = top[chosen].0;
        let (_, place) = price[chosen][robot];
        let node = left[chosen];
        routes.routes[robot].insert(place, node);
        left.swap_remove(chosen);
        price.swap_remove(chosen);
        top.swap_remove(chosen);
        for (i, prices) in price.iter_mut().enumerate() {
            prices[robot] = best_place(instance, robot, &routes.routes[robot], left[i]);
            let (best, second) = top[i];
            // Only `robot`'s price changed: the two best are looked for again when it
            // was one of them, else it may only join them.
            top[i] = if robot == best || robot == second {
                two_best(prices)
            } else if prices[robot].0 < prices[best].0 {
                (robot, best)
            } else if prices[robot].0 < prices[second].0 || best == second {
                (best, robot)
            } else {
                (best, second)
            };
        }
    }
}

/// The robot with the least price and the next one (the same one with a single robot).
fn two_best(prices: &[(f64, usize)]) -> (usize, usize) {
    let (mut best, mut second) = (0, usize::MAX);
    for (r, p) in prices.iter().enumerate().skip(1) {
        if p.0 < prices[best].0 {
            second = best;
            best = r;
        } else if second == usize::MAX || p.0 < prices[second].0 {
            second = r;
        }
    }
    (best, if second == usize::MAX { best } else { second })
}

/// Where in `route` (of robot `robot`) node `v` finishes the route earliest: the finish
/// and the index to insert at (the first of equal ones).
pub(crate) fn best_place(instance: &Instance, robot: usize, route: &[usize], v: usize) -> (f64, usize) {
    let t = |x: usize, y: usize| instance.travel(robot, x, y);
    let finish = instance.finish(robot, route);
    let depot = instance.depots[robot];
    let mut best = (f64::INFINITY, 0);
    for p in 0..=route.len() {
        let prev = if p == 0 { depot } else { route[p - 1] };
        let with = match route.get(p) {
            Some(&next) => finish - t(prev, next) + t(prev, v) + instance.service[v] + t(v, next),
            None => finish + t(prev, v) + instance.service[v],
        };
        if with < best.0 {
            best = (with, p);
        }
    }
    best
}

/// Allocates the instance's tasks: [`regret_insertion`], then local search (a task moved
/// elsewhere, two tasks exchanged between robots, two routes' tails swapped, a stretch of
/// a route reversed, each taken when it makes the finishes better in the leximax order:
/// latest first), then rounds of large neighbourhood search: two to half the tasks taken
/// out (a task and those nearest it, or tasks anywhere, every other round), inserted
/// again by regret, the local search again; the best result is kept, and the search
/// goes on from a result up to 20 % worse than the best (less and less so). Within `limits`;
/// deterministic for a seed when the time limit is not what stops it.
pub fn allocate(instance: &Instance, limits: &Limits) -> Routes {
    let deadline = Instant::now() + limits.time;
    improve_until(instance, regret_insertion(instance), limits, deadline)
}

/// [`allocate`]'s improvement from `routes` (one route per robot, each task once, as
/// [`regret_insertion`] or an earlier [`improve`] gives): the local search, then rounds
/// of large neighbourhood search, within `limits`; never worse than `routes` in the
/// leximax order. An anytime caller plans from a first allocation at once and improves
/// it while that plan is checked.
pub fn improve(instance: &Instance, routes: Routes, limits: &Limits) -> Routes {
    improve_until(instance, routes, limits, Instant::now() + limits.time)
}

fn improve_until(instance: &Instance, routes: Routes, limits: &Limits, deadline: Instant) -> Routes {
    let mut best = routes;
    if best.routes.len() != instance.depots.len() {
        return best;
    }
    descend(instance, &mut best, limits, deadline);
    let n = instance.tasks.len();
    if n < 2 || instance.depots.len() < 2 {
        return best;
    }
    let mut rng = limits.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = move |below: usize| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng % below as u64) as usize
    };
    let mut current = best.clone();
    for round in 0..limits.rounds {
        if Instant::now() >= deadline {
            break;
        }
        let mut trial = current.clone();
        // A region (a task and those nearest it) or tasks anywhere, every other round.
        let k = 2 + next((n / 2).max(2) - 1);
        let mut pool: Vec<usize> = instance.tasks.clone();
        if next(2) == 0 {
            let seed = instance.tasks[next(n)];
            pool.sort_by(|&a, &b| instance.time[seed][a].total_cmp(&instance.time[seed][b]));
        } else {
            for i in (1..n).rev() {
                pool.swap(i, next(i + 1));
            }
        }
        let out: Vec<usize> = pool.into_iter().take(k).collect();
        for route in &mut trial.routes {
            route.retain(|v| !out.contains(v));
        }
        insert(instance, &mut trial, out);
        descend(instance, &mut trial, limits, deadline);
        // Record-to-record travel: the search goes on from a result up to 20 %
        // worse than the best (less and less so), so that it can leave a local optimum
        // that one move does not improve (two robots' routes swapped and one reversed).
        let slack = 0.2 * (1.0 - round as f64 / limits.rounds as f64);
        let makespan = trial.makespan(instance);
        if leximax_less(&trial.finishes(instance), &best.finishes(instance)) {
            best = trial.clone();
            current = trial;
        } else if makespan <= best.makespan(instance) * (1.0 + slack) {
            current = trial;
        }
    }
    best
}

/// The local search, to a local optimum or a limit.
fn descend(instance: &Instance, routes: &mut Routes, limits: &Limits, deadline: Instant) {
    for _ in 0..limits.passes {
        if !moves::improve_once(instance, routes, deadline) {
            break;
        }
    }
}

/// Whether finishes `a` are better than `b`: sorted latest first, the first that differs
/// (by more than a nanosecond in a thousand seconds) is smaller.
fn leximax_less(a: &[f64], b: &[f64]) -> bool {
    let sorted = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(|x, y| y.total_cmp(x));
        v
    };
    let (a, b) = (sorted(a), sorted(b));
    let eps = 1e-12 * b.first().copied().unwrap_or(0.0).max(1.0);
    for (x, y) in a.iter().zip(&b) {
        if *x < y - eps {
            return true;
        }
        if *x > y + eps {
            return false;
        }
    }
    false
}

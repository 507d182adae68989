//! The branch and bound over the goals: utility, bounded by fractional knapsacks on each
//! goal's relaxed weights, every better subset the model finds planned and checked.

use std::time::Instant;

use htn_core::PathPlanner;

use super::{Best, Model};
use crate::{Context, Limits, Stop};

impl Model {
    /// Branch and bound on utility from `incumbent`, within `limits`.
    pub fn branch_and_bound<P: PathPlanner>(
        &self,
        cx: &mut Context<'_, P>,
        incumbent: Best<P::Path>,
        limits: &Limits,
        started: Instant,
    ) -> (Best<P::Path>, Option<Stop>) {
        let mut bb = Bnb {
            model: self,
            best_utility: self.utility(&incumbent.chosen),
            best: incumbent,
            chosen: Vec::new(),
            used: Used::new(self.capacity.len()),
            nodes: 0,
            checks: 0,
            limits,
            started,
            stop: None,
            ratio_orders: self.ratio_orders(),
        };
        let routes = vec![Vec::new(); self.capacity.len()];
        bb.dfs(cx, 0, routes, 0.0, 0.0);
        cx.stats.nodes += bb.nodes;
        (bb.best, bb.stop)
    }

    /// The possible goals sorted by utility per relaxed weight, for each weight
    /// (distance, energy, time): the fractional knapsacks' orders.
    fn ratio_orders(&self) -> [Vec<usize>; 3] {
        let by = |f: fn((f64, f64, f64)) -> f64| {
            let mut v = self.order.clone();
            let ratio = |g: usize| self.parts[g].utility / f(self.weights(g)).max(1e-12);
            v.sort_by(|&a, &b| ratio(b).total_cmp(&ratio(a)).then(a.cmp(&b)));
            v
        };
        [by(|w| w.0), by(|w| w.1), by(|w| w.2)]
    }
}

/// The relaxed weights the goals taken so far use, per route and in all.
#[derive(Clone)]
struct Used {
    distance: f64,
    energy: Vec<f64>,
    time: Vec<f64>,
}

impl Used {
    fn new(groups: usize) -> Self {
        Self { distance: 0.0, energy: vec![0.0; groups], time: vec![0.0; groups] }
    }
}

/// The branch and bound's state.
struct Bnb<'m, 'l, Path> {
    model: &'m Model,
    best: Best<Path>,
    best_utility: f64,
    chosen: Vec<usize>,
    used: Used,
    nodes: u64,
    checks: usize,
    limits: &'l Limits,
    started: Instant,
    stop: Option<Stop>,
    ratio_orders: [Vec<usize>; 3],
}

impl<Path> Bnb<'_, '_, Path> {
    /// Whether a limit is reached (and which).
    fn stopped(&mut self) -> bool {
        if self.stop.is_some() {
            return true;
        }
        if self.nodes >= self.limits.nodes {
            self.stop = Some(Stop::Nodes(self.limits.nodes));
        } else if self.checks >= self.limits.checks {
            self.stop = Some(Stop::Checks(self.limits.checks));
        } else if self.nodes % 64 == 1 && self.started.elapsed() >= self.limits.time {
            self.stop = Some(Stop::Time(self.limits.time));
        }
        self.stop.is_some()
    }

    /// An upper bound on the utility the goals from `depth` on can add: the least of
    /// the fractional knapsacks of the distance budget (all routes) and, per route, of
    /// its energy and of the mission deadline, on the goals' relaxed weights.
    fn bound(&self, depth: usize) -> f64 {
        let m = self.model;
        let open = |g: usize| m.order[depth..].contains(&g);
        let knapsack = |order: &[usize], capacity: f64, group: Option<usize>, w: &dyn Fn(usize) -> f64| {
            let mut room = capacity;
            let mut total = 0.0;
            for &g in order {
                if !open(g) || group.is_some_and(|k| m.parts[g].group != k) {
                    continue;
                }
                let (u, wg) = (m.parts[g].utility, w(g));
                if wg <= room {
                    room -= wg;
                    total += u;
                } else {
                    if wg > 0.0 && room > 0.0 {
                        total += u * room / wg;
                    }
                    break;
                }
            }
            total
        };
        let all: f64 = m.order[depth..].iter().map(|&g| m.parts[g].utility).sum();
        let by_distance = m.distance.map_or(all, |d| {
            knapsack(&self.ratio_orders[0], d - self.used.distance, None, &|g| m.weights(g).0)
        });
        let mut by_routes = 0.0;
        for k in 0..m.capacity.len() {
            let in_route: f64 = m.order[depth..]
                .iter()
                .filter(|&&g| m.parts[g].group == k)
                .map(|&g| m.parts[g].utility)
                .sum();
            let energy = m.capacity[k].map_or(in_route, |cap| {
                knapsack(&self.ratio_orders[1], cap - self.used.energy[k], Some(k), &|g| m.weights(g).1)
            });
            let time = m.deadline.map_or(in_route, |d| {
                knapsack(&self.ratio_orders[2], d - self.used.time[k], Some(k), &|g| m.weights(g).2)
            });
            by_routes += in_route.min(energy).min(time);
        }
        by_distance.min(by_routes)
    }

    fn dfs<P: PathPlanner<Path = Path>>(
        &mut self,
        cx: &mut Context<'_, P>,
        depth: usize,
        routes: Vec<Vec<usize>>,
        length: f64,
        utility: f64,
    ) {
        self.nodes += 1;
        if self.stopped() {
            return;
        }
        let m = self.model;
        if utility + self.bound(depth) <= self.best_utility + 1e-9 {
            return;
        }
        let Some(&g) = m.order.get(depth) else {
            // A leaf better than the best plan: the planner checks it.
            self.checks += 1;
            if let Ok((solution, breaches)) = cx.check(&routes)
                && breaches.is_empty()
            {
                self.best_utility = utility;
                self.best = Best { chosen: self.chosen.clone(), solution: Some(solution) };
            }
            return;
        };
        let group = m.parts[g].group;
        if let Some((r, c)) = m.insert(g, &routes, length, true) {
            let old = m.cost(&routes[group]).length;
            let mut next = routes.clone();
            next[group] = r;
            let (d, e, t) = m.weights(g);
            let saved = self.used.clone();
            self.used.distance += d;
            self.used.energy[group] += e;
            self.used.time[group] += t;
            self.chosen.push(g);
            self.dfs(cx, depth + 1, next, length - old + c.length, utility + m.parts[g].utility);
            self.chosen.pop();
            self.used = saved;
        }
        self.dfs(cx, depth + 1, routes, length, utility);
    }
}

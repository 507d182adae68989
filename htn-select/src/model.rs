//! The cost model of a selection: each goal's site, the robot that does it, and what a
//! route through the sites spends, from the goals planned alone and from information
//! requests to the path planner; the greedy first selection and its improvement. The
//! branch and bound search it prices is in [`bnb`].

mod bnb;

use std::time::Instant;

use htn_core::{
    ActionRef, Args, AttitudeRequest, Constraint, Constraints, InformationRequest, PathPlanner, Property,
    PropertyRef, Quantity, Solution, Sym, TaskBody,
};

use super::{Breach, Context, Limits, robots_with};

/// How many chosen goals (least utility first) the improvement tries replacing by each
/// dropped goal: bounds a round's plans.
const SWAP_TRIES: usize = 4;

/// A goal planned alone.
#[derive(Clone, Debug)]
pub(crate) enum Solo {
    /// It has a plan that keeps every budget.
    Fine,
    /// No plan: the planner's reason.
    Unreachable(String),
    /// Its plan alone breaks these.
    Breaks(Vec<Breach>),
}

/// A selection, planned.
pub(crate) struct Best<Path> {
    pub chosen: Vec<usize>,
    pub solution: Option<Solution<Path>>,
}

/// A robot's route and what the model says it spends.
#[derive(Clone, Copy, Debug, Default)]
struct Cost {
    length: f64,
    time: f64,
    energy: f64,
    deadlines_met: bool,
}

/// One goal's part of the model.
#[derive(Clone, Debug)]
struct Part {
    utility: f64,
    solo: Solo,
    /// The route it belongs to (one per robot; goals without a robot get their own).
    group: usize,
    /// Metres from the robot's start to the pose of the goal (planned alone).
    start_leg: f64,
    /// Metres the goal drives once there (behaviours).
    own_length: f64,
    /// Seconds the goal takes once there.
    own_time: f64,
    /// The robot's speed on its approach, m/s.
    speed: f64,
    /// Energy the goal's steps take off the fluent.
    own_energy: f64,
    /// How much the pose of the goal lies closer than its site (its reach).
    offset: f64,
    deadline: Option<f64>,
}

impl Default for Part {
    /// A goal with no plan alone: nothing measured (never routed).
    fn default() -> Self {
        Self {
            utility: 0.0,
            solo: Solo::Fine,
            group: 0,
            start_leg: 0.0,
            own_length: 0.0,
            own_time: 0.0,
            speed: 1.0,
            own_energy: 0.0,
            offset: 0.0,
            deadline: None,
        }
    }
}

/// The cost model.
pub(crate) struct Model {
    parts: Vec<Part>,
    /// Energy available per route, if limited.
    capacity: Vec<Option<f64>>,
    /// `leg[h][g]`: metres from the pose of `h` to the pose of `g` (same route only).
    leg: Vec<Vec<f64>>,
    per_metre: f64,
    deadline: Option<f64>,
    distance: Option<f64>,
    /// The goals that are possible, best utility per relaxed cost first.
    order: Vec<usize>,
    /// Each goal's least metres into its pose from anywhere (relaxed cost).
    relaxed: Vec<f64>,
}

impl Model {
    /// Plans each goal alone and measures the sites.
    pub fn probe<P: PathPlanner>(cx: &mut Context<'_, P>) -> Self {
        let n = cx.goals.len();
        let per_metre = cx.budgets.energy.map_or(0.0, |e| e.per_metre);
        let mut parts = Vec::with_capacity(n);
        let mut robots: Vec<Option<Sym>> = Vec::new();
        let mut capacity = Vec::new();
        let energies = cx.budgets.energy.map(|e| robots_with(&cx.state, e.fluent)).unwrap_or_default();
        let mut sites: Vec<Option<(Sym, Sym, f64)>> = Vec::with_capacity(n);
        for g in 0..n {
            let checked = cx.check(&[vec![g]]);
            let (solo, robot, mut part) = match checked {
                Err(failure) => (Solo::Unreachable(failure.to_string()), None, None),
                Ok((solution, breaches)) => {
                    let solo = if breaches.is_empty() { Solo::Fine } else { Solo::Breaks(breaches) };
                    let (robot, part) = measure(cx, &solution, g, per_metre);
                    (solo, robot, Some(part))
                }
            };
            let group = match robot.and_then(|r| robots.iter().position(|x| *x == Some(r))) {
                Some(k) => k,
                None => {
                    robots.push(robot);
                    capacity
                        .push(robot.and_then(|r| energies.iter().find(|(x, _)| *x == r).map(|(_, v)| *v)));
                    robots.len() - 1
                }
            };
            let mut p = part.take().unwrap_or_default();
            p.utility = cx.goals[g].utility;
            p.solo = solo;
            p.group = group;
            p.deadline = cx.goals[g].deadline;
            let site = robot.and_then(|r| site_of(cx, r, g).map(|(s, d)| (r, s, d)));
            if let Some((_, _, d0)) = site {
                p.offset = (d0 - p.start_leg).max(0.0);
            }
            sites.push(site);
            parts.push(p);
        }
        let leg = legs(cx, &parts, &sites);
        let mut model = Self {
            parts,
            capacity,
            leg,
            per_metre,
            deadline: cx.budgets.deadline,
            distance: cx.budgets.distance,
            order: Vec::new(),
            relaxed: Vec::new(),
        };
        model.relaxed = (0..n).map(|g| model.relaxed_leg(g)).collect();
        let mut order: Vec<usize> = (0..n).filter(|&g| model.possible(g)).collect();
        let density = |g: usize| model.parts[g].utility / (model.weight(g) + 1e-9);
        order.sort_by(|&a, &b| density(b).total_cmp(&density(a)).then(a.cmp(&b)));
        model.order = order;
        model
    }

    /// Whether goal `g` has a plan alone within the budgets.
    pub fn possible(&self, g: usize) -> bool {
        matches!(self.parts.get(g).map(|p| &p.solo), Some(Solo::Fine))
    }

    /// How goal `g` fared alone.
    pub fn solo(&self, g: usize) -> &Solo {
        &self.parts[g].solo
    }

    /// The total utility of `goals`.
    pub fn utility(&self, goals: &[usize]) -> f64 {
        goals.iter().map(|&g| self.parts[g].utility).sum()
    }

    /// The least metres into goal `g`'s pose: from its robot's start or from any other
    /// possible goal of the same route (a lower bound on what it adds to any route's
    /// entries, which is what the bound counts).
    fn relaxed_leg(&self, g: usize) -> f64 {
        let p = &self.parts[g];
        (0..self.parts.len())
            .filter(|&h| h != g && self.parts[h].group == p.group && self.possible(h))
            .map(|h| self.leg[h][g])
            .fold(p.start_leg, f64::min)
    }

    /// Relaxed weights of goal `g`: (distance, energy, time).
    fn weights(&self, g: usize) -> (f64, f64, f64) {
        let p = &self.parts[g];
        let metres = self.relaxed[g] + p.own_length;
        (metres, metres * self.per_metre + p.own_energy, self.relaxed[g] / p.speed + p.own_time)
    }

    /// Goal `g`'s relaxed cost as a share of the tightest budget.
    fn weight(&self, g: usize) -> f64 {
        let (d, e, t) = self.weights(g);
        let share =
            |w: f64, cap: Option<f64>| cap.map_or(0.0, |c| if c > 0.0 { w / c } else { f64::INFINITY });
        share(d, self.distance).max(share(e, self.capacity[self.parts[g].group])).max(share(t, self.deadline))
    }

    /// What `route` spends, by the model.
    fn cost(&self, route: &[usize]) -> Cost {
        let mut c = Cost { deadlines_met: true, ..Cost::default() };
        let mut prev: Option<usize> = None;
        for &g in route {
            let p = &self.parts[g];
            let leg = prev.map_or(p.start_leg, |h| self.leg[h][g]);
            c.length += leg + p.own_length;
            c.time += leg / p.speed + p.own_time;
            c.energy += (leg + p.own_length) * self.per_metre + p.own_energy;
            if p.deadline.is_some_and(|d| c.time > d) {
                c.deadlines_met = false;
            }
            prev = Some(g);
        }
        c
    }

    /// Whether a route of `group` spending `c` keeps its budgets (the distance budget is
    /// the caller's: it is shared).
    fn keeps(&self, group: usize, c: &Cost) -> bool {
        c.deadlines_met
            && self.deadline.is_none_or(|d| c.time <= d)
            && self.capacity[group].is_none_or(|cap| c.energy <= cap)
    }

    /// The cheapest position of `g` in its route: the new route and its cost, the
    /// cheapest that keeps the budgets (given `length` metres on all routes) if
    /// `feasible`, else the cheapest.
    fn insert(
        &self,
        g: usize,
        routes: &[Vec<usize>],
        length: f64,
        feasible: bool,
    ) -> Option<(Vec<usize>, Cost)> {
        let group = self.parts[g].group;
        let route = &routes[group];
        let old = self.cost(route).length;
        let entry = |h: Option<usize>, to: usize| h.map_or(self.parts[to].start_leg, |h| self.leg[h][to]);
        let mut positions: Vec<(f64, usize)> = (0..=route.len())
            .map(|i| {
                let before = i.checked_sub(1).map(|j| route[j]);
                let added = entry(before, g)
                    + route.get(i).map_or(0.0, |&next| self.leg[g][next] - entry(before, next));
                (added, i)
            })
            .collect();
        positions.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, i) in positions {
            let mut r = route.clone();
            r.insert(i, g);
            let c = self.cost(&r);
            let within = self.keeps(group, &c) && self.distance.is_none_or(|d| length - old + c.length <= d);
            if within || !feasible {
                return Some((r, c));
            }
        }
        None
    }

    /// Routes for `subset`, as the branch and bound builds them: each goal in the
    /// model's order, at its cheapest position that keeps the budgets (or its cheapest).
    pub fn routes_of(&self, subset: &[usize]) -> Vec<Vec<usize>> {
        let mut goals = subset.to_vec();
        let rank = |g: usize| self.order.iter().position(|&x| x == g).unwrap_or(usize::MAX);
        goals.sort_by_key(|&g| (rank(g), g));
        let mut routes = vec![Vec::new(); self.capacity.len()];
        let mut length = 0.0;
        for g in goals {
            let group = self.parts[g].group;
            let old = self.cost(&routes[group]).length;
            let placed =
                self.insert(g, &routes, length, true).or_else(|| self.insert(g, &routes, length, false));
            if let Some((r, c)) = placed {
                length += c.length - old;
                routes[group] = r;
            }
        }
        routes
    }

    /// The first selection: goals by utility per marginal cost (the cheapest insertion's
    /// added share of the tightest budget), while one fits; then planned, dropping the
    /// last added until the plan keeps every budget.
    pub fn greedy<P: PathPlanner>(&self, cx: &mut Context<'_, P>) -> Best<P::Path> {
        let mut routes = vec![Vec::new(); self.capacity.len()];
        let mut length = 0.0;
        let mut left: Vec<usize> = self.order.clone();
        let mut added = Vec::new();
        while !left.is_empty() {
            let mut pick: Option<(f64, usize, Vec<usize>, Cost)> = None;
            for (k, &g) in left.iter().enumerate() {
                let group = self.parts[g].group;
                let Some((r, c)) = self.insert(g, &routes, length, true) else { continue };
                let before = self.cost(&routes[group]);
                let share = |w: f64, cap: Option<f64>| cap.map_or(0.0, |c| if c > 0.0 { w / c } else { 0.0 });
                let marginal = share(c.length - before.length, self.distance)
                    .max(share(c.energy - before.energy, self.capacity[group]))
                    .max(share(c.time - before.time, self.deadline));
                let value = self.parts[g].utility / (marginal + 1e-6);
                if pick.as_ref().is_none_or(|p| value > p.0) {
                    pick = Some((value, k, r, c));
                }
            }
            let Some((_, k, r, c)) = pick else { break };
            let g = left.remove(k);
            let group = self.parts[g].group;
            length += c.length - self.cost(&routes[group]).length;
            routes[group] = r;
            added.push(g);
        }
        // The model is an estimate: the plan has the last word.
        loop {
            match cx.check(&routes) {
                Ok((solution, breaches)) if breaches.is_empty() => {
                    return Best { chosen: added, solution: Some(solution) };
                }
                _ => {}
            }
            let Some(g) = added.pop() else { return Best { chosen: Vec::new(), solution: None } };
            for r in &mut routes {
                r.retain(|&x| x != g);
            }
        }
    }

    /// Local improvement on real plans: adds a dropped goal that fits, or swaps one in
    /// for a chosen goal worth less, best utility first, until neither helps or the time
    /// limit is reached.
    pub fn improve<P: PathPlanner>(
        &self,
        cx: &mut Context<'_, P>,
        mut best: Best<P::Path>,
        limits: &Limits,
        started: Instant,
    ) -> Best<P::Path> {
        // Each round adds utility, so there are at most as many rounds as goals.
        for _ in 0..self.parts.len() {
            let mut dropped: Vec<usize> =
                self.order.iter().copied().filter(|g| !best.chosen.contains(g)).collect();
            dropped.sort_by(|&a, &b| self.parts[b].utility.total_cmp(&self.parts[a].utility).then(a.cmp(&b)));
            let mut better = None;
            'goals: for g in dropped {
                let mut by_utility = best.chosen.clone();
                by_utility.sort_by(|&a, &b| {
                    self.parts[a].utility.total_cmp(&self.parts[b].utility).then(a.cmp(&b))
                });
                let swaps = by_utility.into_iter().filter(|&c| self.parts[c].utility < self.parts[g].utility);
                for out in std::iter::once(None).chain(swaps.take(SWAP_TRIES).map(Some)) {
                    if started.elapsed() >= limits.time {
                        return best;
                    }
                    let mut chosen: Vec<usize> =
                        best.chosen.iter().copied().filter(|&c| Some(c) != out).collect();
                    chosen.push(g);
                    let routes = self.routes_of(&chosen);
                    if cx.verdict(&routes).is_ok_and(|b| b.is_empty()) {
                        better = Some((chosen, routes));
                        break 'goals;
                    }
                }
            }
            let Some((chosen, routes)) = better else { break };
            match cx.check(&routes) {
                Ok((solution, breaches)) if breaches.is_empty() => {
                    best = Best { chosen, solution: Some(solution) };
                }
                _ => break,
            }
        }
        best
    }
}

/// The robot of a goal's plan alone, and the goal's part of the model.
fn measure<P: PathPlanner>(
    cx: &mut Context<'_, P>,
    solution: &Solution<P::Path>,
    g: usize,
    per_metre: f64,
) -> (Option<Sym>, Part) {
    let steps = &solution.plan.steps;
    let robot = steps.iter().find_map(|s| match &s.def.body {
        TaskBody::Operator(op) => op.agent.and_then(|i| s.binding.get(i).copied()),
        _ => None,
    });
    let approach_length: f64 = steps.iter().filter_map(|s| s.approach.as_ref()).map(|m| m.length).sum();
    let approach_time: f64 = steps.iter().filter_map(|s| s.approach.as_ref()).map(|m| m.duration).sum();
    let length = solution.plan.length();
    let spent = cx.spent(solution, &[g]);
    let fluent: f64 =
        spent.energy.iter().filter(|(r, _, _)| Some(*r) == robot).map(|(_, used, _)| *used).sum::<f64>()
            - length * per_metre;
    let makespan = solution.plan.makespan();
    let part = Part {
        start_leg: approach_length,
        own_length: length - approach_length,
        own_time: (makespan - approach_time).max(0.0),
        speed: if approach_time > 0.0 && approach_length > 0.0 {
            approach_length / approach_time
        } else {
            1.0
        },
        own_energy: fluent.max(0.0),
        ..Part::default()
    };
    (robot, part)
}

/// The site of goal `g` for `robot`: the first argument of its task (other than the
/// robot) the path planner measures a distance to, and that distance from the start.
fn site_of<P: PathPlanner>(cx: &mut Context<'_, P>, robot: Sym, g: usize) -> Option<(Sym, f64)> {
    let args = cx.goals[g].task.args.clone();
    for &a in args.iter().filter(|&&a| a != robot) {
        cx.stats.information_requests += 1;
        if let Ok(d) = cx.planner.path_planner.information(cx.geometry, &distance(robot, a)) {
            return Some((a, d));
        }
    }
    None
}

fn distance(robot: Sym, site: Sym) -> InformationRequest {
    InformationRequest {
        quantity: Quantity::Distance(
            PropertyRef::new(robot, Property::Position),
            PropertyRef::new(site, Property::Position),
        ),
    }
}

/// Metres between the goals' poses, per route: the path planner places the robot at each
/// site (an attitude request) and measures every other site of the route from there
/// (information requests), less the target's reach. Where a site cannot be reached, the
/// triangle inequality on the distances from the start stands in.
fn legs<P: PathPlanner>(
    cx: &mut Context<'_, P>,
    parts: &[Part],
    sites: &[Option<(Sym, Sym, f64)>],
) -> Vec<Vec<f64>> {
    let n = parts.len();
    let mut leg = vec![vec![f64::INFINITY; n]; n];
    for h in 0..n {
        if !matches!(parts[h].solo, Solo::Fine) {
            continue;
        }
        let same: Vec<usize> = (0..n)
            .filter(|&g| g != h && parts[g].group == parts[h].group && matches!(parts[g].solo, Solo::Fine))
            .collect();
        if same.is_empty() {
            continue;
        }
        let placed = sites[h].and_then(|(robot, site, _)| {
            let request = AttitudeRequest {
                agent: robot,
                action: ActionRef { name: "selection-probe", args: Args::from_slice(&[robot, site]) },
                constraints: Constraints::from_iter([Constraint::reach(robot, site)]),
                then: Constraints::new(),
            };
            cx.stats.probe_requests += 1;
            cx.planner.path_planner.attitude(cx.geometry, &request).ok().map(|s| s.geometry)
        });
        for g in same {
            let measured = match (&placed, sites[h], sites[g]) {
                (Some(at), Some((robot, _, _)), Some((_, site, _))) => {
                    cx.stats.information_requests += 1;
                    cx.planner.path_planner.information(at, &distance(robot, site)).ok()
                }
                _ => None,
            };
            let between = match (measured, sites[h], sites[g]) {
                (Some(d), _, _) => d,
                (None, Some((_, _, dh)), Some((_, _, dg))) => (dg - dh).abs(),
                _ => parts[g].start_leg,
            };
            leg[h][g] = (between - parts[g].offset).max(0.0);
        }
    }
    leg
}

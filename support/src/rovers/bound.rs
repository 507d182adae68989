//! An admissible lower bound on the steps a hybrid Rovers plan still needs, for branch
//! and bound (`--anytime`): each unachieved goal's own actions (sample or image, with
//! its calibration, and the communication: no two goals share one), plus the drive of
//! the goal that needs the longest one, its best rover taken (whichever rover does that
//! goal drives at least that far, so the whole plan does). Distances are breadth-first
//! over each rover's `can_traverse`/`visible` graph, as the path planner drives.

use std::collections::VecDeque;

use htn::waypoints::{Positions, WaypointPlanner};
use htn::{LowerBound, Problem, State, Sym};
use rustc_hash::FxHashMap;

use super::vocabulary::*;

/// Unreachable, in hops.
const FAR: u32 = u32::MAX / 4;

/// A goal, as the bound reads it.
enum Goal {
    Soil(Sym),
    Rock(Sym),
    Image(Sym, Sym),
}

/// A camera that can take an image: its rover, and where it can be calibrated.
struct Camera {
    rover: usize,
    camera: Sym,
    spots: Vec<usize>,
}

/// What the bound precomputes from the problem's facts.
struct Tables {
    goals: Vec<Goal>,
    /// Waypoint index of each object (`usize::MAX` for non-waypoints).
    index: Vec<usize>,
    /// The rovers, in the path planner's order.
    rovers: Vec<Sym>,
    /// `dist[r][a * n + b]`: hops of rover `r` from waypoint `a` to `b`.
    dist: Vec<Vec<u32>>,
    /// `relay[r][a]`: hops of rover `r` from `a` to the nearest waypoint that sees a lander.
    relay: Vec<Vec<u32>>,
    n: usize,
    soil: Vec<usize>,
    rock: Vec<usize>,
    /// The cameras supporting each mode, on imaging rovers.
    cameras: FxHashMap<Sym, Vec<Camera>>,
    /// The waypoints each objective is visible from.
    views: FxHashMap<Sym, Vec<usize>>,
}

/// The bound for `problem` (loaded hybrid), whose rovers `planner` knows.
pub fn lower_bound(problem: &Problem, planner: &WaypointPlanner) -> LowerBound<Positions> {
    let t = tables(problem, planner);
    LowerBound::new(move |state, positions| t.bound(state, positions))
}

fn tables(problem: &Problem, planner: &WaypointPlanner) -> Tables {
    let state = &problem.state;
    let objects = &problem.objects;
    let mut index = vec![usize::MAX; objects.len()];
    let waypoints: Vec<Sym> = objects.of_type(&SCHEMA, <Waypoint as htn::Object>::TYPE).collect();
    for (i, w) in waypoints.iter().enumerate() {
        index[w.0 as usize] = i;
    }
    let n = waypoints.len();
    let mut rovers: Vec<Sym> = objects.of_type(&SCHEMA, <Rover as htn::Object>::TYPE).collect();
    rovers.sort_by_key(|&r| planner.robot_index(r).unwrap_or(usize::MAX));
    let relays: Vec<usize> = state
        .facts(at_lander::ID)
        .flat_map(|l| state.facts(visible::ID).filter(move |v| v.arg(1) == l.arg(1)).map(|v| v.arg(0)))
        .map(|w| index[w.0 as usize])
        .collect();
    let mut dist = Vec::new();
    let mut relay = Vec::new();
    for &r in &rovers {
        let mut into = vec![Vec::new(); n];
        for f in state.facts(can_traverse::ID).filter(|f| f.arg(0) == r) {
            if state.holds(visible::ID, &[f.arg(1), f.arg(2)]) {
                into[index[f.arg(2).0 as usize]].push(index[f.arg(1).0 as usize]);
            }
        }
        // Backwards from each destination `b`: d[a * n + b].
        let mut d = vec![FAR; n * n];
        for b in 0..n {
            d[b * n + b] = 0;
            let mut queue = VecDeque::from([b]);
            while let Some(w) = queue.pop_front() {
                for &a in &into[w] {
                    if d[a * n + b] == FAR {
                        d[a * n + b] = d[w * n + b] + 1;
                        queue.push_back(a);
                    }
                }
            }
        }
        relay.push((0..n).map(|a| relays.iter().map(|&x| d[a * n + x]).min().unwrap_or(FAR)).collect());
        dist.push(d);
    }
    let rover_index = |r: Sym| rovers.iter().position(|&x| x == r);
    let capable = |equipped: htn::PredId| -> Vec<usize> {
        state
            .facts(store_of::ID)
            .filter(|s| state.holds(equipped, &[s.arg(1)]))
            .filter_map(|s| rover_index(s.arg(1)))
            .collect()
    };
    let soil = capable(equipped_for_soil_analysis::ID);
    let rock = capable(equipped_for_rock_analysis::ID);
    let goals = problem
        .tasks
        .tasks()
        .into_iter()
        .filter_map(|t| match t.def.name {
            "get_soil_data" => Some(Goal::Soil(t.args[0])),
            "get_rock_data" => Some(Goal::Rock(t.args[0])),
            "get_image_data" => Some(Goal::Image(t.args[0], t.args[1])),
            _ => None,
        })
        .collect();
    let mut t = Tables {
        goals,
        index,
        rovers,
        dist,
        relay,
        n,
        soil,
        rock,
        cameras: FxHashMap::default(),
        views: FxHashMap::default(),
    };
    for f in state.facts(supports::ID) {
        let cameras = t.cameras_for(state, f.arg(1));
        t.cameras.insert(f.arg(1), cameras);
    }
    for f in state.facts(visible_from::ID) {
        let w = t.at(f.arg(1));
        t.views.entry(f.arg(0)).or_default().push(w);
    }
    t
}

impl Tables {
    fn at(&self, w: Sym) -> usize {
        self.index.get(w.0 as usize).copied().unwrap_or(usize::MAX)
    }

    fn d(&self, r: usize, a: usize, b: usize) -> u32 {
        if a >= self.n || b >= self.n { FAR } else { self.dist[r][a * self.n + b] }
    }

    fn bound(&self, state: &State, positions: &Positions) -> f64 {
        let pos = |r: usize| self.at(positions.get(r).copied().unwrap_or(Sym::NONE));
        let relay = |r: usize, w: usize| self.relay[r].get(w).copied().unwrap_or(FAR);
        let mut actions = 0u32;
        // Each open goal's least drive for each rover that can still achieve it.
        let mut open: Vec<Vec<(usize, u32)>> = Vec::new();
        for goal in &self.goals {
            let mut options = Vec::new();
            let acts = match *goal {
                Goal::Soil(w) | Goal::Rock(w) => {
                    let (done, have, capable) = match goal {
                        Goal::Soil(_) => (communicated_soil_data::ID, have_soil_analysis::ID, &self.soil),
                        _ => (communicated_rock_data::ID, have_rock_analysis::ID, &self.rock),
                    };
                    if state.holds(done, &[w]) {
                        continue;
                    }
                    // A rover holding the analysis is the only one that can send it.
                    options.extend(
                        (0..self.rovers.len())
                            .filter(|&r| state.holds(have, &[self.rovers[r], w]))
                            .map(|r| (r, relay(r, pos(r)))),
                    );
                    if options.is_empty() {
                        let wi = self.at(w);
                        options.extend(
                            capable.iter().map(|&r| (r, self.d(r, pos(r), wi).saturating_add(relay(r, wi)))),
                        );
                        2
                    } else {
                        1
                    }
                }
                Goal::Image(o, m) => {
                    if state.holds(communicated_image_data::ID, &[o, m]) {
                        continue;
                    }
                    self.image(state, o, m, &pos, &mut options)
                }
            };
            options.retain(|&(_, nav)| nav < FAR);
            if options.is_empty() {
                return f64::INFINITY; // no rover can achieve it any more
            }
            actions += acts;
            open.push(options);
        }
        f64::from(actions + self.drive(&open))
    }

    /// The least total drive for the open goals (each with its rovers' least drives):
    /// a goal only one rover can achieve makes that rover drive at least so far; the
    /// rovers' drives add up; and any goal adds its best rover's drive on top of what
    /// the other rovers must drive anyway.
    fn drive(&self, open: &[Vec<(usize, u32)>]) -> u32 {
        let mut forced = vec![0u32; self.rovers.len()];
        for options in open {
            if let [(r, nav)] = options[..] {
                forced[r] = forced[r].max(nav);
            }
        }
        let sum: u32 = forced.iter().sum();
        open.iter()
            .map(|options| {
                options.iter().map(|&(r, nav)| nav.max(forced[r]) + sum - forced[r]).min().unwrap_or(sum)
            })
            .max()
            .unwrap_or(0)
            .max(sum)
    }

    /// The actions the image `(o, m)` still needs, and into `options` each rover's least
    /// drive to achieve it.
    fn image(
        &self,
        state: &State,
        o: Sym,
        m: Sym,
        pos: &dyn Fn(usize) -> usize,
        options: &mut Vec<(usize, u32)>,
    ) -> u32 {
        let relay = |r: usize, w: usize| self.relay[r].get(w).copied().unwrap_or(FAR);
        options.extend(
            (0..self.rovers.len())
                .filter(|&r| state.holds(have_image::ID, &[self.rovers[r], o, m]))
                .map(|r| (r, relay(r, pos(r)))),
        );
        if !options.is_empty() {
            return 1;
        }
        let views = self.views.get(&o).map_or(&[][..], Vec::as_slice);
        let mut acts = u32::MAX;
        for cam in self.cameras.get(&m).map_or(&[][..], Vec::as_slice) {
            let (r, here) = (cam.rover, pos(cam.rover));
            // From a waypoint, the least drive to a view, then to a relay.
            let finish = |from: usize| {
                views.iter().map(|&p| self.d(r, from, p).saturating_add(relay(r, p))).min().unwrap_or(FAR)
            };
            let (a, nav) = if state.holds(calibrated::ID, &[cam.camera, self.rovers[r]]) {
                (2, finish(here))
            } else {
                let nav = cam.spots.iter().map(|&c| self.d(r, here, c).saturating_add(finish(c))).min();
                (3, nav.unwrap_or(FAR))
            };
            if nav < FAR {
                acts = acts.min(a);
            }
            options.push((r, nav));
        }
        if acts == u32::MAX { 0 } else { acts }
    }

    /// The cameras supporting `m` on imaging rovers.
    fn cameras_for(&self, state: &State, m: Sym) -> Vec<Camera> {
        state
            .facts(supports::ID)
            .filter(|f| f.arg(1) == m)
            .flat_map(|f| {
                let camera = f.arg(0);
                state.facts(on_board::ID).filter(move |b| b.arg(0) == camera).map(move |b| (camera, b.arg(1)))
            })
            .filter(|&(_, r)| state.holds(equipped_for_imaging::ID, &[r]))
            .filter_map(|(camera, r)| {
                let rover = self.rovers.iter().position(|&x| x == r)?;
                let spots = state
                    .facts(calibration_target::ID)
                    .filter(|t| t.arg(0) == camera)
                    .flat_map(|t| state.facts(visible_from::ID).filter(move |v| v.arg(0) == t.arg(1)))
                    .map(|v| self.at(v.arg(1)))
                    .collect();
                Some(Camera { rover, camera, spots })
            })
            .collect()
    }
}

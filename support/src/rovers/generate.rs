//! A seeded generator of IPC-2002 Rovers (STRIPS) problems, in the shape of
//! `p01.pddl` .. `p20.pddl`, at any size.
//!
//! Pure functions over geo-planner's deterministic PRNG (`SplitMix64`, through the
//! facade `htn::geo`): the same [`GeneratorParams`] always give the same text.
//!
//! # What is generated
//! - objects: one lander `general`, the three modes `colour high_res low_res`,
//!   `roverN` each with its store `roverNstore`, `waypointN`, `cameraN`,
//!   `objectiveN`;
//! - `visible`: a symmetric, connected graph over waypoints scattered in the
//!   unit square (each joined to its 5 nearest neighbours, then components
//!   bridged by their closest pair);
//! - per rover: `at`, `available`, `store_of`, `empty`, a non-empty set of
//!   `equipped_for_*` facts, and `can_traverse` edges (both directions), a
//!   random spanning tree of a connected region of the `visible` graph
//!   containing the rover's start (50-100% of the waypoints) plus a few extra
//!   `visible` edges inside that region; every `can_traverse` edge is also
//!   `visible`, as `navigate` requires;
//! - `at_soil_sample` / `at_rock_sample` at the goal waypoints and at some
//!   others, `at_lander general W`, `channel_free general`;
//! - per camera: `on_board` (an imaging rover; imaging rovers get cameras
//!   round-robin), `calibration_target` (an objective), a non-empty set of
//!   `supports` modes; per objective: `visible_from` a non-empty set of waypoints.
//!
//! # Solvability guarantee
//! Every goal is reachable, and the conjunction of all goals is solvable:
//! - every rover's region contains a waypoint `visible` to the lander's
//!   waypoint (a *communication waypoint*), and the region is connected by
//!   `can_traverse` edges that are also `visible`, so the rover can move
//!   between any two waypoints of it;
//! - `communicated_soil_data W` (resp. rock) is a goal only if `W` has a soil
//!   (rock) sample and lies in the region of a soil- (rock-) equipped rover;
//! - `communicated_image_data O M` is a goal only if some imaging rover
//!   carries a camera supporting `M` whose calibration target is
//!   `visible_from` a waypoint of the rover's region, and `O` is `visible_from`
//!   a waypoint of that region;
//! - goals do not compete for resources: a sample is needed by one goal only,
//!   a full store can always be emptied with `drop`, a camera can be
//!   recalibrated, and `channel_free` / `available` are restored by every
//!   communication.
//!
//! [`generate_with_witness`] also returns a plan built from these witnesses
//! (one goal after another, navigation along the rover's tree), a
//! constructive proof that a checker can replay.
//!
//! Requested goal counts are upper bounds: they are met unless the instance
//! has fewer feasible candidates (e.g. more soil goals than waypoints reached
//! by soil-equipped rovers); [`Generated::goals`] gives the number written.

use std::collections::VecDeque;
use std::fmt::Write as _;

use htn::geo::generate::SplitMix64;

/// The size and seed of a generated problem.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GeneratorParams {
    /// PRNG seed; the problem is named `roverprob<seed>`.
    pub seed: u64,
    /// Number of rovers (at least 1 is generated).
    pub rovers: usize,
    /// Number of waypoints (at least 2 are generated).
    pub waypoints: usize,
    /// Number of cameras (none when there are no objectives).
    pub cameras: usize,
    /// Number of objectives.
    pub objectives: usize,
    /// Requested `communicated_soil_data` goals (an upper bound).
    pub soil_goals: usize,
    /// Requested `communicated_rock_data` goals (an upper bound).
    pub rock_goals: usize,
    /// Requested `communicated_image_data` goals (an upper bound).
    pub image_goals: usize,
}

impl GeneratorParams {
    /// Total requested goals.
    pub fn goals(&self) -> usize {
        self.soil_goals + self.rock_goals + self.image_goals
    }
}

/// Scale factors of the benchmark ladder: 1x, 2x, 4x, 8x the size of `p20`.
pub const PRESET_LADDER: [u32; 4] = [1, 2, 4, 8];

/// Parameters `scale` times the size of IPC `p20` (8 rovers, 25 waypoints,
/// 7 cameras, 8 objectives, 20 goals: 6 soil, 9 rock, 5 image), seeded with
/// `scale`. `preset(8)` has 64 rovers, 200 waypoints and 160 goals.
/// A scale of 0 is treated as 1.
pub fn preset(scale: u32) -> GeneratorParams {
    let n = scale.max(1) as usize;
    GeneratorParams {
        seed: 7182 + u64::from(scale.max(1)),
        rovers: 8 * n,
        waypoints: 25 * n,
        cameras: 7 * n,
        objectives: 8 * n,
        soil_goals: 6 * n,
        rock_goals: 9 * n,
        image_goals: 5 * n,
    }
}

/// A generated problem with its witness plan.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    /// The problem in PDDL.
    pub problem: String,
    /// A valid plan for it in IPC format, one `(action arg ...)` per line.
    pub witness_plan: String,
    /// Number of goals written (at most [`GeneratorParams::goals`]).
    pub goals: usize,
}

/// Generates a Rovers problem (PDDL text) for the IPC-2002 STRIPS domain.
pub fn generate(params: &GeneratorParams) -> String {
    generate_with_witness(params).problem
}

/// geo-planner's SplitMix64 (one generator for maps and problems), with the draws the
/// problem generator needs.
#[derive(Debug, Clone)]
struct Rng(SplitMix64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        self.0.unit()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            v.swap(i, self.below(i + 1));
        }
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> Option<&'a T> {
        if v.is_empty() { None } else { Some(&v[self.below(v.len())]) }
    }
}

const MODES: [&str; 3] = ["colour", "high_res", "low_res"];

struct Rover {
    start: usize,
    soil: bool,
    rock: bool,
    imaging: bool,
    in_region: Vec<bool>,
    /// Undirected `can_traverse` edges (a < b), in generation order.
    edges: Vec<(usize, usize)>,
    adj: Vec<Vec<usize>>,
}

struct Camera {
    rover: usize,
    target: usize,
    modes: [bool; 3],
}

enum Goal {
    Soil(usize, usize),
    Rock(usize, usize),
    /// objective, mode, rover, camera
    Image(usize, usize, usize, usize),
}

/// Shortest path from `from` to the nearest waypoint satisfying `ok` over
/// `adj` (breadth-first), as the list of waypoints after `from`.
fn path_to(adj: &[Vec<usize>], from: usize, ok: impl Fn(usize) -> bool) -> Option<Vec<usize>> {
    let mut prev = vec![usize::MAX; adj.len()];
    prev[from] = from;
    let mut queue = VecDeque::from([from]);
    while let Some(u) = queue.pop_front() {
        if ok(u) {
            let mut path = Vec::new();
            let mut v = u;
            while v != from {
                path.push(v);
                v = prev[v];
            }
            path.reverse();
            return Some(path);
        }
        for &v in &adj[u] {
            if prev[v] == usize::MAX {
                prev[v] = u;
                queue.push_back(v);
            }
        }
    }
    None
}

/// Generates a problem and a witness plan proving its goals solvable.
pub fn generate_with_witness(params: &GeneratorParams) -> Generated {
    let mut rng = Rng(SplitMix64::new(params.seed ^ 0x5EED_C0FF_EE00_1234));
    let nw = params.waypoints.max(2);
    let nr = params.rovers.max(1);
    let no = params.objectives;
    let nc = if no == 0 { 0 } else { params.cameras };

    // Waypoints in the unit square; `visible` = 3 nearest neighbours, bridged.
    let pos: Vec<(f64, f64)> = (0..nw).map(|_| (rng.unit(), rng.unit())).collect();
    let d2 = |a: usize, b: usize| {
        let (dx, dy) = (pos[a].0 - pos[b].0, pos[a].1 - pos[b].1);
        dx * dx + dy * dy
    };
    let knn: Vec<(usize, usize)> = (0..nw)
        .flat_map(|a| {
            let mut others: Vec<usize> = (0..nw).filter(|&b| b != a).collect();
            others.sort_by(|&x, &y| d2(a, x).total_cmp(&d2(a, y)));
            others.truncate(5);
            others.into_iter().map(move |b| (a, b))
        })
        .collect();
    let mut vis = vec![vec![false; nw]; nw];
    for (a, b) in knn {
        vis[a][b] = true;
        vis[b][a] = true;
    }
    loop {
        // Grow the component of waypoint 0; bridge it to the closest outsider.
        let mut seen = vec![false; nw];
        seen[0] = true;
        let mut stack = vec![0];
        while let Some(u) = stack.pop() {
            for v in 0..nw {
                if vis[u][v] && !seen[v] {
                    seen[v] = true;
                    stack.push(v);
                }
            }
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for a in (0..nw).filter(|&a| seen[a]) {
            for b in (0..nw).filter(|&b| !seen[b]) {
                if best.is_none_or(|(d, _, _)| d2(a, b) < d) {
                    best = Some((d2(a, b), a, b));
                }
            }
        }
        match best {
            Some((_, a, b)) => {
                vis[a][b] = true;
                vis[b][a] = true;
            }
            None => break,
        }
    }
    let vis_adj: Vec<Vec<usize>> = (0..nw).map(|a| (0..nw).filter(|&b| vis[a][b]).collect()).collect();

    let lander = rng.below(nw);
    let comm = |w: usize| vis[w][lander];

    // Rovers: equipment, start, region (random tree + a few extra edges).
    let mut rovers: Vec<Rover> = (0..nr)
        .map(|_| {
            let (mut soil, mut rock, mut imaging) = (rng.chance(0.5), rng.chance(0.5), rng.chance(0.6));
            if !(soil || rock || imaging) {
                match rng.below(3) {
                    0 => soil = true,
                    1 => rock = true,
                    _ => imaging = true,
                }
            }
            let start = rng.below(nw);
            let target = nw / 2 + rng.below(nw - nw / 2 + 1);
            let mut in_region = vec![false; nw];
            in_region[start] = true;
            let mut size = 1;
            let mut edges = Vec::new();
            let mut frontier: Vec<(usize, usize)> = vis_adj[start].iter().map(|&b| (start, b)).collect();
            let mut has_comm = comm(start);
            while (size < target || !has_comm) && !frontier.is_empty() {
                let (a, b) = frontier.swap_remove(rng.below(frontier.len()));
                if in_region[b] {
                    continue;
                }
                in_region[b] = true;
                size += 1;
                has_comm |= comm(b);
                edges.push((a.min(b), a.max(b)));
                frontier.extend(vis_adj[b].iter().filter(|&&c| !in_region[c]).map(|&c| (b, c)));
            }
            for a in (0..nw).filter(|&a| in_region[a]) {
                for &b in vis_adj[a].iter().filter(|&&b| b > a && in_region[b]) {
                    if !edges.contains(&(a, b)) && rng.chance(0.2) {
                        edges.push((a, b));
                    }
                }
            }
            let mut adj = vec![Vec::new(); nw];
            for &(a, b) in &edges {
                adj[a].push(b);
                adj[b].push(a);
            }
            Rover { start, soil, rock, imaging, in_region, edges, adj }
        })
        .collect();
    // At least one rover of each kind of equipment.
    for need in 0..3 {
        let has = |r: &Rover| [r.soil, r.rock, r.imaging][need];
        if !rovers.iter().any(has) {
            let r = &mut rovers[rng.below(nr)];
            match need {
                0 => r.soil = true,
                1 => r.rock = true,
                _ => r.imaging = true,
            }
        }
    }

    // Cameras round-robin over the imaging rovers, in random order.
    let mut imagers: Vec<usize> = (0..nr).filter(|&r| rovers[r].imaging).collect();
    rng.shuffle(&mut imagers);
    let cameras: Vec<Camera> = (0..nc)
        .map(|c| {
            let mut modes = [rng.chance(0.6), rng.chance(0.6), rng.chance(0.6)];
            if !modes.iter().any(|&m| m) {
                modes[rng.below(3)] = true;
            }
            Camera { rover: imagers[c % imagers.len()], target: rng.below(no), modes }
        })
        .collect();
    let visible_from: Vec<Vec<bool>> = (0..no)
        .map(|_| {
            let mut v: Vec<bool> = (0..nw).map(|_| rng.chance(0.5)).collect();
            v[rng.below(nw)] = true;
            v
        })
        .collect();

    // Goals among the feasible candidates, each with its witness rover.
    let mut goals = Vec::new();
    let mut soil_at = vec![false; nw];
    let mut rock_at = vec![false; nw];
    for (kind, wanted) in [(0, params.soil_goals), (1, params.rock_goals)] {
        let mut cands: Vec<(usize, usize)> = (0..nw)
            .filter_map(|w| {
                let able: Vec<usize> = (0..nr)
                    .filter(|&r| {
                        let rv = &rovers[r];
                        rv.in_region[w] && if kind == 0 { rv.soil } else { rv.rock }
                    })
                    .collect();
                rng.pick(&able).map(|&r| (w, r))
            })
            .collect();
        rng.shuffle(&mut cands);
        cands.truncate(wanted);
        cands.sort_unstable();
        for (w, r) in cands {
            if kind == 0 {
                soil_at[w] = true;
                goals.push(Goal::Soil(w, r));
            } else {
                rock_at[w] = true;
                goals.push(Goal::Rock(w, r));
            }
        }
    }
    for w in 0..nw {
        soil_at[w] |= rng.chance(0.3);
        rock_at[w] |= rng.chance(0.3);
    }
    let mut cands = Vec::new();
    for o in 0..no {
        for m in 0..3 {
            let able: Vec<(usize, usize)> = cameras
                .iter()
                .enumerate()
                .filter(|(_, c)| {
                    let region = &rovers[c.rover].in_region;
                    let sees = |t: usize| (0..nw).any(|w| region[w] && visible_from[t][w]);
                    c.modes[m] && sees(c.target) && sees(o)
                })
                .map(|(i, c)| (c.rover, i))
                .collect();
            if let Some(&(r, c)) = rng.pick(&able) {
                cands.push(Goal::Image(o, m, r, c));
            }
        }
    }
    rng.shuffle(&mut cands);
    cands.truncate(params.image_goals);
    cands.sort_by_key(|g| match g {
        Goal::Image(o, m, ..) => (*o, *m),
        _ => (0, 0),
    });
    goals.extend(cands);
    rng.shuffle(&mut goals);

    let problem = write_problem(
        params.seed,
        &rovers,
        &cameras,
        &vis_adj,
        &visible_from,
        lander,
        &soil_at,
        &rock_at,
        &goals,
    );
    let witness_plan = witness(&rovers, &cameras, &visible_from, &vis, lander, &goals);
    Generated { problem, witness_plan, goals: goals.len() }
}

#[allow(clippy::too_many_arguments)]
fn write_problem(
    seed: u64,
    rovers: &[Rover],
    cameras: &[Camera],
    vis_adj: &[Vec<usize>],
    visible_from: &[Vec<bool>],
    lander: usize,
    soil_at: &[bool],
    rock_at: &[bool],
    goals: &[Goal],
) -> String {
    let nw = vis_adj.len();
    let mut s = String::new();
    let list = |prefix: &str, n: usize, suffix: &str| -> String {
        (0..n).map(|i| format!("{prefix}{i}{suffix}")).collect::<Vec<_>>().join(" ")
    };
    let _ = writeln!(s, "(define (problem roverprob{seed}) (:domain Rover)\n(:objects");
    let _ = writeln!(s, "\tgeneral - Lander\n\tcolour high_res low_res - Mode");
    let _ = writeln!(s, "\t{} - Rover", list("rover", rovers.len(), ""));
    let _ = writeln!(s, "\t{} - Store", list("rover", rovers.len(), "store"));
    let _ = writeln!(s, "\t{} - Waypoint", list("waypoint", nw, ""));
    if !cameras.is_empty() {
        let _ = writeln!(s, "\t{} - Camera", list("camera", cameras.len(), ""));
    }
    if !visible_from.is_empty() {
        let _ = writeln!(s, "\t{} - Objective", list("objective", visible_from.len(), ""));
    }
    let _ = writeln!(s, "\t)\n(:init");
    for (a, adj) in vis_adj.iter().enumerate() {
        for &b in adj.iter().filter(|&&b| b > a) {
            let _ = writeln!(s, "\t(visible waypoint{a} waypoint{b})");
            let _ = writeln!(s, "\t(visible waypoint{b} waypoint{a})");
        }
    }
    for w in 0..nw {
        if soil_at[w] {
            let _ = writeln!(s, "\t(at_soil_sample waypoint{w})");
        }
        if rock_at[w] {
            let _ = writeln!(s, "\t(at_rock_sample waypoint{w})");
        }
    }
    let _ = writeln!(s, "\t(at_lander general waypoint{lander})\n\t(channel_free general)");
    for (i, r) in rovers.iter().enumerate() {
        let _ = writeln!(s, "\t(at rover{i} waypoint{})\n\t(available rover{i})", r.start);
        let _ = writeln!(s, "\t(store_of rover{i}store rover{i})\n\t(empty rover{i}store)");
        for (on, what) in [(r.soil, "soil"), (r.rock, "rock"), (r.imaging, "imaging")] {
            if on {
                let sep = if what == "imaging" { "" } else { "_analysis" };
                let _ = writeln!(s, "\t(equipped_for_{what}{sep} rover{i})");
            }
        }
    }
    for (i, r) in rovers.iter().enumerate() {
        for &(a, b) in &r.edges {
            let _ = writeln!(s, "\t(can_traverse rover{i} waypoint{a} waypoint{b})");
            let _ = writeln!(s, "\t(can_traverse rover{i} waypoint{b} waypoint{a})");
        }
    }
    for (i, c) in cameras.iter().enumerate() {
        let _ = writeln!(s, "\t(on_board camera{i} rover{})", c.rover);
        let _ = writeln!(s, "\t(calibration_target camera{i} objective{})", c.target);
        for (_, name) in MODES.iter().enumerate().filter(|(m, _)| c.modes[*m]) {
            let _ = writeln!(s, "\t(supports camera{i} {name})");
        }
    }
    for (o, v) in visible_from.iter().enumerate() {
        for w in (0..nw).filter(|&w| v[w]) {
            let _ = writeln!(s, "\t(visible_from objective{o} waypoint{w})");
        }
    }
    let _ = writeln!(s, ")\n\n(:goal (and");
    for g in goals {
        let _ = match g {
            Goal::Soil(w, _) => writeln!(s, "(communicated_soil_data waypoint{w})"),
            Goal::Rock(w, _) => writeln!(s, "(communicated_rock_data waypoint{w})"),
            Goal::Image(o, m, ..) => {
                writeln!(s, "(communicated_image_data objective{o} {})", MODES[*m])
            }
        };
    }
    let _ = writeln!(s, "\t)\n)\n)");
    s
}

/// A plan achieving `goals` one after another with their witness rovers.
fn witness(
    rovers: &[Rover],
    cameras: &[Camera],
    visible_from: &[Vec<bool>],
    vis: &[Vec<bool>],
    lander: usize,
    goals: &[Goal],
) -> String {
    let mut at: Vec<usize> = rovers.iter().map(|r| r.start).collect();
    let mut full = vec![false; rovers.len()];
    let mut plan = String::new();
    let go = |plan: &mut String, at: &mut [usize], r: usize, ok: &dyn Fn(usize) -> bool| {
        // The generator only asks for places inside the region, so a path exists.
        let path = path_to(&rovers[r].adj, at[r], ok).unwrap_or_default();
        for w in path {
            let _ = writeln!(plan, "(navigate rover{r} waypoint{} waypoint{w})", at[r]);
            at[r] = w;
        }
    };
    let comm = |w: usize| vis[w][lander];
    for g in goals {
        match *g {
            Goal::Soil(w, r) | Goal::Rock(w, r) => {
                let kind = if matches!(g, Goal::Soil(..)) { "soil" } else { "rock" };
                if full[r] {
                    let _ = writeln!(plan, "(drop rover{r} rover{r}store)");
                }
                go(&mut plan, &mut at, r, &|x| x == w);
                let _ = writeln!(plan, "(sample_{kind} rover{r} rover{r}store waypoint{w})");
                full[r] = true;
                go(&mut plan, &mut at, r, &comm);
                let _ = writeln!(
                    plan,
                    "(communicate_{kind}_data rover{r} general waypoint{w} waypoint{} waypoint{lander})",
                    at[r]
                );
            }
            Goal::Image(o, m, r, c) => {
                let t = cameras[c].target;
                go(&mut plan, &mut at, r, &|x| visible_from[t][x]);
                let _ = writeln!(plan, "(calibrate rover{r} camera{c} objective{t} waypoint{})", at[r]);
                go(&mut plan, &mut at, r, &|x| visible_from[o][x]);
                let _ = writeln!(
                    plan,
                    "(take_image rover{r} waypoint{} objective{o} camera{c} {})",
                    at[r], MODES[m]
                );
                go(&mut plan, &mut at, r, &comm);
                let _ = writeln!(
                    plan,
                    "(communicate_image_data rover{r} general objective{o} {} waypoint{} waypoint{lander})",
                    MODES[m], at[r]
                );
            }
        }
    }
    plan
}

/// The IPC-2002 Rovers STRIPS domain (`StripsRover.pddl`, the repository's
/// `data/rovers-ipc2002/domain.pddl`), compiled in: the domain the Rovers HTN operators
/// were written from, for tests, for checking a `--domain` file against, and for writing
/// self-contained benchmark sets next to generated problems.
pub const ROVERS_DOMAIN: &str = include_str!("../../../data/rovers-ipc2002/domain.pddl");

#[cfg(test)]
mod tests {
    use super::*;
    use htn::pddl::{Problem, parse_domain, parse_problem};

    fn parsed(params: &GeneratorParams) -> Problem {
        let domain = parse_domain(ROVERS_DOMAIN).unwrap();
        domain.check().unwrap();
        let text = generate(params);
        let p = parse_problem(&text).unwrap_or_else(|e| panic!("{e}"));
        p.check(&domain).unwrap_or_else(|e| panic!("{e}"));
        p
    }

    fn facts<'a>(p: &'a Problem, pred: &str) -> Vec<Vec<&'a str>> {
        p.init
            .iter()
            .filter(|a| a.predicate == pred)
            .map(|a| a.args.iter().map(|n| n.name.as_str()).collect())
            .collect()
    }

    #[test]
    fn presets_parse_check_and_meet_their_goal_counts() {
        for scale in PRESET_LADDER {
            let params = preset(scale);
            let p = parsed(&params);
            assert_eq!(p.goal.len(), params.goals(), "scale {scale}");
            let g = generate_with_witness(&params);
            assert_eq!(g.goals, params.goals());
            let distinct: std::collections::HashSet<_> = p.goal.iter().map(|g| &g.atom).collect();
            assert_eq!(distinct.len(), p.goal.len(), "duplicate goals");
        }
        assert_eq!(preset(8).goals(), 160);
        assert_eq!(preset(8).waypoints, 200);
    }

    #[test]
    fn is_deterministic_per_seed() {
        let a = preset(2);
        assert_eq!(generate(&a), generate(&a));
        let b = GeneratorParams { seed: 99, ..a.clone() };
        assert_ne!(generate(&a), generate(&b));
    }

    #[test]
    fn shape_matches_the_ipc_files() {
        let p = parsed(&preset(1));
        assert_eq!(p.name, "roverprob7183");
        assert_eq!(p.domain.name, "rover");
        assert_eq!(facts(&p, "channel_free"), vec![vec!["general"]]);
        assert_eq!(facts(&p, "at_lander").len(), 1);
        assert_eq!(facts(&p, "available").len(), 8);
        assert_eq!(facts(&p, "empty").len(), 8);
        assert_eq!(facts(&p, "store_of").len(), 8);
        assert_eq!(facts(&p, "on_board").len(), 7);
        assert_eq!(facts(&p, "calibration_target").len(), 7);
        let ty = |n: &str| p.objects.iter().find(|o| o.name == n).unwrap().ty.clone();
        assert_eq!(ty("general"), "lander");
        assert_eq!(ty("rover7store"), "store");
        assert_eq!(ty("waypoint24"), "waypoint");
    }

    #[test]
    fn every_rover_region_is_connected_visible_and_reaches_a_comm_waypoint() {
        for params in [preset(1), preset(4), GeneratorParams { seed: 5, ..preset(2) }] {
            let p = parsed(&params);
            let visible: std::collections::HashSet<(&str, &str)> =
                facts(&p, "visible").into_iter().map(|f| (f[0], f[1])).collect();
            let lander = facts(&p, "at_lander")[0][1];
            let mut adj: std::collections::HashMap<&str, std::collections::HashMap<&str, Vec<&str>>> =
                std::collections::HashMap::new();
            for f in facts(&p, "can_traverse") {
                assert!(visible.contains(&(f[1], f[2])), "can_traverse not visible: {f:?}");
                adj.entry(f[0]).or_default().entry(f[1]).or_default().push(f[2]);
            }
            // `visible` itself is symmetric and connected.
            let mut seen = std::collections::HashSet::from(["waypoint0"]);
            let mut stack = vec!["waypoint0"];
            while let Some(u) = stack.pop() {
                for &(a, b) in &visible {
                    assert!(visible.contains(&(b, a)));
                    if a == u && seen.insert(b) {
                        stack.push(b);
                    }
                }
            }
            assert_eq!(seen.len(), params.waypoints);
            for f in facts(&p, "at") {
                let (rover, start) = (f[0], f[1]);
                let g = adj.remove(rover).unwrap_or_default();
                let mut seen = std::collections::HashSet::from([start]);
                let mut stack = vec![start];
                while let Some(u) = stack.pop() {
                    for &v in g.get(u).into_iter().flatten() {
                        if seen.insert(v) {
                            stack.push(v);
                        }
                    }
                }
                // Every waypoint the rover may traverse is reachable from its start.
                assert!(g.keys().all(|w| seen.contains(w)), "{rover} region not connected");
                assert!(
                    seen.iter().any(|w| visible.contains(&(*w, lander))),
                    "{rover} cannot reach a waypoint visible to the lander"
                );
                assert!(seen.len() >= params.waypoints / 2, "{rover} region too small");
            }
        }
    }

    #[test]
    fn degenerate_parameters_do_not_panic() {
        let tiny = GeneratorParams {
            seed: 1,
            rovers: 0,
            waypoints: 0,
            cameras: 3,
            objectives: 0,
            soil_goals: 5,
            rock_goals: 5,
            image_goals: 5,
        };
        let p = parsed(&tiny);
        assert!(p.goal.len() <= 4, "at most 2 soil + 2 rock goals on 2 waypoints");
        let g = generate_with_witness(&tiny);
        assert_eq!(g.goals, p.goal.len());
    }
}

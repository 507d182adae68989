//! Fast failure: before any search, whether each Rovers goal can be reached at all, on a
//! relaxation of the problem (deletes ignored, each goal alone): symbolically (a sample
//! there, a rover equipped for it, a camera supporting the mode) and through each rover's
//! waypoint graph (`can_traverse` and `visible`, as `navigate` needs: to the sample or the
//! views, then on to a waypoint visible from the lander). A goal that fails here has no
//! plan in the PDDL domain, hence none in the HTN: the search would only prove it slowly.

use std::collections::{HashMap, HashSet, VecDeque};

use htn::pddl::{self, GroundLiteral, Span};

/// A goal that no plan reaches, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unreachable {
    /// Where the goal is written.
    pub span: Span,
    /// The goal, `(communicated_soil_data waypoint7)`.
    pub goal: String,
    /// Why it cannot be reached.
    pub why: String,
}

impl std::fmt::Display for Unreachable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "goal `{}` cannot be reached: {}", self.goal, self.why)
    }
}

/// A fact's arguments, padded with `""` (Rovers predicates have at most 3), so that
/// looking one up allocates nothing.
type Key<'a> = (&'a str, [&'a str; 3]);

fn key<'a>(pred: &'a str, args: &[&'a str]) -> Option<Key<'a>> {
    let mut k = [""; 3];
    for (slot, a) in k.iter_mut().zip(args) {
        *slot = a;
    }
    (args.len() <= 3).then_some((pred, k))
}

/// The facts of `:init`, indexed for the questions below.
struct Facts<'a> {
    set: HashSet<Key<'a>>,
    by_pred: HashMap<&'a str, Vec<Vec<&'a str>>>,
}

impl<'a> Facts<'a> {
    fn new(problem: &'a pddl::Problem) -> Self {
        let mut set = HashSet::new();
        let mut by_pred: HashMap<&str, Vec<Vec<&str>>> = HashMap::new();
        for a in &problem.init {
            let args: Vec<&str> = a.args.iter().map(|n| n.name.as_str()).collect();
            set.extend(key(&a.predicate, &args));
            by_pred.entry(a.predicate.as_str()).or_default().push(args);
        }
        Facts { set, by_pred }
    }

    fn holds(&self, pred: &str, args: &[&str]) -> bool {
        key(pred, args).is_some_and(|k| self.set.contains(&k))
    }

    fn all(&self, pred: &str) -> &[Vec<&'a str>] {
        self.by_pred.get(pred).map_or(&[], Vec::as_slice)
    }

    /// The second arguments of `pred(first, _)`.
    fn seconds(&self, pred: &str, first: &str) -> Vec<&'a str> {
        self.all(pred).iter().filter(|a| a.len() == 2 && a[0] == first).map(|a| a[1]).collect()
    }
}

/// What a rover can do in the relaxed problem.
struct Rover<'a> {
    name: &'a str,
    start: Option<&'a str>,
    available: bool,
    has_store: bool,
    /// Waypoint -> neighbours it can drive to.
    graph: HashMap<&'a str, Vec<&'a str>>,
    /// Every waypoint reachable from the start.
    from_start: HashSet<&'a str>,
}

impl<'a> Rover<'a> {
    /// Every waypoint reachable from `from` (included).
    fn reach(&self, from: impl IntoIterator<Item = &'a str>) -> HashSet<&'a str> {
        let mut seen: HashSet<&str> = HashSet::new();
        let mut queue: VecDeque<&str> = VecDeque::new();
        for w in from {
            if seen.insert(w) {
                queue.push_back(w);
            }
        }
        while let Some(u) = queue.pop_front() {
            for &v in self.graph.get(u).into_iter().flatten() {
                if seen.insert(v) {
                    queue.push_back(v);
                }
            }
        }
        seen
    }
}

/// Lists names for a message: `rover0, rover2` (at most 6, then `...`).
fn names<'s>(v: impl IntoIterator<Item = &'s str>) -> String {
    let v: Vec<&str> = v.into_iter().collect();
    let mut s = v.iter().take(6).copied().collect::<Vec<_>>().join(", ");
    if v.len() > 6 {
        s += ", ...";
    }
    s
}

/// The goals of `problem` that no plan can reach, each with the reason.
pub fn unreachable_goals(problem: &pddl::Problem) -> Vec<Unreachable> {
    let facts = Facts::new(problem);
    // Each rover's drivable edges: `can_traverse` and `visible`, as `navigate` needs.
    let mut graphs: HashMap<&str, HashMap<&str, Vec<&str>>> = HashMap::new();
    for a in facts.all("can_traverse") {
        if a.len() == 3 && facts.holds("visible", &[a[1], a[2]]) {
            graphs.entry(a[0]).or_default().entry(a[1]).or_default().push(a[2]);
        }
    }
    let stored: HashSet<&str> = facts.all("store_of").iter().filter(|a| a.len() == 2).map(|a| a[1]).collect();
    let rovers: Vec<Rover> = problem
        .objects
        .iter()
        .filter(|o| o.ty == "rover")
        .map(|o| {
            let name = o.name.as_str();
            let mut rover = Rover {
                name,
                start: facts.seconds("at", name).first().copied(),
                available: facts.holds("available", &[name]),
                has_store: stored.contains(name),
                graph: graphs.remove(name).unwrap_or_default(),
                from_start: HashSet::new(),
            };
            rover.from_start = rover.reach(rover.start);
            rover
        })
        .collect();
    let landers: Vec<&str> = facts.all("at_lander").iter().filter(|a| a.len() == 2).map(|a| a[1]).collect();
    // Where a rover can talk to a lander from.
    let relays: HashSet<&str> = facts
        .all("visible")
        .iter()
        .filter(|a| a.len() == 2 && landers.contains(&a[1]))
        .map(|a| a[0])
        .collect();
    let mut out = Vec::new();
    for goal in &problem.goal {
        if !goal.positive {
            continue; // refused when loading, with its own message
        }
        let args: Vec<&str> = goal.atom.args.iter().map(|n| n.name.as_str()).collect();
        if facts.holds(&goal.atom.predicate, &args) {
            continue;
        }
        let why = if landers.is_empty() {
            Some("no lander is placed (no `(at_lander ...)` in :init), so no data can be sent".to_owned())
        } else if relays.is_empty() {
            Some(format!(
                "no waypoint is visible from the lander's waypoint {} (no `(visible W {})` in :init), so no data can be sent",
                names(landers.iter().copied()),
                landers[0]
            ))
        } else {
            match (goal.atom.predicate.as_str(), args.as_slice()) {
                ("communicated_soil_data", &[w]) => sample(&facts, &rovers, &relays, "soil", w),
                ("communicated_rock_data", &[w]) => sample(&facts, &rovers, &relays, "rock", w),
                ("communicated_image_data", &[o, m]) => image(&facts, &rovers, &relays, o, m),
                _ => None, // not a Rovers goal: refused when loading
            }
        };
        if let Some(why) = why {
            out.push(Unreachable { span: goal.span, goal: show(goal), why });
        }
    }
    out
}

fn show(goal: &GroundLiteral) -> String {
    let mut s = format!("({}", goal.atom.predicate);
    for a in &goal.atom.args {
        s += " ";
        s += &a.name;
    }
    s + ")"
}

/// Why `communicated_<kind>_data w` cannot be reached, if it cannot.
fn sample(facts: &Facts, rovers: &[Rover], relays: &HashSet<&str>, kind: &str, w: &str) -> Option<String> {
    if !facts.holds(&format!("at_{kind}_sample"), &[w]) {
        return Some(format!("there is no {kind} sample at {w} (no `(at_{kind}_sample {w})` in :init)"));
    }
    let equipped = format!("equipped_for_{kind}_analysis");
    let able: Vec<&Rover> = rovers.iter().filter(|r| facts.holds(&equipped, &[r.name])).collect();
    if able.is_empty() {
        return Some(format!("no rover is equipped for {kind} analysis (no `({equipped} ...)` in :init)"));
    }
    let stored: Vec<&&Rover> = able.iter().filter(|r| r.has_store).collect();
    if stored.is_empty() {
        return Some(format!(
            "no rover equipped for {kind} analysis has a store (`store_of`): {}",
            names(able.iter().map(|r| r.name))
        ));
    }
    let ready: Vec<&&&Rover> = stored.iter().filter(|r| r.available && r.start.is_some()).collect();
    if ready.is_empty() {
        return Some(format!(
            "no rover equipped for {kind} analysis is both `available` and placed (`at`): {}",
            names(stored.iter().map(|r| r.name))
        ));
    }
    let there: Vec<&&&&Rover> = ready.iter().filter(|r| r.from_start.contains(w)).collect();
    if there.is_empty() {
        return Some(format!(
            "no rover equipped for {kind} analysis ({}) can traverse to {w}: no chain of `can_traverse` edges that are also `visible` leads there from where they start",
            names(ready.iter().map(|r| r.name))
        ));
    }
    if there.iter().any(|r| r.reach([w]).iter().any(|x| relays.contains(x))) {
        return None;
    }
    Some(format!(
        "{} can sample {w} but cannot traverse from there to any waypoint visible from the lander ({})",
        names(there.iter().map(|r| r.name)),
        names(sorted(relays))
    ))
}

fn sorted<'a>(s: &HashSet<&'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = s.iter().copied().collect();
    v.sort_unstable();
    v
}

/// Why `communicated_image_data o m` cannot be reached, if it cannot.
fn image(facts: &Facts, rovers: &[Rover], relays: &HashSet<&str>, o: &str, m: &str) -> Option<String> {
    let views: HashSet<&str> = facts.seconds("visible_from", o).into_iter().collect();
    if views.is_empty() {
        return Some(format!("{o} is visible from no waypoint (no `(visible_from {o} ...)` in :init)"));
    }
    let cameras: Vec<&str> =
        facts.all("supports").iter().filter(|a| a.len() == 2 && a[1] == m).map(|a| a[0]).collect();
    if cameras.is_empty() {
        return Some(format!("no camera supports the mode {m} (no `(supports ... {m})` in :init)"));
    }
    // (camera, rover) pairs: the camera on board an imaging rover that can move.
    let mut pairs = Vec::new();
    for &c in &cameras {
        for r in rovers.iter().filter(|r| facts.holds("on_board", &[c, r.name])) {
            if facts.holds("equipped_for_imaging", &[r.name]) && r.available && r.start.is_some() {
                pairs.push((c, r));
            }
        }
    }
    if pairs.is_empty() {
        return Some(format!(
            "no camera supporting {m} ({}) is on board an `available`, placed rover equipped for imaging",
            names(cameras.iter().copied())
        ));
    }
    // The furthest stage any pair got to, for the message.
    let mut best = (0, String::new());
    for (c, r) in pairs {
        let targets = facts.seconds("calibration_target", c);
        let calibrations: HashSet<&str> =
            targets.iter().flat_map(|t| facts.seconds("visible_from", t)).collect();
        let calibrated: Vec<&str> =
            r.from_start.iter().copied().filter(|w| calibrations.contains(w)).collect();
        let stage = if targets.is_empty() {
            (1, format!("camera {c} (on {}) has no calibration target", r.name))
        } else if calibrated.is_empty() {
            (
                2,
                format!(
                    "{} cannot traverse to a waypoint from which the calibration target of {c} ({}) is visible",
                    r.name,
                    names(targets.iter().copied())
                ),
            )
        } else {
            let shots: Vec<&str> = r.reach(calibrated).into_iter().filter(|w| views.contains(w)).collect();
            if shots.is_empty() {
                (
                    3,
                    format!(
                        "{} can calibrate {c} but then cannot traverse to a waypoint from which {o} is visible ({})",
                        r.name,
                        names(sorted(&views))
                    ),
                )
            } else if r.reach(shots).iter().any(|x| relays.contains(x)) {
                return None;
            } else {
                (
                    4,
                    format!(
                        "{} can take the image with {c} but then cannot traverse to a waypoint visible from the lander ({})",
                        r.name,
                        names(sorted(relays))
                    ),
                )
            }
        };
        if stage.0 > best.0 {
            best = stage;
        }
    }
    Some(best.1)
}

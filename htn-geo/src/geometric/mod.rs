//! The HTN side of the geometric planner: [`GeometricPlanner`] answers the task
//! planner's requests with `geo-planner` (visibility graph, Dijkstra, attitude regions,
//! straight behaviour legs).
//!
//! The interface is initialised once from a problem and a world: every object whose type
//! is a robot concept must be a robot of the world, every place or zone a place of the
//! world, or initialisation fails ([`InterfaceError`]) before any search starts.

use geo_planner::vehicle::Segment;
use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, Budget, DistanceRange, GeoPlanner, QueryError, RobotState, SpeedGoal,
    Stopped, Target,
};
use htn_core::{
    Answer, AttitudeRequest, BehaviourRequest, Concept, Constraint, ConstraintRefusal, Impossible,
    ImpossibleKind, InformationRequest, Interval, Motion, OperatorForm, PathPlanner, Problem, Property,
    Quantity, Satisfied, Section, Sym,
};
use nalgebra::Point2;
use rustc_hash::FxHashMap;
use thiserror::Error;

/// The geometric state of the search: each robot's state, indexed as the problem's
/// robots were bound to the world's by [`GeometricPlanner::new`] (see
/// [`GeometricPlanner::initial`]).
pub type Poses = Vec<RobotState>;

/// A motion of one robot: the points it drives through, the lines and arcs it drives,
/// and its state at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The robot.
    pub robot: Sym,
    /// Its positions, start to end (a straight leg has two). For a vehicle with a turning
    /// radius these sample the curve (see [`Trajectory::segments`] for the exact one).
    pub points: Vec<Point2<f64>>,
    /// The motion as lines and arcs, start to end: the arcs of a vehicle with a turning
    /// radius (Dubins, Reeds-Shepp), the lines between [`Trajectory::points`] for a
    /// holonomic robot (which turns on the spot at their joints). Empty when the robot
    /// does not move. [`geo_planner::vehicle::samples`] samples them with headings.
    pub segments: Vec<Segment>,
    /// Its state when the motion ends.
    pub end: RobotState,
}

impl Trajectory {
    /// The trajectory of a geo-planner motion: its own segments when it has them (a
    /// curved vehicle), else the lines of its polyline.
    fn of_motion(robot: Sym, motion: geo_planner::Motion) -> Self {
        let segments =
            if motion.segments.is_empty() { lines(&motion.path.waypoints) } else { motion.segments };
        Self { robot, points: motion.path.waypoints, segments, end: motion.end }
    }
}

/// The straight segments joining consecutive `points` (zero-length ones left out).
fn lines(points: &[Point2<f64>]) -> Vec<Segment> {
    points
        .windows(2)
        .filter(|w| w[0] != w[1])
        .map(|w| Segment::Line { from: w[0], to: w[1], reverse: false })
        .collect()
}

/// The problem and the world disagree.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum InterfaceError {
    /// An object of a geometric concept that the world does not have.
    #[error(
        "`{object}` is a {concept} in the problem, but the world has no {concept} called `{object}`; add it to the map or fix the name"
    )]
    UnknownConcept {
        /// The object.
        object: String,
        /// Its concept.
        concept: &'static str,
    },
}

/// Preparing the geometry before a search failed or ran out of time.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum PrepareError {
    /// The budget ran out while a visibility graph was built (nothing half-built is
    /// kept: preparing again with more time starts afresh).
    #[error(transparent)]
    Stopped(#[from] Stopped),
    /// A robot's graph cannot be built at all (e.g. a radius the world cannot hold).
    #[error("cannot prepare the geometry: {0}")]
    Impossible(geo_planner::Impossible),
}

/// Answers attitude, behaviour and information requests on a 2-D world.
#[derive(Debug)]
pub struct GeometricPlanner {
    /// The path planner proper (its history counts hits and misses).
    pub geo: GeoPlanner,
    robots: FxHashMap<Sym, (usize, String)>,
    places: FxHashMap<Sym, String>,
    names: Vec<String>,
}

pub mod meet;
mod terms;

use terms::{Place, Term};

fn refuse(kind: ImpossibleKind, reason: impl Into<String>) -> Impossible {
    Impossible::new(kind, reason)
}

/// geo-planner's refusal kinds are the task planner's, one to one and by the same names.
fn from_geo(e: geo_planner::Impossible) -> Impossible {
    use geo_planner::ImpossibleKind as G;
    let kind = match e.kind {
        G::EmptyRegion => ImpossibleKind::EmptyRegion,
        G::RegionBlocked => ImpossibleKind::RegionBlocked,
        G::StartBlocked => ImpossibleKind::StartBlocked,
        G::Unreachable => ImpossibleKind::Unreachable,
        G::BehaviourBlocked => ImpossibleKind::BehaviourBlocked,
        G::Unsupported => ImpossibleKind::Unsupported,
    };
    Impossible::new(kind, e.reason)
}

/// The objects of an operator's form, for the domain check.
struct FormObjects<'a, 'f>(&'a OperatorForm<'f>);

impl terms::Objects for FormObjects<'_, '_> {
    fn is_agent(&self, sym: Sym) -> bool {
        self.0.is_agent(sym)
    }
    fn concept(&self, sym: Sym) -> Option<Concept> {
        self.0.concept(sym)
    }
}

/// The objects of a request: the agent, and the world's robots and places.
struct Bound<'a> {
    planner: &'a GeometricPlanner,
    agent: Sym,
}

impl terms::Objects for Bound<'_> {
    fn is_agent(&self, sym: Sym) -> bool {
        sym == self.agent
    }
    fn concept(&self, sym: Sym) -> Option<Concept> {
        if self.planner.robots.contains_key(&sym) {
            Some(Concept::Robot)
        } else if self.planner.places.contains_key(&sym) {
            Some(Concept::Place)
        } else {
            None
        }
    }
}

/// What a section of constraints asks, gathered from its terms.
#[derive(Debug, Default)]
struct Asked {
    target: Option<Sym>,
    distance: Option<Interval>,
    bearing: Option<AngleGoal>,
    heading: Option<AngleGoal>,
    speed: Option<Interval>,
    /// `r.speed == r.max_speed +- t`: the smallest tolerance asked.
    full_speed: Option<f64>,
    max_speed: Option<Interval>,
    duration: Option<Interval>,
    /// The first constraint that contradicts the ones before it, in words.
    contradiction: Option<String>,
}

impl Asked {
    fn arc(slot: &mut Option<AngleGoal>, range: Interval) -> bool {
        match (terms::arc(range), *slot) {
            (None, _) => true,
            (Some(a), None) => {
                *slot = Some(a);
                true
            }
            (Some(a), Some(b)) => {
                *slot = terms::intersect_arcs(b, a);
                slot.is_some()
            }
        }
    }

    fn interval(slot: &mut Option<Interval>, range: Interval) -> bool {
        let next = slot.map_or(range, |s| s.intersect(&range));
        *slot = Some(next);
        !next.is_empty()
    }

    /// Adds one term; `Err` names the target already used when the term has another.
    fn add(&mut self, term: Term) -> Result<bool, Sym> {
        let mut aim = |target: Sym| match self.target {
            Some(t) if t != target => Err(t),
            _ => {
                self.target = Some(target);
                Ok(())
            }
        };
        Ok(match term {
            Term::Distance { target, range } => {
                aim(target)?;
                Self::interval(&mut self.distance, Interval::new(range.min.max(0.0), range.max))
            }
            Term::Bearing { target, range } => {
                aim(target)?;
                Self::arc(&mut self.bearing, range)
            }
            Term::Heading(range) => Self::arc(&mut self.heading, range),
            Term::Speed(range) => Self::interval(&mut self.speed, range),
            Term::FullSpeed { tolerance } => {
                self.full_speed = Some(self.full_speed.map_or(tolerance, |t| t.min(tolerance)));
                tolerance >= 0.0
            }
            Term::MaxSpeed(range) => Self::interval(&mut self.max_speed, range),
            Term::Duration(range) => Self::interval(&mut self.duration, range),
            Term::Constant => true,
        })
    }

    /// The admissible speeds of a robot whose maximum is `max`.
    fn speeds(&self, max: f64) -> Option<Interval> {
        if self.speed.is_none() && self.full_speed.is_none() {
            return None;
        }
        let mut range = Interval::new(0.0, max);
        if let Some(s) = self.speed {
            range = range.intersect(&s);
        }
        if let Some(tolerance) = self.full_speed {
            range = range.intersect(&Interval::new(max - tolerance, max));
        }
        Some(range)
    }
}

impl GeometricPlanner {
    /// Binds the problem's robots and places to the world's, by name.
    ///
    /// Use it with [`Planner::for_domain`](htn_core::Planner::for_domain), which also
    /// checks, before any search, that every geometric precondition of the domain is one
    /// this planner plans for (see the table in `docs/dsl.md`).
    pub fn new(geo: GeoPlanner, problem: &Problem) -> Result<Self, InterfaceError> {
        let mut robots = FxHashMap::default();
        let mut places = FxHashMap::default();
        let world = geo.world();
        for sym in problem.objects.iter() {
            let name = problem.objects.name(sym);
            let concept = problem.objects.type_of(sym).and_then(|t| problem.schema.concept_of(t));
            match concept {
                Some(Concept::Robot) => {
                    if world.robot(name).is_none() {
                        return Err(InterfaceError::UnknownConcept {
                            object: name.to_owned(),
                            concept: "robot",
                        });
                    }
                    let index = robots.len();
                    robots.insert(sym, (index, name.to_owned()));
                }
                Some(c @ (Concept::Place | Concept::Zone)) => {
                    if world.place(name).is_none() {
                        return Err(InterfaceError::UnknownConcept {
                            object: name.to_owned(),
                            concept: c.name(),
                        });
                    }
                    places.insert(sym, name.to_owned());
                }
                None => {}
            }
        }
        let names = problem.objects.iter().map(|s| problem.objects.name(s).to_owned()).collect();
        Ok(Self { geo, robots, places, names })
    }

    /// Builds every robot's visibility graph now, under `budget`, so that a world too
    /// large for the time given stops here with [`PrepareError::Stopped`] before any
    /// search (the search's requests then reuse the graphs). Without it the graphs are
    /// built, unbounded, by the first request of each robot radius.
    pub fn prepare_within(&self, budget: &Budget) -> Result<(), PrepareError> {
        self.geo.within(budget).prepare().map_err(|e| match e {
            QueryError::Stopped(s) => PrepareError::Stopped(s),
            QueryError::Impossible(i) => PrepareError::Impossible(i),
            // A refusal geo-planner adds later keeps its own words.
            other => PrepareError::Impossible(geo_planner::Impossible::new(
                geo_planner::ImpossibleKind::Unsupported,
                other.to_string(),
            )),
        })
    }

    /// The robots' initial states, as the search's starting geometry.
    pub fn initial(&self) -> Poses {
        let mut poses = vec![RobotState::at(Point2::origin(), 0.0); self.robots.len()];
        for (index, name) in self.robots.values() {
            if let Some(r) = self.geo.world().robot(name) {
                poses[*index] = r.start;
            }
        }
        poses
    }

    /// The index of `robot` in [`Poses`].
    pub fn robot_index(&self, robot: Sym) -> Option<usize> {
        self.robots.get(&robot).map(|r| r.0)
    }

    fn name(&self, sym: Sym) -> &str {
        self.names.get(sym.index()).map_or("?", String::as_str)
    }

    fn robot(&self, sym: Sym) -> Result<(usize, &str, f64), Impossible> {
        let (index, name) = self.robots.get(&sym).ok_or_else(|| {
            refuse(ImpossibleKind::Unsupported, format!("`{}` is not a robot of the world", self.name(sym)))
        })?;
        let max_speed = self.geo.world().robot(name).map_or(0.0, |r| r.max_speed);
        Ok((*index, name.as_str(), max_speed))
    }

    fn target(&self, sym: Sym) -> Result<Target, Impossible> {
        self.places.get(&sym).map(|n| Target::Place(n.clone())).ok_or_else(|| {
            refuse(ImpossibleKind::Unsupported, format!("`{}` is not a place of the world", self.name(sym)))
        })
    }

    fn says(&self, c: &Constraint) -> String {
        c.display_with(|s| self.name(s).to_owned()).to_string()
    }

    /// Gathers what `constraints` ask of `agent` (whose maximum speed is `max_speed`).
    fn asked(&self, agent: Sym, place: Place, constraints: &[Constraint]) -> Result<Asked, Impossible> {
        let objects = Bound { planner: self, agent };
        let mut asked = Asked::default();
        for c in constraints {
            let term = terms::read(c, place, &objects).map_err(|reason| {
                refuse(ImpossibleKind::Unsupported, format!("cannot plan for `{}`: {reason}", self.says(c)))
            })?;
            match asked.add(term) {
                Ok(true) => {}
                Ok(false) => {
                    asked.contradiction.get_or_insert_with(|| self.says(c));
                }
                Err(other) => {
                    return Err(refuse(
                        ImpossibleKind::Unsupported,
                        format!(
                            "cannot plan for `{}`: one request relates the robot to one target, and `{}` is already its target",
                            self.says(c),
                            self.name(other)
                        ),
                    ));
                }
            }
        }
        Ok(asked)
    }

    /// The attitude goal of `constraints` (with the heading the behaviour `then` asks
    /// folded in), and the speed at which the robot arrives.
    fn goal(
        &self,
        agent: Sym,
        max_speed: f64,
        constraints: &[Constraint],
        then: &Asked,
    ) -> Result<(AttitudeGoal, f64), Impossible> {
        let asked = self.asked(agent, Place::Attitude, constraints)?;
        let who = self.name(agent);
        let empty = |what: String| refuse(ImpossibleKind::EmptyRegion, what);
        if let Some(c) = &asked.contradiction {
            return Err(empty(format!("`{c}` contradicts the constraints before it")));
        }
        check_max_speed(who, max_speed, &asked)?;
        let mut goal = AttitudeGoal::anywhere();
        if let Some(t) = asked.target {
            goal.target = Some(self.target(t)?);
        }
        goal.distance = asked.distance.map(|d| DistanceRange { min: d.min, max: d.max });
        goal.bearing = asked.bearing;
        goal.heading = match (asked.heading, then.heading) {
            (Some(a), Some(b)) => Some(terms::intersect_arcs(a, b).ok_or_else(|| {
                empty("the behaviour's heading is outside the headings the attitude allows".to_owned())
            })?),
            (a, b) => a.or(b),
        };
        let mut speed = 0.0;
        if let Some(range) = asked.speeds(max_speed) {
            if range.is_empty() {
                return Err(empty(format!(
                    "no speed of {who} (at most {max_speed} m/s) satisfies the attitude's speed constraints"
                )));
            }
            // Arrive as slowly as allowed (a robot with no speed constraint stops), or at
            // full speed when asked.
            speed = if asked.full_speed.is_some() { range.max } else { range.min };
            goal.speed = Some(if speed == max_speed { SpeedGoal::Max } else { SpeedGoal::Exactly(speed) });
        }
        Ok((goal, speed))
    }

    /// [`PathPlanner::attitude`], or, with `pin`, the motion to that pose (a pose an
    /// earlier answer to the same request chose: it satisfies the request's constraints,
    /// which name only fixed places) when it is still free and reachable, so that a robot
    /// driven around a new obstacle still ends where its later steps start.
    pub fn attitude_at(
        &mut self,
        poses: &Poses,
        request: &AttitudeRequest,
        pin: Option<&RobotState>,
    ) -> Answer<Self> {
        let (index, name, max_speed) = self.robot(request.agent)?;
        let from =
            *poses.get(index).ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
        let then = self.asked(request.agent, Place::Behaviour, &request.then)?;
        let (mut goal, arrival_speed) = self.goal(request.agent, max_speed, &request.constraints, &then)?;
        if let Some(pin) = pin {
            let pose = pin.pose;
            goal = AttitudeGoal {
                target: Some(Target::Point(pose.position)),
                distance: Some(DistanceRange { min: 0.0, max: 0.0 }),
                bearing: None,
                heading: Some(AngleGoal { angle: pose.heading, tolerance: 0.0 }),
                speed: goal.speed,
            };
        }
        let approach = match self.leg(request.agent, max_speed, arrival_speed, &then)? {
            Some(behaviour) => {
                self.geo.attitude_then_behaviour(name, &from, &goal, &behaviour).map(|m| m.approach)
            }
            None => self.geo.attitude(name, &from, &goal),
        }
        .map_err(from_geo)?;
        let (length, duration) = (approach.length, approach.duration);
        Ok(moved(poses, index, Trajectory::of_motion(request.agent, approach), length, duration))
    }

    /// The straight leg `asked` describes for a robot starting at `start` speed, if it
    /// lasts at all.
    fn leg(
        &self,
        agent: Sym,
        max_speed: f64,
        start_speed: f64,
        asked: &Asked,
    ) -> Result<Option<Behaviour>, Impossible> {
        let who = self.name(agent);
        if let Some(c) = &asked.contradiction {
            return Err(refuse(
                ImpossibleKind::EmptyRegion,
                format!("`{c}` contradicts the constraints before it"),
            ));
        }
        check_max_speed(who, max_speed, asked)?;
        let Some(duration) = asked.duration else { return Ok(None) };
        let speed = match asked.speeds(max_speed) {
            Some(range) if range.is_empty() => {
                return Err(refuse(
                    ImpossibleKind::EmptyRegion,
                    format!(
                        "no speed of {who} (at most {max_speed} m/s) satisfies the behaviour's speed constraints"
                    ),
                ));
            }
            // The speed nearest the one the robot has (full speed when asked).
            Some(range) if asked.full_speed.is_some() => Some(range.max),
            Some(range) => Some(start_speed.clamp(range.min, range.max)),
            None => None,
        };
        Ok(Some(Behaviour { duration: duration.min.max(0.0), speed }))
    }
}

/// The answer to a request that moved robot `index` along `path`: its new pose in the
/// geometry, and the motion (its cost is its length).
fn moved(
    poses: &Poses,
    index: usize,
    path: Trajectory,
    length: f64,
    duration: f64,
) -> Satisfied<Poses, Trajectory> {
    let mut geometry = poses.clone();
    geometry[index] = path.end;
    Satisfied { motion: Motion { path, length, duration, cost: length }, geometry }
}

/// `r.max_speed` is a fact of the robot: its constraints are checked, not planned.
fn check_max_speed(who: &str, max_speed: f64, asked: &Asked) -> Result<(), Impossible> {
    match asked.max_speed {
        Some(range) if !range.contains(max_speed) => Err(refuse(
            ImpossibleKind::EmptyRegion,
            format!("{who}'s max_speed is {max_speed} m/s, outside what the operator asks"),
        )),
        _ => Ok(()),
    }
}

impl PathPlanner for GeometricPlanner {
    type Geometry = Poses;
    type Path = Trajectory;

    const NAME: &'static str = "the geometric planner";

    fn check_operator(&self, form: &OperatorForm<'_>) -> Vec<ConstraintRefusal> {
        let objects = FormObjects(form);
        let mut refusals = Vec::new();
        for (section, place) in [(Section::Attitude, Place::Attitude), (Section::Behaviour, Place::Behaviour)]
        {
            let mut asked = Asked::default();
            for (index, c) in form.section(section).iter().enumerate() {
                let reason = match terms::read(c, place, &objects) {
                    Err(reason) => reason,
                    Ok(term) => match asked.add(term) {
                        Err(_) => "one request relates the robot to one target; this constraint names another (split the operator in two)".to_owned(),
                        Ok(_) => continue,
                    },
                };
                refusals.push(ConstraintRefusal::new(section, index, reason));
            }
        }
        refusals
    }

    fn attitude(&mut self, poses: &Poses, request: &AttitudeRequest) -> Answer<Self> {
        self.attitude_at(poses, request, None)
    }
    fn behaviour(&mut self, poses: &Poses, request: &BehaviourRequest) -> Answer<Self> {
        let (index, name, max_speed) = self.robot(request.agent)?;
        let from =
            *poses.get(index).ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
        let asked = self.asked(request.agent, Place::Behaviour, &request.constraints)?;
        if let Some(arc) = &asked.heading
            && !terms::on_arc(from.pose.heading, arc)
        {
            return Err(refuse(
                ImpossibleKind::BehaviourBlocked,
                format!(
                    "{} heads {} deg, outside the behaviour's headings",
                    self.name(request.agent),
                    htn_core::vocabulary::number(terms::wrap(from.pose.heading).to_degrees())
                ),
            ));
        }
        let Some(behaviour) = self.leg(request.agent, max_speed, from.speed, &asked)? else {
            let path = Trajectory {
                robot: request.agent,
                points: vec![from.pose.position],
                segments: vec![],
                end: from,
            };
            return Ok(moved(poses, index, path, 0.0, 0.0));
        };
        let leg = self.geo.behaviour(name, &from, &behaviour).map_err(from_geo)?;
        let points = vec![leg.start.pose.position, leg.end.pose.position];
        let path = Trajectory { robot: request.agent, segments: lines(&points), points, end: leg.end };
        Ok(moved(poses, index, path, leg.length, leg.duration))
    }

    fn information(&mut self, poses: &Poses, request: &InformationRequest) -> Result<f64, Impossible> {
        match request.quantity {
            Quantity::Distance(a, b)
                if a.property == Property::Position && b.property == Property::Position =>
            {
                let (index, name, _) = self.robot(a.object)?;
                let from = poses
                    .get(index)
                    .ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
                let target = self.target(b.object)?;
                // From the whole state: a vehicle that cannot turn on the spot drives
                // farther to what lies behind it, and the ordering advice must see that.
                self.geo.distance_from(name, from, &target).map_err(from_geo)
            }
            _ => Err(refuse(
                ImpossibleKind::Unsupported,
                "only distances from a robot to a place are measured",
            )),
        }
    }
}

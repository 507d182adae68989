//! The HTN side of the geometric planner: [`GeometricPlanner`] answers the task
//! planner's requests with `geo-planner` (visibility graph, Dijkstra, attitude regions,
//! straight behaviour legs).
//!
//! The interface is initialised once from a problem and a world: every object whose type
//! is a robot concept must be a robot of the world, every place or zone a place of the
//! world, or initialisation fails ([`InterfaceError`]) before any search starts.

use geo_planner::{
    AngleGoal, AttitudeGoal, Behaviour, DistanceRange, GeoPlanner, RobotState, SpeedGoal, Target,
};
use htn_core::{
    Answer, AttitudeRequest, BehaviourRequest, Concept, Constraint, Impossible, ImpossibleKind,
    InformationRequest, Motion, PathPlanner, Problem, Property, PropertyRef, Quantity, Rule, Satisfied, Sym,
};
use nalgebra::Point2;
use rustc_hash::FxHashMap;
use thiserror::Error;

/// The geometric state of the search: each robot's state, in the order of
/// [`GeometricPlanner::robots`].
pub type Poses = Vec<RobotState>;

/// A motion of one robot: the points it drives through and its state at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The robot.
    pub robot: Sym,
    /// Its positions, start to end (a straight leg has two).
    pub points: Vec<Point2<f64>>,
    /// Its state when the motion ends.
    pub end: RobotState,
}

/// The problem and the world disagree.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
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

/// Answers attitude, behaviour and information requests on a 2-D world.
#[derive(Debug)]
pub struct GeometricPlanner {
    /// The path planner proper (its history counts hits and misses).
    pub geo: GeoPlanner,
    robots: FxHashMap<Sym, (usize, String)>,
    places: FxHashMap<Sym, String>,
    names: Vec<String>,
}

fn refuse(kind: ImpossibleKind, reason: impl Into<String>) -> Impossible {
    Impossible::new(kind, reason)
}

fn from_geo(e: geo_planner::Impossible) -> Impossible {
    use geo_planner::ImpossibleKind as G;
    let kind = match e.kind {
        G::InvalidRequest => ImpossibleKind::Unsupported,
        G::RegionEmpty => ImpossibleKind::EmptyRegion,
        G::RegionBlocked => ImpossibleKind::RegionBlocked,
        G::StartBlocked => ImpossibleKind::StartBlocked,
        G::Unreachable => ImpossibleKind::Unreachable,
        G::LegBlocked => ImpossibleKind::BehaviourBlocked,
    };
    Impossible::new(kind, e.detail)
}

fn angle_goal(range: htn_core::Interval) -> AngleGoal {
    AngleGoal { angle: (range.min + range.max) / 2.0, tolerance: (range.max - range.min).abs() / 2.0 }
}

impl GeometricPlanner {
    /// Binds the problem's robots and places to the world's, by name.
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

    fn robot(&self, sym: Sym) -> Result<(usize, &str), Impossible> {
        self.robots.get(&sym).map(|(i, n)| (*i, n.as_str())).ok_or_else(|| {
            refuse(ImpossibleKind::Unsupported, format!("`{}` is not a robot of the world", self.name(sym)))
        })
    }

    fn target(&self, sym: Sym) -> Result<Target, Impossible> {
        self.places.get(&sym).map(|n| Target::Place(n.clone())).ok_or_else(|| {
            refuse(ImpossibleKind::Unsupported, format!("`{}` is not a place of the world", self.name(sym)))
        })
    }

    fn is_agent(&self, p: &PropertyRef, agent: Sym, property: Property) -> bool {
        p.object == agent && p.property == property
    }

    /// Translates attitude constraints into a goal region for `agent`.
    fn goal(&self, agent: Sym, constraints: &[Constraint]) -> Result<AttitudeGoal, Impossible> {
        let mut goal = AttitudeGoal::anywhere();
        let set_target = |goal: &mut AttitudeGoal, sym: Sym| -> Result<(), Impossible> {
            let t = self.target(sym)?;
            match &goal.target {
                Some(existing) if *existing != t => Err(refuse(
                    ImpossibleKind::Unsupported,
                    "constraints relative to two different targets in one request",
                )),
                _ => {
                    goal.target = Some(t);
                    Ok(())
                }
            }
        };
        for c in constraints {
            let unsupported =
                || refuse(ImpossibleKind::Unsupported, format!("cannot plan for the constraint {c:?}"));
            match (c.quantity, c.rule) {
                (Quantity::Distance(a, b), Rule::In(range))
                    if self.is_agent(&a, agent, Property::Position) && b.property == Property::Position =>
                {
                    set_target(&mut goal, b.object)?;
                    let range = DistanceRange { min: range.min.max(0.0), max: range.max };
                    goal.distance = Some(match goal.distance {
                        Some(d) => DistanceRange { min: d.min.max(range.min), max: d.max.min(range.max) },
                        None => range,
                    });
                }
                (Quantity::Angle { from, to, heading }, Rule::In(range))
                    if self.is_agent(&from, agent, Property::Position)
                        && self.is_agent(&heading, agent, Property::Heading) =>
                {
                    set_target(&mut goal, to.object)?;
                    goal.bearing = Some(angle_goal(range));
                }
                (Quantity::Property(p), Rule::In(range)) if self.is_agent(&p, agent, Property::Heading) => {
                    goal.heading = Some(angle_goal(range));
                }
                (Quantity::Property(p), Rule::In(range))
                    if self.is_agent(&p, agent, Property::Speed) && range.min == range.max =>
                {
                    goal.speed = Some(SpeedGoal::Exactly(range.min));
                }
                (Quantity::Property(p), Rule::Equals(Quantity::Property(q), _))
                    if self.is_agent(&p, agent, Property::Speed)
                        && self.is_agent(&q, agent, Property::MaxSpeed) =>
                {
                    goal.speed = Some(SpeedGoal::Max);
                }
                _ => return Err(unsupported()),
            }
        }
        Ok(goal)
    }

    /// Translates behaviour constraints into a straight leg, if they ask for one.
    fn behaviour_of(&self, agent: Sym, constraints: &[Constraint]) -> Result<Option<Behaviour>, Impossible> {
        let mut duration = None;
        let mut speed = None;
        for c in constraints {
            match (c.quantity, c.rule) {
                (Quantity::Duration, Rule::In(range)) => duration = Some(range.min.max(0.0)),
                (Quantity::Property(p), Rule::Constant)
                    if p.object == agent && matches!(p.property, Property::Heading | Property::Speed) => {}
                (Quantity::Property(p), Rule::In(range))
                    if self.is_agent(&p, agent, Property::Speed) && range.max.is_finite() =>
                {
                    speed = Some(range.max);
                }
                _ => {
                    return Err(refuse(
                        ImpossibleKind::Unsupported,
                        format!("cannot plan for the behaviour {c:?}"),
                    ));
                }
            }
        }
        Ok(duration.map(|d| Behaviour { duration: d, speed }))
    }
}

impl PathPlanner for GeometricPlanner {
    type Geometry = Poses;
    type Path = Trajectory;

    fn attitude(&mut self, poses: &Poses, request: &AttitudeRequest) -> Answer<Self> {
        let (index, name) = self.robot(request.agent)?;
        let from =
            *poses.get(index).ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
        let goal = self.goal(request.agent, &request.constraints)?;
        let approach = match self.behaviour_of(request.agent, &request.then)? {
            Some(behaviour) => {
                self.geo.attitude_then_behaviour(name, &from, &goal, &behaviour).map(|m| m.approach)
            }
            None => self.geo.attitude(name, &from, &goal),
        }
        .map_err(from_geo)?;
        let mut next = poses.clone();
        next[index] = approach.end;
        let motion = Motion {
            length: approach.length,
            duration: approach.duration,
            cost: approach.length,
            path: Trajectory { robot: request.agent, points: approach.path.waypoints, end: approach.end },
        };
        Ok(Satisfied { motion, geometry: next })
    }

    fn behaviour(&mut self, poses: &Poses, request: &BehaviourRequest) -> Answer<Self> {
        let (index, name) = self.robot(request.agent)?;
        let from =
            *poses.get(index).ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
        let Some(behaviour) = self.behaviour_of(request.agent, &request.constraints)? else {
            let path = Trajectory { robot: request.agent, points: vec![from.pose.position], end: from };
            return Ok(Satisfied {
                motion: Motion { path, length: 0.0, duration: 0.0, cost: 0.0 },
                geometry: poses.clone(),
            });
        };
        let leg = self.geo.behaviour(name, &from, &behaviour).map_err(from_geo)?;
        let mut next = poses.clone();
        next[index] = leg.end;
        let motion = Motion {
            length: leg.length,
            duration: leg.duration,
            cost: leg.length,
            path: Trajectory {
                robot: request.agent,
                points: vec![leg.start.pose.position, leg.end.pose.position],
                end: leg.end,
            },
        };
        Ok(Satisfied { motion, geometry: next })
    }

    fn information(&mut self, poses: &Poses, request: &InformationRequest) -> Result<f64, Impossible> {
        match request.quantity {
            Quantity::Distance(a, b)
                if a.property == Property::Position && b.property == Property::Position =>
            {
                let (index, name) = self.robot(a.object)?;
                let from = poses
                    .get(index)
                    .ok_or_else(|| refuse(ImpossibleKind::Unsupported, "robot without a pose"))?;
                let target = self.target(b.object)?;
                self.geo.distance(name, &from.pose.position, &target).map_err(from_geo)
            }
            _ => Err(refuse(
                ImpossibleKind::Unsupported,
                "only distances from a robot to a place are measured",
            )),
        }
    }
}

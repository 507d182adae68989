//! Planning a mission and reporting the plan: as a table, as data (JSON, for an
//! executive layer) and as a picture (SVG).

use std::fmt::Write as _;

use geo_planner::vehicle::{Segment, samples};
use geo_planner::{GeoPlanner, RobotState};
use htn::geometric::meet::{Detour, MeetConfig, MeetError, Wait, resolve};
use htn::geometric::{GeometricPlanner, Poses, Trajectory};
use htn::optimise::swap_adjacent;
use htn::{Failure, Logged, MessageLog, Plan, Planner, SearchConfig};
use serde::{Deserialize, Serialize};

use super::domain::DOMAIN;
use super::file::Mission;

/// A pose in a report: metres, degrees, metres per second.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseReport {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, degrees counter-clockwise from +x.
    pub heading_deg: f64,
    /// Speed, m/s.
    pub speed: f64,
}

impl From<RobotState> for PoseReport {
    fn from(s: RobotState) -> Self {
        Self {
            x: s.pose.position.x,
            y: s.pose.position.y,
            heading_deg: s.pose.heading.to_degrees(),
            speed: s.speed,
        }
    }
}

/// A motion in a report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionReport {
    /// The points driven through, `[x, y]` in metres.
    pub points: Vec<[f64; 2]>,
    /// Length, m.
    pub length: f64,
    /// Duration, s.
    pub duration: f64,
}

/// One action of the plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// 1-based position in the plan.
    pub step: usize,
    /// The operator.
    pub action: String,
    /// Its arguments, by name.
    pub args: Vec<String>,
    /// The robot that moves, if the action has geometry.
    pub robot: Option<String>,
    /// The robot's state before the action.
    pub start: Option<PoseReport>,
    /// The motion to the pose satisfying the attitude preconditions.
    pub approach: Option<MotionReport>,
    /// That pose: where the action starts.
    pub attitude: Option<PoseReport>,
    /// The motion while the action runs (behaviour preconditions).
    pub behaviour: Option<MotionReport>,
    /// The robot's state after the action.
    pub end: Option<PoseReport>,
    /// The step's cost (operator cost plus metres driven).
    pub cost: f64,
    /// When the step runs, seconds from the mission's start (robots act in parallel).
    #[serde(default)]
    pub time: StepTime,
    /// The step's trajectory (approach, then behaviour) as lines and arcs: `{"line":
    /// {"from": [x, y], "to": [x, y]}}`, `{"arc": {"center": [x, y], "radius": r,
    /// "start_deg": a, "sweep_deg": s}}`, with `"reverse": true` when driven backwards.
    #[serde(default)]
    pub segments: Vec<Segment>,
    /// The same trajectory sampled every [`SAMPLE_STEP`] m or less: `[x, y, heading_deg]`.
    #[serde(default)]
    pub samples: Vec<[f64; 3]>,
}

/// The largest gap (m) between two of a step's `samples`.
pub const SAMPLE_STEP: f64 = 0.1;

/// The segments of a step's trajectory (approach then behaviour) and their samples.
fn trajectory(step: &htn::Step<Trajectory>) -> (Vec<Segment>, Vec<[f64; 3]>) {
    let segments: Vec<Segment> =
        step.approach.iter().chain(&step.behaviour).flat_map(|m| m.path.segments.iter().copied()).collect();
    let samples = samples(&segments, SAMPLE_STEP);
    (segments, samples)
}

/// When a step runs: `start` and `end`, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepTime {
    /// Start, s.
    pub start: f64,
    /// End, s.
    pub end: f64,
}

/// Totals of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Totals {
    /// Number of actions.
    pub actions: usize,
    /// Metres driven.
    pub length: f64,
    /// Seconds of motion.
    pub duration: f64,
    /// Plan cost.
    pub cost: f64,
    /// When the last step ends, s: the robots acting in parallel.
    #[serde(default)]
    pub makespan: f64,
}

/// A plan as data: what `mission.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanReport {
    /// The mission's name.
    pub mission: String,
    /// The actions, in order.
    pub steps: Vec<StepReport>,
    /// Totals.
    pub totals: Totals,
    /// The waits that keep robots from meeting (already in the steps' times).
    #[serde(default)]
    pub waits: Vec<WaitReport>,
    /// The approaches replanned around a robot standing in the way for good (already in
    /// the steps' motions).
    #[serde(default)]
    pub detours: Vec<DetourReport>,
}

/// A robot's approach going round another robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DetourReport {
    /// The 1-based step replanned.
    pub step: usize,
    /// The robot that goes round.
    pub robot: String,
    /// The robot it goes round.
    pub other: String,
    /// How much longer its approach is, m.
    pub longer: f64,
}

/// A robot waiting for another to pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaitReport {
    /// The 1-based step held back.
    pub step: usize,
    /// The robot that waits.
    pub robot: String,
    /// The robot it lets pass.
    pub other: String,
    /// How long, s.
    pub seconds: f64,
}

/// A planned mission.
pub struct Planned {
    /// The plan.
    pub plan: Plan<Trajectory>,
    /// The plan as data.
    pub report: PlanReport,
    /// Every message between the planners.
    pub log: MessageLog,
    /// The path planner (its graphs, for pictures).
    pub geo: GeometricPlanner,
    /// Search statistics.
    pub stats: htn::Stats,
    /// The optimisation advice taken after the search.
    pub advice: Vec<htn::optimise::Advice>,
    /// Why robots still meet, if no wait could keep them apart (the plan's times then
    /// hold the waits made so far).
    pub meeting: Option<MeetError>,
}

/// Plans a mission: interleaved coupling, nearest tasks first. The outer error says the
/// problem and the map disagree, or that the domain asks what the geometric planner
/// cannot plan; the inner one that there is no plan, and why.
pub fn plan(mission: &Mission) -> anyhow::Result<Result<Planned, Box<Failure>>> {
    let geo = GeometricPlanner::new(GeoPlanner::new(mission.world.clone()), &mission.problem)?;
    plan_with(mission, geo, SearchConfig::first_plan())
}

/// Plans a mission on a geometric planner already set up (its graphs possibly prepared
/// within a budget), with `config`'s limits.
pub fn plan_with(
    mission: &Mission,
    geo: GeometricPlanner,
    config: SearchConfig,
) -> anyhow::Result<Result<Planned, Box<Failure>>> {
    let start = geo.initial();
    let separation = config.output.separation;
    let mut planner =
        Planner::for_domain(Logged::new(geo, &mission.problem.objects), &DOMAIN)?.with_config(config);
    let solution = match planner.plan(&mission.problem, start.clone()) {
        Ok(solution) => solution,
        Err(failure) => return Ok(Err(Box::new(failure))),
    };
    // Optimisation advice: exchanges of neighbouring actions that shorten the motion.
    let mut optimised =
        swap_adjacent(&mut planner.path_planner, &mission.problem, &solution.plan, &start, (5, separation));
    let Logged { inner: geo, log, .. } = planner.path_planner;
    // Robots that would meet wait for each other (the schedule ignores where they are).
    let meet = MeetConfig { separation, ..MeetConfig::default() };
    let mut state = mission.problem.state.clone();
    let (done, meeting) = match resolve(&mut optimised.plan.steps, &geo, &mut state, &meet) {
        Ok(done) => (done, None),
        Err(e) => (Default::default(), Some(e)),
    };
    let mut report = report(mission, &optimised.plan, &geo, start);
    report.waits = done.waits.iter().map(|w| wait_report(w, mission)).collect();
    report.detours = done.detours.iter().map(|d| detour_report(d, mission)).collect();
    Ok(Ok(Planned {
        plan: optimised.plan,
        report,
        log,
        geo,
        stats: solution.stats,
        advice: optimised.advice,
        meeting,
    }))
}

/// The 1-based step, and the names of the robot that gives way and of the other.
fn giving_way(mission: &Mission, step: usize, robot: htn::Sym, other: htn::Sym) -> (usize, String, String) {
    let objects = &mission.problem.objects;
    (step + 1, objects.name(robot).to_owned(), objects.name(other).to_owned())
}

fn wait_report(w: &Wait, mission: &Mission) -> WaitReport {
    let (step, robot, other) = giving_way(mission, w.step, w.robot, w.other);
    WaitReport { step, robot, other, seconds: w.seconds }
}

fn detour_report(d: &Detour, mission: &Mission) -> DetourReport {
    let (step, robot, other) = giving_way(mission, d.step, d.robot, d.other);
    DetourReport { step, robot, other, longer: d.longer }
}

fn motion(t: &htn::Motion<Trajectory>) -> MotionReport {
    MotionReport {
        points: t.path.points.iter().map(|p| [p.x, p.y]).collect(),
        length: t.length,
        duration: t.duration,
    }
}

fn report(
    mission: &Mission,
    plan: &Plan<Trajectory>,
    geo: &GeometricPlanner,
    mut poses: Poses,
) -> PlanReport {
    let objects = &mission.problem.objects;
    let mut steps = Vec::new();
    for (i, step) in plan.steps.iter().enumerate() {
        let robot = step
            .approach
            .as_ref()
            .or(step.behaviour.as_ref())
            .map(|m| m.path.robot)
            .or_else(|| step.args.iter().copied().find(|&a| geo.robot_index(a).is_some()));
        let index = robot.and_then(|r| geo.robot_index(r));
        let start = index.map(|i| poses[i]);
        if let Some(i) = index {
            for m in step.approach.iter().chain(&step.behaviour) {
                poses[i] = m.path.end;
            }
        }
        let (segments, samples) = trajectory(step);
        steps.push(StepReport {
            step: i + 1,
            action: step.name.to_owned(),
            args: step.args.iter().map(|&a| objects.name(a).to_owned()).collect(),
            robot: robot.map(|r| objects.name(r).to_owned()),
            start: start.map(PoseReport::from),
            approach: step.approach.as_ref().map(motion),
            attitude: step.approach.as_ref().map(|m| m.path.end.into()),
            behaviour: step.behaviour.as_ref().map(motion),
            end: index.map(|i| poses[i].into()),
            cost: step.cost,
            time: StepTime { start: step.start, end: step.end },
            segments,
            samples,
        });
    }
    let totals = Totals {
        actions: plan.len(),
        length: plan.length(),
        duration: plan.steps.iter().map(|s| s.duration()).sum(),
        cost: plan.cost(),
        makespan: plan.makespan(),
    };
    PlanReport { mission: mission.name.clone(), steps, totals, waits: Vec::new(), detours: Vec::new() }
}

fn pose(p: &Option<PoseReport>) -> String {
    p.map_or_else(|| "-".to_owned(), |p| format!("({:.1}, {:.1}, {:.0}°)", p.x, p.y, p.heading_deg))
}

/// The plan as a Markdown table with totals.
pub fn table(report: &PlanReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| step | action | arguments | start pose | end pose | path (m) | duration (s) | start (s) | end (s) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    for s in &report.steps {
        // `+ 0.0`: the empty sum of f64 is -0.0.
        let length: f64 = s.approach.iter().chain(&s.behaviour).map(|m| m.length).sum::<f64>() + 0.0;
        let duration: f64 = s.approach.iter().chain(&s.behaviour).map(|m| m.duration).sum::<f64>() + 0.0;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.1} |",
            s.step,
            s.action,
            s.args.join(" "),
            pose(&s.start),
            pose(&s.end),
            length,
            duration,
            s.time.start,
            s.time.end
        );
    }
    let t = &report.totals;
    let _ = writeln!(
        out,
        "| **total** | {} actions | | | | {:.1} | {:.1} | | makespan {:.1} |",
        t.actions, t.length, t.duration, t.makespan
    );
    out
}

/// The line saying an optimisation advice was taken: `Advice taken: swapping A and B
/// (steps i and j) saves X m.`, steps 1-based.
pub fn advice_line(a: &htn::optimise::Advice) -> String {
    format!(
        "Advice taken: swapping {} and {} (steps {} and {}) saves {} m.",
        a.actions[0],
        a.actions[1],
        a.swapped.0 + 1,
        a.swapped.1 + 1,
        crate::cli::fixed(a.saves, 1)
    )
}

/// The line saying a robot waits: `r2 waits 1.5 s before step 2 to let r1 pass.`
pub fn wait_line(w: &WaitReport) -> String {
    format!(
        "{} waits {} s before step {} to let {} pass.",
        w.robot,
        crate::cli::fixed(w.seconds, 1),
        w.step,
        w.other
    )
}

/// The line saying a robot goes round another: `r1 goes round r2 in step 3 (2.5 m longer).`
pub fn detour_line(d: &DetourReport) -> String {
    format!(
        "{} goes round {} in step {} ({} m longer).",
        d.robot,
        d.other,
        d.step,
        crate::cli::fixed(d.longer, 1)
    )
}

/// The search's figures: `N nodes, B backtracks, A attitude + H behaviour + I information
/// requests, T ms`.
pub fn stats_line(s: &htn::Stats) -> String {
    format!(
        "{} nodes, {} backtracks, {} attitude + {} behaviour + {} information requests, {} ms",
        s.nodes,
        s.backtracks,
        s.attitude_requests,
        s.behaviour_requests,
        s.information_requests,
        crate::cli::fixed(s.elapsed.as_secs_f64() * 1e3, 1)
    )
}

//! Robots meet: on random multi-robot missions, planned and scheduled, then resolved
//! (`htn::geometric::meet`), no two disks overlap at any time, and every step still
//! starts after what it depends on.

use geo_planner::vehicle::samples;
use geo_planner::{GeoPlanner, Pose, Robot, World};
use htn::Step;
use htn::geometric::meet::{MeetConfig, MeetError, OverlapCheck, Tracks, overlaps, resolve};
use htn::geometric::{GeometricPlanner, Trajectory};
use htn::prelude::*;
use nalgebra::Point2;
use proptest::prelude::*;

mod survey {
    htn::domain! {
        name: "meet",
        types: { Rover: robot, Spot: place },
        predicates: { visited(Spot), reported(Spot) },
        tasks: [visit, report],
    }

    htn::operator! {
        /// Stand on `s` for 2 s.
        pub visit(r: Rover, s: Spot) {
            attitude: [distance(r.pos, s.pos) <= 0.3 m],
            add: [visited(s)],
            duration: 2.0,
        }

        /// Look at `s` once another robot has visited it: a dependency across robots.
        pub report(r: Rover, s: Spot) {
            pre: [visited(s)],
            attitude: [distance(r.pos, s.pos) in 4.0 m..=6.0 m],
            add: [reported(s)],
        }
    }
}

use survey::*;

/// A random mission: robots `(radius, speed)` starting down the left edge, spots on a
/// jittered grid (apart enough that robots standing on two spots do not touch), and
/// tasks `(robot, spot, report by)`.
#[derive(Clone, Debug)]
struct Mission {
    robots: Vec<(f64, f64)>,
    spots: Vec<(usize, f64, f64)>,
    tasks: Vec<(usize, usize, Option<usize>)>,
}

fn mission() -> impl Strategy<Value = Mission> {
    (2usize..=4)
        .prop_flat_map(|n| {
            let robots = prop::collection::vec((0.3f64..0.8, 0.5f64..2.5), n);
            // Cells of a 4 x 4 grid of 8 m cells, distinct.
            let spots = prop::sample::subsequence((0..16).collect::<Vec<usize>>(), 2..=6)
                .prop_flat_map(|cells| {
                    let k = cells.len();
                    (Just(cells), prop::collection::vec((-1.5f64..1.5, -1.5f64..1.5), k))
                })
                .prop_map(|(cells, jitter)| {
                    cells.into_iter().zip(jitter).map(|(c, (x, y))| (c, x, y)).collect::<Vec<_>>()
                });
            (Just(n), robots, spots)
        })
        .prop_flat_map(|(n, robots, spots)| {
            let k = spots.len();
            let tasks = prop::collection::vec((0..n, prop::option::of(0..n)), k);
            (Just(robots), Just(spots), tasks)
        })
        .prop_map(|(robots, spots, tasks)| Mission {
            robots,
            tasks: tasks.into_iter().enumerate().map(|(s, (r, by))| (r, s, by.filter(|&b| b != r))).collect(),
            spots,
        })
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn spot_at(cell: usize, jx: f64, jy: f64) -> Point2<f64> {
    p(14.0 + 8.0 * (cell % 4) as f64 + jx, 6.0 + 8.0 * (cell / 4) as f64 + jy)
}

/// The mission planned on a 50 x 40 m world with a block in the middle, its steps
/// scheduled; the planner (for the disks) and the problem's initial state.
fn plan(m: &Mission) -> (Vec<Step<Trajectory>>, GeometricPlanner, htn::State) {
    let mut world =
        World::builder(p(0.0, 0.0), p(50.0, 40.0)).rectangle("block", p(24.5, 17.0), p(25.5, 23.0));
    for (i, &(radius, speed)) in m.robots.iter().enumerate() {
        world = world.robot(Robot::new(
            format!("r{i}"),
            radius,
            speed,
            Pose::new(p(3.0, 4.0 + 8.0 * i as f64), 0.0),
        ));
    }
    for (i, &(cell, jx, jy)) in m.spots.iter().enumerate() {
        world = world.objective(format!("s{i}"), spot_at(cell, jx, jy));
    }
    let world = world.build().expect("a valid world");
    let mut b = ProblemBuilder::new(&SCHEMA).unwrap();
    let rovers: Vec<_> =
        (0..m.robots.len()).map(|i| b.add_object::<Rover>(&format!("r{i}")).unwrap()).collect();
    let spots: Vec<_> = (0..m.spots.len()).map(|i| b.add_object::<Spot>(&format!("s{i}")).unwrap()).collect();
    for &(r, s, _) in &m.tasks {
        b.add_task(visit(rovers[r], spots[s])).unwrap();
    }
    for &(_, s, by) in &m.tasks {
        if let Some(by) = by {
            b.add_task(report(rovers[by], spots[s])).unwrap();
        }
    }
    let problem = b.build();
    let geo = GeometricPlanner::new(GeoPlanner::new(world), &problem).expect("coherent");
    let start = geo.initial();
    let mut planner = Planner::for_domain(geo, &DOMAIN).expect("a plannable domain");
    let solution = planner.plan(&problem, start).expect("a plan");
    (solution.plan.steps, planner.path_planner, problem.state.clone())
}

/// Every robot's positions along time, `(t, point)`, from the steps alone, sampled
/// independently of `meet`'s tracks: each motion's segments every 2 cm, the times spread
/// along the arc length over the motion's duration, from the step's start.
fn timed_points(steps: &[Step<Trajectory>], geo: &GeometricPlanner) -> Vec<Vec<(f64, Point2<f64>)>> {
    let disks = geo.disks();
    let mut out: Vec<Vec<(f64, Point2<f64>)>> = disks.iter().map(|d| vec![(0.0, d.start)]).collect();
    for step in steps {
        let mut t = step.start;
        for m in step.approach.iter().chain(&step.behaviour) {
            let d = disks.iter().position(|d| d.robot == m.path.robot).expect("a robot of the world");
            let pts = samples(&m.path.segments, 0.02);
            let mut along = vec![0.0];
            for w in pts.windows(2) {
                along.push(along.last().unwrap() + (p(w[1][0], w[1][1]) - p(w[0][0], w[0][1])).norm());
            }
            let total = along.last().copied().unwrap_or(0.0);
            // Standing where it was until the motion starts.
            let here = out[d].last().unwrap().1;
            out[d].push((t, here));
            for (q, s) in pts.iter().zip(&along) {
                let f = if total > 0.0 { s / total } else { 1.0 };
                out[d].push((t + f * m.duration, p(q[0], q[1])));
            }
            out[d].push((t + m.duration, m.path.end.pose.position));
            t += m.duration;
        }
    }
    out
}

fn at(track: &[(f64, Point2<f64>)], t: f64) -> Point2<f64> {
    let k = track.partition_point(|(s, _)| *s <= t);
    if k == 0 {
        return track[0].1;
    }
    if k == track.len() {
        return track[k - 1].1;
    }
    let ((t0, a), (t1, b)) = (track[k - 1], track[k]);
    if t1 > t0 { a + (b - a) * ((t - t0) / (t1 - t0)) } else { b }
}

/// Steps of one robot one after another; a report after the visit it reads.
fn check_order(steps: &[Step<Trajectory>]) -> Result<(), TestCaseError> {
    for (i, s) in steps.iter().enumerate() {
        for earlier in &steps[..i] {
            let same_robot = earlier.args[0] == s.args[0];
            let reads = s.name == "report" && earlier.name == "visit" && earlier.args[1] == s.args[1];
            if same_robot || reads {
                prop_assert!(
                    s.start >= earlier.end - 1e-9,
                    "{} {:?} starts at {} before {} {:?} ends at {}",
                    s.name,
                    s.args,
                    s.start,
                    earlier.name,
                    earlier.args,
                    earlier.end
                );
            }
        }
    }
    Ok(())
}

fn check_apart(steps: &[Step<Trajectory>], geo: &GeometricPlanner) -> Result<(), TestCaseError> {
    let disks = geo.disks();
    let tracks = timed_points(steps, geo);
    let speed = Tracks::new(steps, &disks).top_speed().max(1e-3);
    let smallest = disks.iter().map(|d| d.radius).fold(f64::INFINITY, f64::min);
    // Between samples `dt` apart two centres' distance changes by at most 2 v dt, so an
    // overlap deeper than v dt (at some instant) still shows at the nearest sample: with
    // v dt a hundredth of the smallest radius, only overlaps shallower than 1% of a
    // radius could slip through, and the resolver keeps 5% of clearance.
    let dt = 0.01 * smallest / speed;
    let horizon = steps.iter().map(|s| s.end).fold(0.0, f64::max);
    let n = (horizon / dt).ceil() as usize;
    for k in 0..=n {
        let t = (k as f64 * dt).min(horizon);
        for a in 0..disks.len() {
            for b in a + 1..disks.len() {
                let d = (at(&tracks[a], t) - at(&tracks[b], t)).norm();
                // 1 mm for the sampled arcs' chords.
                let reach = disks[a].radius + disks[b].radius - 1e-3;
                prop_assert!(
                    d >= reach,
                    "r{a} and r{b} overlap at {t:.3} s: {d:.3} m apart, reach {reach:.3}"
                );
            }
        }
    }
    Ok(())
}

proptest! {
    // 24 cases by default (about 15 s in a debug build); PROPTEST_CASES=N for more.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|n| n.parse().ok()).unwrap_or(24),
        ..ProptestConfig::default()
    })]

    #[test]
    fn resolved_robots_never_overlap_and_steps_keep_their_order(m in mission()) {
        let (mut steps, geo, mut state) = plan(&m);
        check_order(&steps)?;
        match resolve(&mut steps, &geo, &mut state, &MeetConfig::default()) {
            Ok(_) => {}
            // What no wait or detour undoes: a pose the plan chose for one robot (the end
            // of a motion) overlaps a place where the other stands (its start, or the end
            // of one of its motions) for as long as the first needs it. Choosing other
            // poses is the planner's work, not a wait's: the resolver may give up then,
            // and only then.
            Err(MeetError::Blocked { a, b, .. }) => {
                let disks = geo.disks();
                let index = |r| disks.iter().position(|d| d.robot == r).unwrap();
                let (i, j) = (index(a), index(b));
                let reach = disks[i].radius + disks[j].radius + 0.1;
                let poses = |d: usize| {
                    let ends = steps.iter().flat_map(|s| s.approach.iter().chain(&s.behaviour));
                    let ends = ends.filter(|m| m.path.robot == disks[d].robot).map(|m| m.path.end.pose.position);
                    std::iter::once(disks[d].start).chain(ends).collect::<Vec<_>>()
                };
                let (pi, pj) = (poses(i), poses(j));
                let touch = pi.iter().any(|p| pj.iter().any(|q| (p - q).norm() < reach));
                prop_assert!(touch, "blocked, yet no pose of one overlaps a place where the other stands");
                return Ok(());
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
        check_order(&steps)?;
        check_apart(&steps, &geo)?;
        // And the library's own independent check agrees.
        let found = overlaps(&steps, &geo.disks(), &OverlapCheck::default()).expect("within its limit");
        prop_assert!(found.is_empty(), "{found:?}");
    }
}

/// Two robots cross the same corridor at once: one must wait, and then they are apart.
#[test]
fn crossing_robots_wait_for_each_other() {
    let m = Mission {
        // Their straight paths cross about 7.8 m and 7.2 m from their starts.
        robots: vec![(0.6, 1.0), (0.6, 0.92)],
        spots: vec![(4, 0.0, -2.0), (0, 0.0, 0.0)],
        tasks: vec![(0, 0, None), (1, 1, None)],
    };
    let (mut steps, geo, mut state) = plan(&m);
    let disks = geo.disks();
    let tracks = Tracks::new(&steps, &disks);
    assert!(
        tracks.first_conflict(0.0, tracks.sampling(0.01), 0.0).is_some(),
        "the test's premise: the robots meet before resolution"
    );
    let before = steps.iter().map(|s| s.end).fold(0.0, f64::max);
    let done = resolve(&mut steps, &geo, &mut state, &MeetConfig::default()).expect("resolved");
    assert!(!done.waits.is_empty() && done.detours.is_empty(), "someone waits: {done:?}");
    let after = steps.iter().map(|s| s.end).fold(0.0, f64::max);
    assert!(after > before, "the wait costs time: {before} -> {after}");
    check_apart(&steps, &geo).expect("apart");
}

/// A mission random testing found (four robots, eight steps) on which waits used to
/// chase each other past the limit.
#[test]
fn four_robots_on_a_found_mission_are_kept_apart() {
    let m = Mission {
        robots: vec![
            (0.31815965318450923, 0.573016671219676),
            (0.6894160904626735, 1.2363806830212583),
            (0.5809321745620094, 0.7918179601986192),
            (0.6057660778403148, 0.6372399483398067),
        ],
        spots: vec![
            (7, 0.9148658185367329, -0.6031339023044384),
            (8, -1.0160669802179092, 0.9002381234316625),
            (9, -0.8723061803659832, -0.5997364210837993),
            (11, -0.08849287121714672, -0.8884324081789758),
            (13, 0.31843891585949224, -0.8480203286804845),
            (14, 1.3836709356259276, 1.1117961555400873),
        ],
        tasks: vec![(1, 0, None), (1, 1, None), (1, 2, Some(3)), (2, 3, None), (2, 4, None), (3, 5, Some(0))],
    };
    let (mut steps, geo, mut state) = plan(&m);
    // r0 passes r1's last spot before r1 stands there, and reaches r3's spot after r3
    // left it, which r3 does once r1 has visited: a wait of r1 for r0 delays r3, and
    // a wait of r0 for r3 makes r0 late for r1. Only going round ends it.
    let done = resolve(&mut steps, &geo, &mut state, &MeetConfig::default()).expect("resolved");
    assert!(!done.detours.is_empty(), "a detour: {done:?}");
    check_order(&steps).expect("in order");
    check_apart(&steps, &geo).expect("apart");
}

//! The live executive on the seed's mission, driven as the scenario simulator drives it:
//! the executed steps' times, exactly, and a step in flight that a change leaves alone.

use htn_support::mission::domain;
use htn_support::mission::file;

use htn::SearchConfig;
use htn::execute::{Executor, Mission, Ran, Run, Scenario};

fn run(text: &str) -> Run {
    let m =
        file::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/mission/seed.toml")))
            .unwrap();
    let mission = Mission {
        domain: &domain::DOMAIN,
        problem: m.problem,
        world: m.world,
        config: SearchConfig::first_plan(),
    };
    let scenario = Scenario::parse(text, "test.toml").unwrap();
    Executor::new(&mission).unwrap().run(&scenario).unwrap()
}

/// (action, start, end, how) of each executed step, times to the centisecond.
fn executed(run: &Run) -> Vec<(String, f64, f64, Ran)> {
    let r = |t: f64| (t * 100.0).round() / 100.0;
    run.executed.iter().map(|e| (e.action.clone(), r(e.start), r(e.end), e.ran.clone())).collect()
}

fn step(action: &str, start: f64, end: f64) -> (String, f64, f64, Ran) {
    (action.to_owned(), start, end, Ran::Done)
}

/// The seed's five steps done one after another, ending at `ends`.
fn seed_steps(ends: [f64; 5]) -> Vec<(String, f64, f64, Ran)> {
    let actions =
        ["(photo r1 A)", "(sample r1 A)", "(calibrate r1 side_sensor)", "(sweep r1 C)", "(photo r1 B)"];
    let starts = std::iter::once(0.0).chain(ends);
    actions.iter().zip(starts).zip(ends).map(|((a, start), end)| step(a, start, end)).collect()
}

/// The two-robot warehouse mission.
fn warehouse() -> Mission<'static> {
    let m = file::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/mission/warehouse.toml"
    )))
    .unwrap();
    Mission {
        domain: &domain::DOMAIN,
        problem: m.problem,
        world: m.world,
        config: SearchConfig::first_plan(),
    }
}

#[test]
fn each_step_starts_when_the_one_before_it_ends() {
    let run = run("");
    assert!(run.goals_reached);
    assert_eq!(executed(&run), seed_steps([21.42, 24.92, 24.92, 48.51, 61.8]));
}

#[test]
fn a_rock_seen_during_the_sweep_leaves_it_alone_and_the_drive_to_b_starts_when_it_ends() {
    // The rock comes at 30 s, the sweep runs 24.92..48.51 away from it: the sweep goes
    // on, and the drive to B, around the rock, starts when the sweep ends (18.07 s
    // instead of 13.29).
    let run = run(include_str!("../examples/repair/rock.toml"));
    assert!(run.goals_reached);
    assert_eq!(run.repairs.len(), 1);
    assert_eq!(executed(&run), seed_steps([21.42, 24.92, 24.92, 48.51, 66.58]));
}

#[test]
fn a_robot_slower_from_5_s_ends_its_step_in_flight_later_and_drives_the_rest_at_half_speed() {
    // The closed zone at 1 s is off r1's way; from 5 s r1 is twice slower: the 16.42 s
    // left of its drive to A take 32.84 (ending at 37.84), and every later motion takes
    // twice as long: 7.0, 0, 47.18, 26.58.
    let run = run(
        "[[event]]\nkind = \"forbid\"\nt = 1\nname = \"closed\"\nvertices = [[20, 20], [26, 20], [26, 30], [20, 30]]\n\
         [[event]]\nkind = \"delay\"\nt = 5\nrobot = \"r1\"\nfactor = 2\n",
    );
    assert!(run.goals_reached);
    assert_eq!(run.repairs.len(), 2);
    assert_eq!(executed(&run), seed_steps([37.84, 44.84, 44.84, 92.02, 118.6]));
}

#[test]
fn the_warehouse_robots_drive_at_the_same_time() {
    // The sampler's first sample (0..47.94) runs while the picker photographs the shelf
    // end and sweeps the loading bay (0..39.93); each robot's next step starts when its
    // own last one ends: the mission ends at 97.36 s, not at the 163.46 s of the steps
    // one after another.
    let mission = warehouse();
    let run = Executor::new(&mission).unwrap().run(&Scenario::default()).unwrap();
    assert!(run.goals_reached);
    assert_eq!(
        executed(&run),
        [
            step("(photo picker shelf_end)", 0.0, 0.0),
            step("(sweep picker loading_bay)", 0.0, 39.93),
            step("(sample sampler corner)", 0.0, 47.94),
            step("(photo picker pallet)", 39.93, 66.1),
            step("(sample sampler charger)", 47.94, 97.36),
        ]
    );
    assert_eq!((run.clock * 100.0).round() / 100.0, 97.36);
}

#[test]
fn a_zero_time_photo_of_one_robot_does_not_hold_up_the_other_robot_at_0_s() {
    // The schedule ends the picker's photo (0 s long) at 0 s and starts the sampler's
    // first sample at 0 s; the sample does not wait for the photo (no fact, no robot in
    // common), so both go at once.
    let mission = warehouse();
    let mut exec = htn::execute::executive::Executive::new(&mission).unwrap();
    let go: Vec<(u64, String)> =
        exec.dispatch(0.0).unwrap().into_iter().map(|d| (d.step.0, d.action)).collect();
    assert_eq!(go, [(0, "(photo picker shelf_end)".to_owned()), (3, "(sample sampler corner)".to_owned())]);
}

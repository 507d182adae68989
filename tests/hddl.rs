//! HDDL domains compiled by `hddl_domain!`, problems read at run time, plans written in
//! the IPC format. `tests/hddl/logistics.hddl` (ours) uses every construct the compiler
//! supports; the plan below was also accepted by `pandaPIparser -V`.

use htn::pddl::hddl::{self, Order, load_problem, order_tree, write_plan};
use htn::{DescentOrder, NoGeometry, Planner, SearchConfig};

mod logistics {
    htn::hddl_domain!("tests/hddl/logistics.hddl");
}

const P1: &str = include_str!("hddl/logistics-p1.hddl");

fn plan(src: &str) -> Result<String, String> {
    let loaded = load_problem(&logistics::HDDL, src).map_err(|e| e.to_string())?;
    let config = SearchConfig::default().with_record_tree(true).with_node_limit(100_000);
    let solution =
        Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).map_err(|f| f.to_string())?;
    assert!(
        loaded.goal_reached(&solution.plan.steps).map_err(|e| e.to_string())?,
        "the goal holds at the end"
    );
    Ok(write_plan(&solution.plan, &solution.objects))
}

#[test]
fn every_construct_plans_into_the_ipc_format() {
    // The truck, not the cart (a vehicle listed first) nor a package (locatable too);
    // the two deliveries unordered, both before parking at the constant `depot`.
    let expected = "\
==>
0 drive truck1 depot loc-a
1 load truck1 pk1 loc-a
2 drive truck1 loc-a loc-b
3 unload truck1 pk1 loc-b
4 drive truck1 loc-b depot
5 load truck1 pk2 depot
6 drive truck1 depot loc-b
7 unload truck1 pk2 loc-b
8 drive truck1 loc-b depot
root 9
9 deliver-all pk1 pk2 loc-b -> m-deliver-all 10 15 20
10 deliver pk1 loc-b -> m-deliver 11 1 13 3
11 go truck1 loc-a -> m-go-drive 0
13 go truck1 loc-b -> m-go-drive 2
15 deliver pk2 loc-b -> m-deliver 16 5 18 7
16 go truck1 depot -> m-go-drive 4
18 go truck1 loc-b -> m-go-drive 6
20 park truck1 depot -> m-park-depot 21
21 go truck1 depot -> m-go-drive 8
<==
";
    let got = plan(P1).expect("a plan");
    assert_eq!(renumber(&got), renumber(expected), "{got}");
}

/// The plan with compound ids replaced by their rank, so that the test does not fix how
/// ids are allotted, only the tree.
fn renumber(plan: &str) -> String {
    let mut ids: Vec<usize> =
        plan.lines().filter(|l| l.contains("->")).filter_map(|l| l.split(' ').next()?.parse().ok()).collect();
    ids.sort();
    let map = |w: &str| match w.parse::<usize>() {
        Ok(n) => ids.iter().position(|&i| i == n).map_or(w.to_string(), |r| format!("c{r}")),
        Err(_) => w.to_string(),
    };
    plan.lines()
        .map(|l| {
            if l.starts_with("root") || l.contains("->") {
                l.split(' ').map(map).collect::<Vec<_>>().join(" ")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_broken_truck_leaves_no_plan() {
    let src = P1.replace("(at truck1 depot)", "(at truck1 depot) (broken truck1)");
    let err = plan(&src).expect_err("no truck to deliver with");
    assert!(err.contains("no decomposition applies"), "{err}");
}

#[test]
fn a_partial_initial_network_may_run_in_any_order() {
    // Two unordered tasks: the second listed can only go first (pk2 is at depot and
    // its delivery to depot marks it), either order verifies.
    let src = P1.replace(
        "(:htn :parameters () :ordered-subtasks (and (t1 (deliver-all pk1 pk2 loc-b))))",
        "(:htn :parameters () :subtasks (and (a (deliver pk1 loc-b)) (b (deliver pk2 depot))) :ordering ())",
    );
    let src = src.replace("(at truck1 depot))", "(at truck1 loc-b))");
    let got = plan(&src).expect("a plan");
    assert!(got.contains("mark pk2"), "{got}");
    assert!(got.contains("-> m-deliver-there"), "{got}");
}

#[test]
fn bad_problems_are_errors_at_their_line_and_column() {
    let cases = [
        ("(at pk2 depot)", "(at pk3 depot)", "line 8, column 41: unknown object `pk3`"),
        ("(deliver-all pk1 pk2 loc-b)", "(deliver-all pk1 loc-b pk2)", "`loc-b` is of type `location`"),
        ("(deliver-all pk1 pk2 loc-b)", "(deliver-al pk1 pk2 loc-b)", "did you mean `deliver-all`"),
        ("(deliver-all pk1 pk2 loc-b)", "(deliver-all pk1 pk2)", "takes 3 argument(s), found 2"),
        ("(t1 (deliver-all", "(t1 (forall", "is not supported by the HDDL compiler"),
    ];
    for (from, to, message) in cases {
        let src = P1.replace(from, to);
        assert_ne!(src, P1, "{from}");
        let err = match load_problem(&logistics::HDDL, &src) {
            Ok(_) => panic!("{to} was accepted"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(message), "{to}: {err}");
        assert!(err.starts_with("line "), "{err}");
    }
    let cyclic = P1.replace(
        ":ordered-subtasks (and (t1 (deliver-all pk1 pk2 loc-b)))",
        ":subtasks (and (a (deliver pk1 loc-b)) (b (deliver pk2 loc-b))) :ordering (and (< a b) (< b a))",
    );
    let err = load_problem(&logistics::HDDL, &cyclic).expect_err("a cycle").to_string();
    assert!(err.contains("cycle"), "{err}");
}

#[test]
fn orders_read_as_series_parallel_nesting() {
    use Order::{Ordered, Task, Unordered};
    // a < c, b < c: {a, b} then c.
    assert_eq!(
        order_tree(3, &[(0, 2), (1, 2)]),
        Some(Ordered(vec![Unordered(vec![Task(0), Task(1)]), Task(2)]))
    );
    // No ordering: all parallel; a chain: a sequence.
    assert_eq!(order_tree(2, &[]), Some(Unordered(vec![Task(0), Task(1)])));
    assert_eq!(order_tree(3, &[(2, 1), (1, 0)]), Some(Ordered(vec![Task(2), Task(1), Task(0)])));
    // The "N" (a < c, b < c, b < d) is no series-parallel order: one linearisation.
    let n = order_tree(4, &[(0, 2), (1, 2), (1, 3)]).expect("acyclic");
    let Ordered(items) = &n else { panic!("{n:?}") };
    let pos = |i| items.iter().position(|o| *o == Task(i)).expect("every task");
    assert!(pos(0) < pos(2) && pos(1) < pos(2) && pos(1) < pos(3), "{n:?}");
    assert_eq!(order_tree(2, &[(0, 1), (1, 0)]), None);
}

#[test]
fn the_compiled_domain_is_typed_rust() {
    // The items are the macros' own: typed predicates, tasks and the schema.
    assert_eq!(logistics::DOMAIN.schema.name, "mini-logistics");
    assert!(logistics::DOMAIN.task("deliver-all").is_some());
    assert!(logistics::SCHEMA.predicate_named("in").is_some(), "`in` is a Rust keyword, still a predicate");
    assert!(logistics::SCHEMA.predicate_named("type:truck").is_some());
    assert!(logistics::SCHEMA.predicate_named("const:depot").is_some());
    assert_eq!(logistics::HDDL.source, include_str!("hddl/logistics.hddl"));
}

#[test]
fn the_ipc_2020_files_read_when_the_benchmarks_are_here() {
    // The IPC files stay in ../shared (never copied here, so not compiled here either):
    // the reader accepts every domain and problem; benches/hddl.sh plans them.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/hddl-ipc2020");
    if !dir.is_dir() {
        eprintln!("skipped: ../shared/benchmarks/hddl-ipc2020 is absent");
        return;
    }
    for track in
        ["total-order/Rover-GTOHP", "total-order/Transport", "partial-order/Rover", "partial-order/Transport"]
    {
        let d = std::fs::read_to_string(dir.join(track).join("domain.hddl")).expect("the domain");
        let domain = hddl::parse_domain(&d).unwrap_or_else(|e| panic!("{track}: {e}"));
        domain.check().unwrap_or_else(|e| panic!("{track}: {e}"));
        let mut problems = 0;
        for entry in std::fs::read_dir(dir.join(track)).expect("the folder").flatten() {
            let path = entry.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
            if !name.ends_with(".hddl") || name.starts_with("domain") {
                continue;
            }
            let text = std::fs::read_to_string(&path).expect("the problem");
            let p = hddl::parse_problem(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            p.check(&domain).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!p.network.subtasks.is_empty(), "{name}");
            problems += 1;
        }
        assert!(problems >= 20, "{track}: {problems}");
    }
}

/// Both readers of `src`: the quick one must read it (`quick`) or decline it, and read
/// what the careful one reads.
fn same_reading(compiled: &hddl::Compiled, src: &str, quick: bool) {
    let careful = hddl::load_problem_carefully(compiled, src).map(|l| format!("{l:?}"));
    match hddl::load_problem_quickly(compiled, src) {
        Some(l) => {
            assert!(quick, "read quickly, expected to be declined:\n{src}");
            assert_eq!(Ok(format!("{l:?}")), careful.map_err(|e| e.to_string()), "{src}");
        }
        None => assert!(!quick, "declined, expected to be read quickly:\n{src}"),
    }
}

#[test]
fn the_quick_reader_reads_what_the_careful_one_does() {
    let p1 = include_str!("hddl/logistics-p1.hddl");
    same_reading(&logistics::HDDL, p1, true);
    // Case, comments, a partial order with `:ordering`, a negated goal, no goal.
    let variants = [
        p1.replace("(:domain mini-logistics)", "(:DOMAIN Mini-Logistics) ; the domain\n"),
        p1.replace(
            ":ordered-subtasks (and (t1 (deliver-all pk1 pk2 loc-b)))",
            ":subtasks (and (t1 (deliver pk1 loc-b)) (t2 (deliver pk2 loc-b))) :ordering (and (< t2 t1))",
        ),
        p1.replace(":ordered-subtasks (and (t1 (deliver-all pk1 pk2 loc-b)))", ":tasks ()"),
        p1.replace("(at truck1 depot))))", "(not (at truck1 loc-a)))))"),
        p1.replace("(:goal (and (delivered pk1) (delivered pk2) (at truck1 depot)))", ""),
        // Another domain's name (the careful reader does not check it either), and no
        // constraints, as the IPC's problems write them.
        p1.replace("(:domain mini-logistics)", "(:domain other)"),
        p1.replace(":ordered-subtasks (and", ":constraints ( ) :ordered-subtasks (and"),
        p1.replace(":ordered-subtasks (and", ":constraints (and) :ordered-subtasks (and"),
    ];
    for v in &variants {
        same_reading(&logistics::HDDL, v, true);
    }
    // Declined, and read carefully: mistakes and what the quick reader leaves alone.
    let declined = [
        p1.replace("(at cart1 loc-a)", "(at cart1 loc-z)"),
        p1.replace("(at cart1 loc-a)", "(at loc-a cart1)"),
        p1.replace("(at cart1 loc-a)", "(at cart1)"),
        p1.replace("(:domain mini-logistics)", "(:domain)"),
        p1.replace(":ordered-subtasks (and", ":constraints (and (ready)) :ordered-subtasks (and"),
        p1.replace(":ordered-subtasks (and", ":constraints () :constraints () :ordered-subtasks (and"),
        p1.replace("pk1 pk2 - package", "pk1 pk2 - parcel"),
        p1.replace("pk1 pk2 - package", "pk1 pk1 - package"),
        p1.replace("(t1 (deliver-all pk1 pk2 loc-b))", "(t1 (deliver-all pk1 loc-b))"),
        p1.replace("(t1 (deliver-all pk1 pk2 loc-b))", "(t1 (deliver-everything pk1 pk2 loc-b))"),
        p1.replace("(:goal (and", "(:goal (or"),
        p1.replace("(at cart1 loc-a)", "(at cart1 \"loc-a\")"),
        p1.replace("(at cart1 loc-a)", "(at cart1 lôc-a)"),
        format!("{p1})"),
    ];
    for v in &declined {
        same_reading(&logistics::HDDL, v, false);
    }
    same_reading(&roads::HDDL, include_str!("hddl/roads-p1.hddl"), true);
    same_reading(&roads::HDDL, include_str!("hddl/roads-maze.hddl"), true);
    same_reading(&hops::HDDL, include_str!("hddl/hops-p1.hddl"), true);
    same_reading(&hops::HDDL, include_str!("hddl/hops-p2.hddl"), true);
    // Heads the careful reader refuses as atoms, even where the domain has such a
    // predicate: the quick reader declines them too.
    let words = include_str!("hddl/words-p1.hddl");
    same_reading(&words::HDDL, words, true);
    for head in ["assign", "scale-up"] {
        same_reading(&words::HDDL, &words.replace("(:init (done a))", &format!("(:init ({head} a))")), false);
    }
}

mod words {
    htn::hddl_domain!("tests/hddl/words.hddl");
}

mod roads {
    htn::hddl_domain!("tests/hddl/roads.hddl");
}

/// The actions of `solution`'s plan, as the IPC format writes them.
fn actions(solution: &htn::Solution<()>) -> Vec<String> {
    solution.plan.steps.iter().map(|s| s.display(&solution.objects).to_string()).collect()
}

/// The drives of a plan for `roads-p1.hddl` under `loop_check`, or the failure.
fn roads_plan(loop_check: bool) -> Result<Vec<String>, String> {
    let loaded = load_problem(&roads::HDDL, include_str!("hddl/roads-p1.hddl")).map_err(|e| e.to_string())?;
    let config = SearchConfig::default().with_node_limit(20_000).with_loop_check(loop_check);
    let solution =
        Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).map_err(|f| f.to_string())?;
    Ok(actions(&solution))
}

#[test]
fn the_loop_check_ends_a_left_recursion() {
    // Without it, get_to(truck, a) is decomposed inside itself until the node limit.
    let err = roads_plan(false).expect_err("endless descent");
    assert!(err.contains("limit"), "{err}");
    let drives = roads_plan(true).expect("a plan");
    assert_eq!(drives.last().map(String::as_str), Some("(drive truck c d)"), "{drives:?}");
    // A plan drives from where the truck is, road by road: check it step by step.
    let mut at = "a".to_string();
    for d in &drives {
        let w: Vec<&str> = d.trim_matches(['(', ')']).split(' ').collect();
        assert_eq!(w[2], at, "{drives:?}");
        at = w[3].to_string();
    }
}

#[test]
fn committing_to_the_first_unordered_task_misses_plans_that_start_with_another() {
    // A one-way road a -> b: get_to(b) can start, but then get_to(a) cannot be done;
    // the only plan does get_to(a) (already there) first.
    let src = "(define (problem one-way) (:domain roads)
      (:objects a b - location truck - vehicle)
      (:htn :parameters () :subtasks (and (t1 (get_to truck b)) (t2 (get_to truck a))) :ordering ())
      (:init (at truck a) (road a b)))";
    let loaded = load_problem(&roads::HDDL, src).expect("a problem");
    let run = |commit_candidate| {
        let config = SearchConfig::default()
            .with_node_limit(20_000)
            .with_loop_check(true)
            .with_commit_candidate(commit_candidate);
        Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ())
    };
    let err = run(true).expect_err("committed to get_to(b) first");
    assert_eq!(err.kind, htn::FailureKind::NoPlan, "{err}");
    let plan = run(false).expect("get_to(a) first");
    assert_eq!(plan.plan.len(), 2, "noop, then the drive");
}

/// A plan for the roads domain's problem `src` with the loop check on, and descent
/// ordering as asked: its actions and the nodes the search created, or the failure.
fn roads_descent(src: &str, descent_order: bool) -> Result<(Vec<String>, u64), htn::Failure> {
    let loaded = load_problem(&roads::HDDL, src).expect("a problem");
    let descent = if descent_order { DescentOrder::Kept } else { DescentOrder::Off };
    let config =
        SearchConfig::default().with_node_limit(20_000).with_loop_check(true).with_descent_order(descent);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ())?;
    let steps = actions(&solution);
    Ok((steps, solution.stats.nodes))
}

mod hops {
    htn::hddl_domain!("tests/hddl/hops.hddl");
}

/// The steps and node count of a plan for `src` (a `hops.hddl` problem) with the loop
/// check on and `config`'s unordered-task options, or the failure's kind.
fn hops_plan(src: &str, config: SearchConfig) -> Result<(Vec<String>, u64), htn::FailureKind> {
    let loaded = load_problem(&hops::HDDL, src).expect("a problem");
    let config = config.with_node_limit(100_000).with_loop_check(true);
    let solution =
        Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).map_err(|f| f.kind)?;
    let steps = actions(&solution);
    Ok((steps, solution.stats.nodes))
}

#[test]
fn descent_ordering_takes_the_road_towards_the_truck() {
    let maze = include_str!("hddl/roads-maze.hddl");
    // Depth first, get_to(truck, t) first comes from the grid hanging off t, and walks
    // its simple paths (every one a dead end: t is the grid's only exit) until the limit.
    let err = roads_descent(maze, false).expect_err("lost in the grid");
    assert!(matches!(err.kind, htn::FailureKind::NodeLimit(_)), "{err}");
    // Ordered by the nesting to a first action that applies (the distance to the truck,
    // here), the recursion goes through m at once: a shortest route, nothing to undo.
    let (steps, nodes) = roads_descent(maze, true).expect("a plan");
    assert_eq!(steps, ["(drive truck a m)", "(drive truck m t)"]);
    assert!(nodes <= 10, "{nodes} nodes");
}

#[test]
fn descent_ordering_stays_where_the_truck_already_is() {
    // At d already: the author's order tries the recursion before `m-i-am-there`, which
    // drives away and back; the no-op has nothing to decompose before it, so it goes first.
    let there = include_str!("hddl/roads-p1.hddl").replace("(at truck a)", "(at truck d)");
    let (steps, _) = roads_descent(&there, false).expect("a plan");
    assert_eq!(steps.len(), 2, "{steps:?}");
    let (steps, _) = roads_descent(&there, true).expect("a plan");
    assert_eq!(steps, ["(noop truck d)"]);
}

#[test]
fn descent_ordering_leaves_out_what_cannot_start() {
    // No road reaches the truck: every alternative's chain ends at an action that cannot
    // apply, so none is tried and the search fails at once instead of walking the roads.
    let cut = include_str!("hddl/roads-maze.hddl").replace("(road a m) (road m a)", "");
    let err = roads_descent(&cut, true).expect_err("no road to the truck");
    assert_eq!(err.kind, htn::FailureKind::NoPlan, "{err}");
    assert!(err.stats.nodes <= 1, "{} nodes", err.stats.nodes);
}

#[test]
fn unordered_tasks_one_after_another_plan_where_interleaving_them_wanders() {
    // A `go` out of two hops' reach cannot start, so interleaving lets the other `get`s
    // start in its task's middle, and the depth-first search wanders among those
    // interleavings (as on IPC 2020 partial-order Rover pfile06, 08, 12, 13, 15-20).
    let src = include_str!("hddl/hops-p1.hddl");
    let committed = SearchConfig::default().with_commit_candidate(true);
    let err = hops_plan(src, committed.clone()).expect_err("lost among interleavings");
    assert_eq!(err, htn::FailureKind::NodeLimit(100_000));
    let (steps, nodes) = hops_plan(src, committed.with_sequential(true)).expect("one get after another");
    assert!(nodes < 1_000, "{nodes} nodes");
    let transmits = steps.iter().filter(|s| s.starts_with("(transmit")).count();
    assert_eq!(transmits, 8, "every get reported: {steps:?}");
    // One after another: each get's sample is followed by its own transmit before the
    // next sample.
    let kinds: Vec<&str> =
        steps.iter().filter_map(|s| s.split(' ').next()).filter(|k| *k != "(move").collect();
    assert!(kinds.chunks(2).all(|c| c == ["(sample", "(transmit"]), "{kinds:?}");
}

#[test]
fn nodes_that_failed_are_not_searched_again() {
    // Every interleaving: the same state and tasks are reached by many orders of the
    // moves, and each time searched again unless remembered.
    let src = include_str!("hddl/hops-p2.hddl");
    let err = hops_plan(src, SearchConfig::default()).expect_err("the same failures over and over");
    assert_eq!(err, htn::FailureKind::NodeLimit(100_000));
    let (steps, nodes) = hops_plan(src, SearchConfig::default().with_memo_failures(true)).expect("a plan");
    assert!(nodes < 5_000, "{nodes} nodes");
    assert_eq!(steps.iter().filter(|s| s.starts_with("(transmit")).count(), 5, "{steps:?}");
}

/// A `hops.hddl` problem: one `report` from w2 (already sampled), which may go to either
/// seen waypoint, w1 (two hops away) or w5 (where the rover is); `goal` is its `:goal`.
fn report_with_goal(goal: &str) -> String {
    format!(
        "(define (problem report) (:domain hops)
           (:objects w1 w2 w5 w9 - waypoint r0 - rover)
           (:htn :parameters () :subtasks (and (t0 (report r0 w2))))
           (:init (at r0 w5) (has r0 w2) (seen w1) (seen w5)
                  (road r0 w5 w2) (road r0 w2 w5) (road r0 w2 w1) (road r0 w1 w2))
           (:goal {goal}))"
    )
}

#[test]
fn the_search_backtracks_from_a_decomposition_that_misses_the_goal() {
    // Either report plans without a goal; whichever the search tries first, one of the
    // two goals below is missed by it and reached only by backtracking into the other.
    for (goal, end) in [("(at r0 w1)", "(transmit r0 w2 w1)"), ("(at r0 w5)", "(transmit r0 w2 w5)")] {
        let (steps, _) = hops_plan(&report_with_goal(goal), SearchConfig::default()).expect("a plan");
        assert_eq!(steps.last().map(String::as_str), Some(end), "goal {goal}: {steps:?}");
        let loaded = load_problem(&hops::HDDL, &report_with_goal(goal)).expect("a problem");
        assert_eq!(loaded.problem.goal.len(), 1);
    }
    // No decomposition ends at w9: no plan, though every task can be done.
    let err = hops_plan(&report_with_goal("(at r0 w9)"), SearchConfig::default()).expect_err("no plan");
    assert_eq!(err, htn::FailureKind::NoPlan);
    // A negative goal: the rover must not end where it started.
    let (steps, _) =
        hops_plan(&report_with_goal("(not (at r0 w5))"), SearchConfig::default()).expect("a plan");
    assert_eq!(steps.last().map(String::as_str), Some("(transmit r0 w2 w1)"), "{steps:?}");
}

/// Every fact of `state`, predicate by predicate, in the state's order, and its
/// fingerprint.
fn all_facts(state: &htn::state::State) -> (Vec<Vec<htn::state::Fact>>, u64) {
    let facts = (0..state.predicate_count())
        .map(|p| state.facts(htn::schema::PredId(p as u16)).copied().collect())
        .collect();
    (facts, state.fingerprint())
}

#[test]
fn planning_in_place_plans_the_same_and_leaves_the_state_as_it_was() {
    let mut loaded = load_problem(&roads::HDDL, include_str!("hddl/roads-p1.hddl")).expect("the problem");
    let before = all_facts(&loaded.problem.state);
    let config = SearchConfig::default().with_node_limit(20_000).with_loop_check(true);
    let mut planner = Planner::new(NoGeometry).with_config(config);
    let copied = planner.plan(&loaded.problem, ()).expect("a plan");
    assert!(copied.plan.steps.len() > 1);
    // Twice: the second search starts from the state the first one left.
    for _ in 0..2 {
        let in_place = planner.plan_in_place(&mut loaded.problem, ()).expect("a plan");
        assert_eq!(in_place.to_string(), copied.to_string());
        assert_eq!(in_place.stats.nodes, copied.stats.nodes);
        assert_eq!(all_facts(&loaded.problem.state), before);
        assert_eq!(loaded.problem.state.trail_len(), 0);
    }
    // A search stopped by its limit, in the middle of its steps, leaves it as it was too.
    planner.config.limits.node_limit = 3;
    planner.plan_in_place(&mut loaded.problem, ()).expect_err("stopped");
    assert_eq!(all_facts(&loaded.problem.state), before);
}

mod fleet {
    htn::hddl_domain!("tests/hddl/fleet.hddl");
}

/// A plan for `fleet-p1.hddl` under descent ordering, keeping explorations as asked: its
/// actions and the search's statistics.
fn fleet_plan(keep_explorations: bool) -> (Vec<String>, htn::Stats) {
    let loaded = load_problem(&fleet::HDDL, include_str!("hddl/fleet-p1.hddl")).expect("a problem");
    let descent = if keep_explorations { DescentOrder::Kept } else { DescentOrder::Fresh };
    let config =
        SearchConfig::default().with_node_limit(100_000).with_loop_check(true).with_descent_order(descent);
    let solution = Planner::new(NoGeometry).with_config(config).plan(&loaded.problem, ()).expect("a plan");
    let steps = actions(&solution);
    (steps, solution.stats)
}

#[test]
fn kept_explorations_change_nothing_but_how_often_the_search_explores() {
    let (kept_steps, kept) = fleet_plan(true);
    let (fresh_steps, fresh) = fleet_plan(false);
    // Each delivery asks every truck's distance to its package; after one truck drove,
    // the other two's stand, and are taken from the explorations of an earlier state.
    assert!(kept.descents_kept > 0, "{kept:?}");
    assert_eq!(fresh.descents_kept, 0, "{fresh:?}");
    // A stale descent (a truck that moved, read where it was) would send another truck
    // or another road: the same plan, node for node, is the check that none was taken.
    assert_eq!(kept_steps, fresh_steps);
    assert_eq!(kept.nodes, fresh.nodes);
    // Each package goes with the truck nearest it: p1, at l01, with t1 from l00.
    assert_eq!(kept_steps.first().map(String::as_str), Some("(drive t1 l00 l01)"), "{kept_steps:?}");
}

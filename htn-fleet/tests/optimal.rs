//! Allocation against the exhaustive optimum on small instances: robots and tasks at
//! random points of a square, Euclidean times (so the triangle inequality holds), random
//! service times.

use htn_fleet::{Instance, Limits, Routes, allocate, regret_insertion};
use proptest::prelude::*;

/// An instance from points (the robots' depots first, then the tasks) and service times.
fn instance(depots: &[(f64, f64)], tasks: &[(f64, f64, f64)]) -> Instance {
    let points: Vec<(f64, f64)> = depots.iter().copied().chain(tasks.iter().map(|t| (t.0, t.1))).collect();
    let time = points
        .iter()
        .map(|a| points.iter().map(|b| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()).collect())
        .collect();
    let service = std::iter::repeat_n(0.0, depots.len()).chain(tasks.iter().map(|t| t.2)).collect();
    Instance::new(time, service, (0..depots.len()).collect(), (depots.len()..points.len()).collect()).unwrap()
}

/// The least makespan over every assignment and every order.
fn optimum(instance: &Instance) -> f64 {
    fn go(inst: &Instance, left: &mut Vec<usize>, routes: &mut Vec<Vec<usize>>, best: &mut f64) {
        let now = routes.iter().enumerate().map(|(r, route)| inst.finish(r, route)).fold(0.0, f64::max);
        if now >= *best {
            return;
        }
        let Some(v) = left.pop() else {
            *best = now;
            return;
        };
        for r in 0..routes.len() {
            for k in 0..=routes[r].len() {
                routes[r].insert(k, v);
                go(inst, left, routes, best);
                routes[r].remove(k);
            }
        }
        left.push(v);
    }
    let mut best = f64::INFINITY;
    go(instance, &mut instance.tasks.clone(), &mut vec![Vec::new(); instance.depots.len()], &mut best);
    best
}

fn every_task_once(instance: &Instance, routes: &Routes) -> Result<(), TestCaseError> {
    let mut seen: Vec<usize> = routes.routes.iter().flatten().copied().collect();
    seen.sort_unstable();
    prop_assert_eq!(seen, instance.tasks.clone());
    prop_assert_eq!(routes.routes.len(), instance.depots.len());
    Ok(())
}

fn point() -> impl Strategy<Value = (f64, f64)> {
    (0.0f64..100.0, 0.0f64..100.0)
}

proptest! {
    #[test]
    fn routes_visit_every_task_once_and_improving_never_makes_them_worse(
        depots in prop::collection::vec(point(), 1..4),
        tasks in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0, 0.0f64..20.0), 0..7),
        paces in prop::collection::vec(0.5f64..2.0, 3),
        paced in any::<bool>(),
    ) {
        let mut inst = instance(&depots, &tasks);
        if paced {
            inst = inst.with_pace(paces[..depots.len()].to_vec()).unwrap();
        }
        let first = regret_insertion(&inst);
        let limits = Limits { rounds: 50, ..Limits::default() };
        let improved = allocate(&inst, &limits);
        every_task_once(&inst, &first)?;
        every_task_once(&inst, &improved)?;
        let (a, b) = (first.makespan(&inst), improved.makespan(&inst));
        prop_assert!(b <= a + 1e-9, "{} -> {}", a, b);
        prop_assert!(b >= optimum(&inst) - 1e-9);
    }
}

/// On 300 seeded instances of 2 or 3 robots and 5 or 6 tasks: how often the first
/// allocation and the improved one reach the exhaustive optimum, and how far off the
/// improved one is at worst. Measured: regret insertion alone 169 of 300, improved 276
/// of 300, the worst improved one 18.3 % above the optimum (the time limit set far
/// enough that the rounds, not the clock, end each search: the figures are exact).
#[test]
fn the_local_search_reaches_the_optimum_on_most_small_instances() {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut unit = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut first_hits, mut hits, mut worst) = (0, 0, 0.0f64);
    for case in 0..300 {
        let depots: Vec<(f64, f64)> = (0..2 + case % 2).map(|_| (unit() * 100.0, unit() * 100.0)).collect();
        let tasks: Vec<(f64, f64, f64)> =
            (0..5 + case % 2).map(|_| (unit() * 100.0, unit() * 100.0, unit() * 20.0)).collect();
        let inst = instance(&depots, &tasks);
        let best = optimum(&inst);
        let close = |m: f64| m <= best * (1.0 + 1e-9);
        first_hits += usize::from(close(regret_insertion(&inst).makespan(&inst)));
        let limits = Limits { time: std::time::Duration::from_secs(600), ..Limits::default() };
        let ours = allocate(&inst, &limits).makespan(&inst);
        hits += usize::from(close(ours));
        worst = worst.max(ours / best - 1.0);
    }
    assert_eq!((first_hits, hits), (169, 276), "worst {:.1} %", worst * 100.0);
    assert!((worst - 0.183).abs() < 1e-3, "worst {:.1} %", worst * 100.0);
}

//! `improve`: the improvement from routes given (an anytime caller's first allocation).

use htn_fleet::{Instance, Limits, Routes, improve};

/// Depots at 0 (robot 0) and 45 (robot 1), tasks at 10, 20 and 30 on a line (times
/// add up along it). Robot 0 taking 10 and 20 (done at 20 s) and robot 1 taking 30 (at
/// 15 s) is the one best split: robot 0 alone is done at 30 s, robot 1 taking 20 and 30
/// at 25 s. From robot 0 driving 30, 20, 10 (done at 50 s), the improvement finds it.
#[test]
fn improve_finds_the_one_best_split_from_a_bad_start() {
    let at = [0.0, 45.0, 10.0, 20.0, 30.0];
    let time = at.iter().map(|a| at.iter().map(|b: &f64| (a - b).abs()).collect()).collect();
    let instance = Instance::new(time, vec![0.0; 5], vec![0, 1], vec![2, 3, 4]).unwrap();
    let bad = Routes { routes: vec![vec![4, 3, 2], vec![]] };
    assert_eq!(bad.makespan(&instance), 50.0);
    let better = improve(&instance, bad, &Limits::default());
    assert_eq!(better.routes, [vec![2, 3], vec![4]]);
    assert_eq!(better.finishes(&instance), [20.0, 15.0]);
    assert_eq!(improve(&instance, better.clone(), &Limits::default()), better, "the best stays");
    let wrong = Routes { routes: vec![vec![4, 3, 2]] };
    assert_eq!(
        improve(&instance, wrong.clone(), &Limits::default()),
        wrong,
        "one route for two robots: as given"
    );
}

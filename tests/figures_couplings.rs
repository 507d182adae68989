//! The figures of the couplings example beyond the planning request counts that
//! tests/couplings.rs pins: the information requests of the advised column and the
//! distance every coupling's plan drives, on Pb1-0 and Pb1-1 worked out by hand.

use htn_support::couplings::{Column, instance, run};

/// The robot starts at (5, 50); objective i (from 0) has viewpoint a at (20 + 20 i, 60)
/// and b at (20 + 20 i, 25). With every a free the plan drives start -> o1a (15 across, 10
/// up: √325) then 20 m to each next a: √325 + 60. With o4a blocked (Pb1-1) the last leg
/// goes from o3a (60, 60) to o4b (80, 25): √(20² + 35²) = √1625, clear of the rock at
/// x 76..84, y 56..64 (the segment is at y = 32 when x = 76).
#[test]
fn every_coupling_drives_the_hand_computed_distance() {
    let free = 325f64.sqrt() + 60.0;
    let one_blocked = 325f64.sqrt() + 40.0 + 1625f64.sqrt();
    for c in Column::ALL {
        for (k, want) in [(0, free), (1, one_blocked)] {
            let r = run(&instance(4, k), c).unwrap_or_else(|f| panic!("Pb1-{k}, {}: {f}", c.name()));
            assert_eq!(r.actions, 4, "Pb1-{k}, {}", c.name());
            assert!((r.length - want).abs() < 1e-6, "Pb1-{k}, {}: {} m, not {want}", c.name(), r.length);
        }
    }
}

/// Only the advised column asks "how far is it?": `look`'s `order_by` measures both
/// viewpoints of each of the 4 objectives before trying one, 8 requests whatever is
/// blocked (a blocked viewpoint is measured, found unreachable and never planned).
#[test]
fn information_requests_are_two_per_objective_with_advice_and_none_without() {
    for k in 0..=4 {
        for c in Column::ALL {
            let r = run(&instance(4, k), c).unwrap_or_else(|f| panic!("Pb1-{k}, {}: {f}", c.name()));
            let want = if c == Column::InterleavedWithAdvice { 8 } else { 0 };
            assert_eq!(r.information_requests, want, "Pb1-{k}, {}", c.name());
        }
    }
}

//! The seed's coupling table: the feedback and interleaved columns reproduced exactly,
//! the hierarchical column of our model, and advice never costing planning requests.

use htn_support::couplings as experiment;

use experiment::{Column, instance, run};

fn column(c: Column) -> Vec<u64> {
    (0..=4).map(|k| run(&instance(4, k), c).expect("a plan").planning_requests).collect()
}

#[test]
fn with_feedback_matches_the_seed() {
    assert_eq!(column(Column::WithFeedback), [4, 8, 11, 13, 14]);
}

#[test]
fn interleaved_matches_the_seed() {
    assert_eq!(column(Column::Interleaved), [4, 5, 6, 7, 8]);
}

#[test]
fn hierarchical_grows_much_faster_than_the_others() {
    // The seed reports 4, 8, 17, 43, 112; our model (next task plan in depth-first order,
    // refinement from the first action, stopping at the first refusal) gives these.
    assert_eq!(column(Column::Hierarchical), [4, 8, 14, 22, 30]);
    let sixteen = run(&instance(16, 16), Column::Hierarchical).unwrap().planning_requests;
    assert_eq!(sixteen, (1 << 17) - 2);
}

#[test]
fn advice_needs_no_more_planning_requests_than_interleaved() {
    for n in [4, 8, 16] {
        for k in [0, n / 2, n] {
            let inst = instance(n, k);
            let plain = run(&inst, Column::Interleaved).unwrap();
            let advised = run(&inst, Column::InterleavedWithAdvice).unwrap();
            assert!(advised.planning_requests <= plain.planning_requests, "Pb{n}-{k}");
            assert_eq!(advised.planning_requests, n as u64, "the blocked viewpoints are never asked for");
            assert_eq!(advised.actions, n);
        }
    }
}

#[test]
fn every_coupling_finds_the_same_plan() {
    let inst = instance(4, 2);
    let lengths: Vec<f64> = Column::ALL.iter().map(|&c| run(&inst, c).unwrap().length).collect();
    assert!(lengths.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-9), "{lengths:?}");
}

#[test]
fn the_log_counts_what_was_sent_and_round_trips_as_json() {
    let r = run(&instance(4, 3), Column::Interleaved).unwrap();
    let refused = r.log.messages.iter().filter(|m| matches!(m.reply, htn::Reply::Impossible(_))).count();
    assert_eq!(refused, 3);
    assert_eq!(r.log.counts().planning(), r.planning_requests);
    let json = serde_json::to_string(&r.log).unwrap();
    let back: htn::MessageLog = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r.log);
}

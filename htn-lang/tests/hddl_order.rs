//! Partial orders: their closure and their series-parallel reading, on hand-drawn cases.

use htn_lang::hddl::{Order, order_tree, ordering_closure};

#[test]
fn the_closure_is_transitive_and_ignores_pairs_out_of_range() {
    // 0 < 1 < 2, and two pairs naming a subtask 3 that a network of three has not.
    let c = ordering_closure(3, &[(0, 1), (1, 2), (0, 3), (3, 0)]);
    assert_eq!(c, vec![vec![false, true, true], vec![false, false, true], vec![false, false, false]]);
    assert_eq!(ordering_closure(2, &[(2, 2)]), vec![vec![false; 2]; 2]);
}

#[test]
fn a_diamond_is_a_sequence_around_a_parallel_pair() {
    // 0 before 1 and 2, both before 3.
    let tree = order_tree(4, &[(0, 1), (0, 2), (1, 3), (2, 3)]);
    let expected = Order::Ordered(vec![
        Order::Task(0),
        Order::Unordered(vec![Order::Task(1), Order::Task(2)]),
        Order::Task(3),
    ]);
    assert_eq!(tree, Some(expected));
}

#[test]
fn a_cycle_has_no_reading() {
    assert_eq!(order_tree(3, &[(0, 1), (1, 2), (2, 0)]), None);
}

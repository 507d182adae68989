//! A task network's partial order read as series-parallel nesting.

/// A series-parallel reading of a partial order: what `htn`'s networks express.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Order {
    /// One subtask (its index).
    Task(usize),
    /// Each child before the next.
    Ordered(Vec<Order>),
    /// The children in any order.
    Unordered(Vec<Order>),
}

/// The transitive closure of `before < after` pairs over `n` subtasks:
/// `closure[i][j]` when `i` comes before `j` (pairs out of range are ignored). Networks
/// are small (tens of subtasks), so a matrix.
pub fn ordering_closure(n: usize, pairs: &[(usize, usize)]) -> Vec<Vec<bool>> {
    let mut before = vec![vec![false; n]; n];
    for &(a, b) in pairs {
        if a < n && b < n {
            before[a][b] = true;
        }
    }
    for k in 0..n {
        let via = before[k].clone();
        for row in before.iter_mut().filter(|row| row[k]) {
            row.iter_mut().zip(&via).filter(|(_, v)| **v).for_each(|(b, _)| *b = true);
        }
    }
    before
}

/// The series-parallel order of `n` subtasks under `before < after` pairs: parallel
/// groups (no ordering between them) become [`Order::Unordered`], sequences of groups
/// each wholly before the next [`Order::Ordered`]. An order that is neither (an "N"
/// shape) is read as one of its linearisations: sound (each plan respects every `<`),
/// possibly missing plans that interleave. `None` if the pairs have a cycle.
pub fn order_tree(n: usize, pairs: &[(usize, usize)]) -> Option<Order> {
    let before = ordering_closure(n, pairs);
    if (0..n).any(|i| before[i][i]) {
        return None;
    }
    Some(split(&(0..n).collect::<Vec<_>>(), &before))
}

fn split(set: &[usize], before: &[Vec<bool>]) -> Order {
    if let [one] = set {
        return Order::Task(*one);
    }
    // Parallel: connected components of the comparability graph.
    let mut comp = vec![usize::MAX; set.len()];
    let mut count = 0;
    for start in 0..set.len() {
        if comp[start] != usize::MAX {
            continue;
        }
        comp[start] = count;
        let mut todo = vec![start];
        while let Some(i) = todo.pop() {
            for j in 0..set.len() {
                if comp[j] == usize::MAX && (before[set[i]][set[j]] || before[set[j]][set[i]]) {
                    comp[j] = count;
                    todo.push(j);
                }
            }
        }
        count += 1;
    }
    if count > 1 {
        let groups = (0..count)
            .map(|c| {
                split(
                    &set.iter().zip(&comp).filter(|(_, k)| **k == c).map(|(s, _)| *s).collect::<Vec<_>>(),
                    before,
                )
            })
            .collect();
        return Order::Unordered(groups);
    }
    // Series: topological order (by number of predecessors in the set), cut where every
    // element before the cut precedes every element after it.
    let mut topo = set.to_vec();
    topo.sort_by_key(|&i| set.iter().filter(|&&j| before[j][i]).count());
    let mut parts = Vec::new();
    let mut from = 0;
    for cut in 1..topo.len() {
        if topo[from..cut].iter().all(|&a| topo[cut..].iter().all(|&b| before[a][b])) {
            parts.push(split(&topo[from..cut], before));
            from = cut;
        }
    }
    if from == 0 {
        // Not series-parallel: one linearisation.
        return Order::Ordered(topo.into_iter().map(Order::Task).collect());
    }
    parts.push(split(&topo[from..], before));
    Order::Ordered(parts)
}

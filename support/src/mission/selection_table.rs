//! The figures of the oversubscribed example: goal selection's utility against the greedy
//! first selection and the exact optimum, per size and over every instance, and the
//! exact optimum itself (every subset of the goals planned, best first).

use htn::selection::Goal;

/// One instance's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Utility of the goals `select` chose.
    pub ours: f64,
    /// Utility of the greedy first selection.
    pub greedy: f64,
    /// The best utility over every subset, when the goals were few enough to plan them all.
    pub optimum: Option<f64>,
    /// Wall time of the selection, ms.
    pub ms: f64,
    /// Wall time of the greedy selection, ms.
    pub greedy_ms: f64,
    /// Whether the selection stopped at one of its limits.
    pub stopped: bool,
}

impl Row {
    /// Whether `ours` reached the optimum (to 1e-9); `false` when the optimum is unknown.
    pub fn reached_optimum(&self) -> bool {
        self.optimum.is_some_and(|o| self.ours >= o - 1e-9)
    }
}

/// `ours / of`; 1 when `of` is unknown or not positive (nothing to reach).
pub fn ratio(ours: f64, of: Option<f64>) -> f64 {
    match of {
        Some(o) if o > 0.0 => ours / o,
        _ => 1.0,
    }
}

/// The arithmetic mean; 0 for no value.
pub fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

/// The median (the mean of the two middle values of an even count); 0 for no value.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

/// What every goal of a mission is worth together: what a selection's utility is out of.
pub fn offered(goals: &[Goal]) -> f64 {
    goals.iter().map(|g| g.utility).sum()
}

/// The first line of a mission's selection: `NAME: N goals, chose K (utility U of
/// OFFERED) in MS ms`.
pub fn headline(mission: &str, goals: usize, chosen: usize, utility: f64, offered: f64, ms: f64) -> String {
    format!("{mission}: {goals} goals, chose {chosen} (utility {utility} of {offered}) in {ms:.1} ms")
}

/// The row of one size: `| goals | robots | instances | utility ours | greedy | optimum |
/// ours / optimum | greedy / optimum | optimum reached | median ms | median greedy ms |
/// stopped at a limit | dropped explained |`, the optimum's columns `-` when no instance's
/// optimum is known.
pub fn size_row(goals: usize, robots: usize, rows: &[Row], explained: usize) -> String {
    let known: Vec<&Row> = rows.iter().filter(|r| r.optimum.is_some()).collect();
    let opt = if known.is_empty() {
        "-".to_owned()
    } else {
        format!("{:.1}", mean(known.iter().filter_map(|r| r.optimum)))
    };
    let (vs_opt, greedy_opt, reached) = if known.is_empty() {
        ("-".to_owned(), "-".to_owned(), "-".to_owned())
    } else {
        (
            format!("{:.3}", mean(known.iter().map(|r| ratio(r.ours, r.optimum)))),
            format!("{:.3}", mean(known.iter().map(|r| ratio(r.greedy, r.optimum)))),
            format!("{}/{}", known.iter().filter(|r| r.reached_optimum()).count(), known.len()),
        )
    };
    format!(
        "| {goals} | {robots} | {} | {:.1} | {:.1} | {opt} | {vs_opt} | {greedy_opt} | {reached} | {:.1} | {:.1} | {} | {explained} |",
        rows.len(),
        mean(rows.iter().map(|r| r.ours)),
        mean(rows.iter().map(|r| r.greedy)),
        median(rows.iter().map(|r| r.ms).collect()),
        median(rows.iter().map(|r| r.greedy_ms).collect()),
        rows.iter().filter(|r| r.stopped).count(),
    )
}

/// The two closing lines over every instance: the median time and the mean of ours over
/// greedy (a ratio below 0 counted as 0) over all; the mean of ours over the optimum, how
/// many reached it and the median time over those whose optimum is known.
pub fn summary(all: &[Row]) -> [String; 2] {
    let known: Vec<&Row> = all.iter().filter(|r| r.optimum.is_some()).collect();
    let mean_ratio = mean(known.iter().map(|r| ratio(r.ours, r.optimum)));
    let reached = known.iter().filter(|r| r.reached_optimum()).count();
    let median_ms = median(known.iter().map(|r| r.ms).collect());
    [
        format!(
            "all {} instances: median time {:.1} ms, mean utility ours / greedy {:.3}",
            all.len(),
            median(all.iter().map(|r| r.ms).collect()),
            mean(all.iter().map(|r| ratio(r.ours, Some(r.greedy)).max(0.0)))
        ),
        format!(
            "selection: {} instances, mean utility ratio {mean_ratio:.3} (ours / optimum), optimum reached {reached}/{}, median time {median_ms:.1} ms",
            known.len(),
            known.len()
        ),
    ]
}

/// The most goals [`best_subset`] enumerates the subsets of (2^20, about a million).
pub const MAX_EXHAUSTIVE: usize = 20;

/// The best utility over the subsets of the `possible` goals (indexes into `utilities`)
/// that `plans` accepts: subsets by decreasing utility (fewer goals first among equals),
/// each asked in turn until the first accepted; the empty subset is worth 0 and never
/// asked. `None` when more than [`MAX_EXHAUSTIVE`] goals are possible.
pub fn best_subset(
    utilities: &[f64],
    possible: &[usize],
    mut plans: impl FnMut(&[usize]) -> bool,
) -> Option<f64> {
    if possible.len() > MAX_EXHAUSTIVE {
        return None;
    }
    let mut all: Vec<(f64, u32)> = (0..1u32 << possible.len())
        .map(|mask| {
            let u = possible
                .iter()
                .enumerate()
                .filter(|(k, _)| mask >> k & 1 == 1)
                .map(|(_, &g)| utilities[g])
                .sum();
            (u, mask)
        })
        .collect();
    all.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.count_ones().cmp(&b.1.count_ones())));
    for (u, mask) in all {
        let subset: Vec<usize> =
            possible.iter().enumerate().filter(|(k, _)| mask >> k & 1 == 1).map(|(_, &g)| g).collect();
        if subset.is_empty() || plans(&subset) {
            return Some(u);
        }
    }
    Some(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(ours: f64, greedy: f64, optimum: Option<f64>, ms: f64) -> Row {
        Row { ours, greedy, optimum, ms, greedy_ms: ms / 10.0, stopped: false }
    }

    #[test]
    fn ratio_mean_and_median_on_small_cases() {
        assert_eq!(ratio(3.0, Some(4.0)), 0.75);
        assert_eq!(ratio(3.0, Some(0.0)), 1.0, "nothing to reach");
        assert_eq!(ratio(3.0, None), 1.0);
        assert_eq!(mean([1.0, 2.0, 6.0].into_iter()), 3.0);
        assert_eq!(mean(std::iter::empty()), 0.0);
        assert_eq!(median(vec![5.0, 1.0, 3.0]), 3.0, "the middle one once sorted");
        assert_eq!(median(vec![4.0, 1.0, 3.0, 10.0]), 3.5, "(3 + 4) / 2");
        assert_eq!(median(Vec::new()), 0.0);
    }

    /// Three instances of 5 goals: ours 6, 8, 9 of optima 8, 8, 10; greedy 4, 8, 5.
    /// Ours / optimum: (0.75 + 1 + 0.9) / 3 = 0.8833; greedy / optimum: (0.5 + 1 + 0.5) / 3
    /// = 0.6667; one of three reached its optimum; times 30, 10, 20 ms: median 20.
    #[test]
    fn a_size_row_and_the_summary_on_three_instances() {
        let rows =
            [row(6.0, 4.0, Some(8.0), 30.0), row(8.0, 8.0, Some(8.0), 10.0), row(9.0, 5.0, Some(10.0), 20.0)];
        assert_eq!(
            size_row(5, 1, &rows, 4),
            "| 5 | 1 | 3 | 7.7 | 5.7 | 8.7 | 0.883 | 0.667 | 1/3 | 20.0 | 2.0 | 0 | 4 |"
        );
        // Ours / greedy: (1.5 + 1 + 1.8) / 3 = 1.4333.
        assert_eq!(
            summary(&rows),
            [
                "all 3 instances: median time 20.0 ms, mean utility ours / greedy 1.433".to_owned(),
                "selection: 3 instances, mean utility ratio 0.883 (ours / optimum), optimum reached 1/3, median time 20.0 ms"
                    .to_owned()
            ]
        );
    }

    #[test]
    fn a_size_without_a_known_optimum_shows_dashes() {
        let mut stopped = row(2.0, 1.0, None, 7.0);
        stopped.stopped = true;
        assert_eq!(
            size_row(40, 4, &[stopped], 0),
            "| 40 | 4 | 1 | 2.0 | 1.0 | - | - | - | - | 7.0 | 0.7 | 1 | 0 |"
        );
    }

    /// Goals worth 5, 4 and 3, the second not possible alone. Of the subsets of {0, 2}:
    /// {0, 2} (8) is refused, {0} (5) accepted: the optimum is 5, found on the second ask.
    #[test]
    fn the_best_subset_is_the_first_accepted_by_decreasing_utility() {
        let mut asked = Vec::new();
        let best = best_subset(&[5.0, 4.0, 3.0], &[0, 2], |s| {
            asked.push(s.to_vec());
            s != [0, 2]
        });
        assert_eq!(best, Some(5.0));
        assert_eq!(asked, [vec![0, 2], vec![0]]);
        assert_eq!(best_subset(&[5.0], &[0], |_| false), Some(0.0), "only the empty subset fits");
        assert_eq!(best_subset(&[1.0; 21], &(0..21).collect::<Vec<_>>(), |_| true), None);
        // 20 goals are still enumerated: all of them, asked first, are accepted.
        let mut asked = 0;
        let all = best_subset(&[1.0; 20], &(0..20).collect::<Vec<_>>(), |_| {
            asked += 1;
            true
        });
        assert_eq!((all, asked), (Some(20.0), 1));
    }

    /// Equal utilities: the subset with fewer goals is asked first.
    #[test]
    fn among_equal_utilities_fewer_goals_come_first() {
        let mut asked = Vec::new();
        best_subset(&[2.0, 1.0, 1.0], &[0, 1, 2], |s| {
            asked.push(s.to_vec());
            false
        });
        assert_eq!(asked[..3], [vec![0, 1, 2], vec![0, 1], vec![0, 2]]);
        assert_eq!(asked[3], [0], "worth 2 with one goal, before {{1, 2}} worth 2 with two");
    }
}

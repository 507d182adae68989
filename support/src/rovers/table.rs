//! The figures of the rover example's tables: a variant's cell on one problem (solved,
//! plan length, time, nodes, path requests), their totals over the problems, and the
//! seed comparison's distance ratio.

use std::time::Duration;

use super::survey;
use crate::cli;

/// Milliseconds, one decimal.
pub fn ms(t: Duration) -> String {
    cli::fixed(t.as_secs_f64() * 1e3, 1)
}

/// What one variant did on one problem.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cell {
    /// Whether a plan was found.
    pub solved: bool,
    /// The IPC plan's length (navigate steps included), 0 when unsolved.
    pub length: usize,
    /// Loading and searching.
    pub time: Duration,
    /// Search nodes.
    pub nodes: u64,
    /// Path planning requests (attitude and behaviour).
    pub requests: u64,
}

impl Cell {
    /// `solved | length | ms | nodes | path requests`, the length `-` when unsolved.
    pub fn text(&self) -> String {
        if self.solved {
            format!("yes | {} | {} | {} | {}", self.length, ms(self.time), self.nodes, self.requests)
        } else {
            format!("no | - | {} | {} | {}", ms(self.time), self.nodes, self.requests)
        }
    }
}

/// A variant's cells added up over the problems.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Total {
    /// Problems solved.
    pub solved: usize,
    /// Plan lengths added up (an unsolved problem adds its 0).
    pub length: usize,
    /// Times added up.
    pub time: Duration,
    /// Nodes added up.
    pub nodes: u64,
    /// Path requests added up.
    pub requests: u64,
}

impl Total {
    /// Adds one problem's cell.
    pub fn add(&mut self, c: &Cell) {
        self.solved += usize::from(c.solved);
        self.length += c.length;
        self.time += c.time;
        self.nodes += c.nodes;
        self.requests += c.requests;
    }

    /// `solved/problems | length | ms | nodes | path requests |`: the total row's cell.
    pub fn text(&self, problems: usize) -> String {
        format!(
            " {}/{problems} | {} | {} | {} | {} |",
            self.solved,
            self.length,
            ms(self.time),
            self.nodes,
            self.requests
        )
    }
}

/// The seed comparison's `time | metres` cell of a variant, `time (limit) | -` when its
/// search stopped at a limit.
pub fn comparison_cell(o: &survey::Outcome) -> String {
    if o.solved {
        format!("{} | {}", ms(o.time), cli::fixed(o.distance, 0))
    } else {
        format!("{} (limit) | -", ms(o.time))
    }
}

/// How many times longer task-only's walk is than hybrid + advice's path, `3.1x`; `-`
/// unless both solved.
pub fn distance_ratio(task_only: &survey::Outcome, advised: &survey::Outcome) -> String {
    if task_only.solved && advised.solved {
        format!("{}x", cli::fixed(task_only.distance / advised.distance, 1))
    } else {
        "-".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(solved: bool, length: usize, ms: u64, nodes: u64, requests: u64) -> Cell {
        Cell { solved, length, time: Duration::from_millis(ms), nodes, requests }
    }

    #[test]
    fn a_cell_shows_its_figures_and_the_total_adds_them() {
        let solved = cell(true, 12, 3, 40, 9);
        let unsolved = cell(false, 0, 2000, 1_000_000, 77);
        assert_eq!(solved.text(), "yes | 12 | 3.0 | 40 | 9");
        assert_eq!(unsolved.text(), "no | - | 2000.0 | 1000000 | 77");
        let mut total = Total::default();
        total.add(&solved);
        total.add(&unsolved);
        total.add(&cell(true, 8, 1, 10, 4));
        assert_eq!(
            total,
            Total {
                solved: 2,
                length: 20,
                time: Duration::from_millis(2004),
                nodes: 1_000_050,
                requests: 90
            }
        );
        assert_eq!(total.text(3), " 2/3 | 20 | 2004.0 | 1000050 | 90 |");
    }

    fn outcome(solved: bool, distance: f64) -> survey::Outcome {
        survey::Outcome {
            solved,
            distance,
            time: Duration::from_micros(1_260),
            preprocessing: Duration::ZERO,
            nodes: 0,
            trajectory: Vec::new(),
        }
    }

    #[test]
    fn the_distance_ratio_is_task_only_over_advised_when_both_solved() {
        // 31.4 m walked against 10 m driven: 3.14, printed 3.1x.
        assert_eq!(distance_ratio(&outcome(true, 31.4), &outcome(true, 10.0)), "3.1x");
        assert_eq!(distance_ratio(&outcome(false, 0.0), &outcome(true, 10.0)), "-");
        assert_eq!(distance_ratio(&outcome(true, 31.4), &outcome(false, 0.0)), "-");
        assert_eq!(comparison_cell(&outcome(true, 31.4)), "1.3 | 31");
        assert_eq!(comparison_cell(&outcome(false, 0.0)), "1.3 (limit) | -");
    }
}

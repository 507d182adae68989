//! Query history: identical requests are answered from a cache (impossible ones
//! included, so they are never solved twice), and shortest-path trees from the same
//! source point and robot radius are reused. Counters tell how often each happened.

use crate::error::Impossible;
use crate::shortest_path::ShortestPathTree;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Arc;

/// Hit and miss counters of a [`GeoPlanner`](crate::GeoPlanner)'s history.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistoryStats {
    /// Requests answered from the cache.
    pub hits: u64,
    /// Requests that had to be solved.
    pub misses: u64,
    /// Cache hits whose answer was `Impossible`.
    pub impossible_hits: u64,
    /// Distinct requests found impossible.
    pub impossible_stored: u64,
    /// Shortest-path trees reused.
    pub tree_hits: u64,
    /// Shortest-path trees computed (one Dijkstra each).
    pub tree_misses: u64,
    /// Visibility graphs built (one per distinct robot radius).
    pub graph_builds: u64,
}

/// Key of a tree: robot radius and source point, as exact bit patterns.
pub(crate) type TreeKey = (u64, u64, u64);

/// The cache. Bounded: when a table reaches its capacity it is cleared.
#[derive(Debug)]
pub struct History<A> {
    answers: HashMap<String, A>,
    impossible: HashMap<String, Impossible>,
    trees: HashMap<TreeKey, Arc<ShortestPathTree>>,
    pub(crate) stats: HistoryStats,
    capacity: usize,
}

impl<A: Clone> History<A> {
    /// An empty history holding at most `capacity` answers and trees.
    pub fn new(capacity: usize) -> Self {
        Self {
            answers: HashMap::new(),
            impossible: HashMap::new(),
            trees: HashMap::new(),
            stats: HistoryStats::default(),
            capacity: capacity.max(1),
        }
    }

    /// Looks a request up, counting a hit or a miss.
    pub(crate) fn get(&mut self, key: &str, is_impossible: impl Fn(&A) -> bool) -> Option<A> {
        match self.answers.get(key) {
            Some(a) => {
                self.stats.hits += 1;
                if is_impossible(a) {
                    self.stats.impossible_hits += 1;
                }
                Some(a.clone())
            }
            None => {
                self.stats.misses += 1;
                None
            }
        }
    }

    /// Stores an answer (and remembers it as impossible if it is).
    pub(crate) fn put(&mut self, key: String, answer: A, impossible: Option<Impossible>) {
        if self.answers.len() >= self.capacity {
            self.answers.clear();
        }
        if let Some(why) = impossible {
            if self.impossible.len() >= self.capacity {
                self.impossible.clear();
            }
            if self.impossible.insert(key.clone(), why).is_none() {
                self.stats.impossible_stored += 1;
            }
        }
        self.answers.insert(key, answer);
    }

    /// A cached tree.
    pub(crate) fn tree(&mut self, key: &TreeKey) -> Option<Arc<ShortestPathTree>> {
        let t = self.trees.get(key).cloned();
        if t.is_some() {
            self.stats.tree_hits += 1;
        }
        t
    }

    /// Stores a tree.
    pub(crate) fn put_tree(&mut self, key: TreeKey, tree: Arc<ShortestPathTree>) {
        self.stats.tree_misses += 1;
        if self.trees.len() >= self.capacity {
            self.trees.clear();
        }
        self.trees.insert(key, tree);
    }

    /// Requests known to be impossible, with the reason (request keys are JSON-like).
    pub fn impossible_requests(&self) -> Vec<(String, Impossible)> {
        let mut v: Vec<_> = self.impossible.iter().map(|(k, i)| (k.clone(), i.clone())).collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v
    }

    /// Forgets everything (counters included).
    pub fn clear(&mut self) {
        self.answers.clear();
        self.impossible.clear();
        self.trees.clear();
        self.stats = HistoryStats::default();
    }
}

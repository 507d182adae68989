//! A routing instance: the travel-time matrix, service times, depots and tasks, checked
//! once so that the solver never meets a bad index or a time that is not a number.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What is allocated: nodes (places) with travel times between them, each robot's depot
/// and the tasks, each a node to visit. Serialised as the fleet example's
/// `instance.json` without the names (`time`, `service`, `depots`, `tasks`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Seconds from node `i` to node `j` (not necessarily symmetric).
    pub time: Vec<Vec<f64>>,
    /// Seconds spent at each node when it is a task.
    pub service: Vec<f64>,
    /// Each robot's start node.
    pub depots: Vec<usize>,
    /// The nodes to visit, each by one robot.
    pub tasks: Vec<usize>,
    /// Per robot, how many seconds of its travel a second of `time` is (2: it drives at
    /// half the pace the matrix was measured at); empty: 1 for every robot. Service
    /// times are not scaled.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pace: Vec<f64>,
}

/// An instance the solver cannot take, said with where.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum InstanceError {
    /// The matrix is not square, or the service times do not cover its nodes.
    #[error(
        "the time matrix has {rows} rows but row {row} has {len} entries (and {service} service times): give one row and one service time per node"
    )]
    Shape {
        /// Rows of the matrix.
        rows: usize,
        /// The first row of another length (or the number of rows when the service
        /// times are the problem).
        row: usize,
        /// Its length.
        len: usize,
        /// How many service times there are.
        service: usize,
    },
    /// A time that is negative or not a number.
    #[error("time[{from}][{to}] = {value} is not a number of seconds >= 0")]
    Time {
        /// Row.
        from: usize,
        /// Column.
        to: usize,
        /// The value.
        value: f64,
    },
    /// A service time that is negative or not a number.
    #[error("service[{node}] = {value} is not a number of seconds >= 0")]
    Service {
        /// The node.
        node: usize,
        /// The value.
        value: f64,
    },
    /// A depot or task naming no node.
    #[error("{what} {index} names node {node}, but there are {nodes} nodes")]
    Node {
        /// `depot` or `task`.
        what: &'static str,
        /// Its index in its list.
        index: usize,
        /// The node it names.
        node: usize,
        /// How many nodes there are.
        nodes: usize,
    },
    /// Paces given, but not one per robot.
    #[error("{paces} paces for {robots} robots: give one per robot, or none")]
    Pace {
        /// How many robots.
        robots: usize,
        /// How many paces.
        paces: usize,
    },
    /// A pace that is not a number > 0.
    #[error("pace[{robot}] = {value} is not a number > 0")]
    Speed {
        /// The robot.
        robot: usize,
        /// The value.
        value: f64,
    },
    /// Tasks but no robot to do them.
    #[error("{tasks} tasks but no robot: give at least one depot")]
    NoRobot {
        /// How many tasks.
        tasks: usize,
    },
}

impl Instance {
    /// The instance, checked: a square matrix of times >= 0, one service time >= 0 per
    /// node, depots and tasks naming nodes, a robot when there are tasks.
    pub fn new(
        time: Vec<Vec<f64>>,
        service: Vec<f64>,
        depots: Vec<usize>,
        tasks: Vec<usize>,
    ) -> Result<Self, InstanceError> {
        let instance = Self { time, service, depots, tasks, pace: Vec::new() };
        instance.check()?;
        Ok(instance)
    }

    /// The same with each robot's pace ([`Instance::pace`]), checked.
    pub fn with_pace(mut self, pace: Vec<f64>) -> Result<Self, InstanceError> {
        self.pace = pace;
        self.check()?;
        Ok(self)
    }

    /// Seconds robot `robot` takes from node `from` to node `to`.
    #[inline]
    pub fn travel(&self, robot: usize, from: usize, to: usize) -> f64 {
        self.time[from][to] * self.pace.get(robot).copied().unwrap_or(1.0)
    }

    /// Checks an instance made field by field (or read from a file).
    pub fn check(&self) -> Result<(), InstanceError> {
        let n = self.time.len();
        for (row, r) in self.time.iter().enumerate() {
            if r.len() != n {
                return Err(InstanceError::Shape { rows: n, row, len: r.len(), service: self.service.len() });
            }
        }
        if self.service.len() != n {
            return Err(InstanceError::Shape { rows: n, row: n, len: n, service: self.service.len() });
        }
        for (from, r) in self.time.iter().enumerate() {
            if let Some(to) = r.iter().position(|t| !(t.is_finite() && *t >= 0.0)) {
                return Err(InstanceError::Time { from, to, value: r[to] });
            }
        }
        if let Some(node) = self.service.iter().position(|t| !(t.is_finite() && *t >= 0.0)) {
            return Err(InstanceError::Service { node, value: self.service[node] });
        }
        for (what, list) in [("depot", &self.depots), ("task", &self.tasks)] {
            if let Some(index) = list.iter().position(|&v| v >= n) {
                return Err(InstanceError::Node { what, index, node: list[index], nodes: n });
            }
        }
        if self.depots.is_empty() && !self.tasks.is_empty() {
            return Err(InstanceError::NoRobot { tasks: self.tasks.len() });
        }
        if !self.pace.is_empty() && self.pace.len() != self.depots.len() {
            return Err(InstanceError::Pace { robots: self.depots.len(), paces: self.pace.len() });
        }
        if let Some(robot) = self.pace.iter().position(|p| !(p.is_finite() && *p > 0.0)) {
            return Err(InstanceError::Speed { robot, value: self.pace[robot] });
        }
        Ok(())
    }

    /// When robot `robot` is done with `route` (task nodes in order), from its depot at 0.
    pub fn finish(&self, robot: usize, route: &[usize]) -> f64 {
        let mut at = self.depots[robot];
        let mut t = 0.0;
        for &v in route {
            t += self.travel(robot, at, v) + self.service[v];
            at = v;
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_mistake_is_named_where_it_is() {
        let ok = || (vec![vec![0.0, 1.0], vec![1.0, 0.0]], vec![0.0, 2.0]);
        let (t, s) = ok();
        assert_eq!(Instance::new(t, s, vec![0], vec![1]).map(|i| i.finish(0, &[1])), Ok(3.0));
        let (mut t, s) = ok();
        t[1].pop();
        assert_eq!(
            Instance::new(t, s, vec![0], vec![1]),
            Err(InstanceError::Shape { rows: 2, row: 1, len: 1, service: 2 })
        );
        let (t, _) = ok();
        assert_eq!(
            Instance::new(t, vec![0.0], vec![0], vec![1]),
            Err(InstanceError::Shape { rows: 2, row: 2, len: 2, service: 1 })
        );
        let (mut t, s) = ok();
        t[0][1] = f64::NAN;
        assert!(matches!(
            Instance::new(t, s, vec![0], vec![1]),
            Err(InstanceError::Time { from: 0, to: 1, .. })
        ));
        let (t, _) = ok();
        assert_eq!(
            Instance::new(t, vec![0.0, -1.0], vec![0], vec![1]),
            Err(InstanceError::Service { node: 1, value: -1.0 })
        );
        let (t, s) = ok();
        assert_eq!(
            Instance::new(t, s, vec![0], vec![1, 5]),
            Err(InstanceError::Node { what: "task", index: 1, node: 5, nodes: 2 })
        );
        let (t, s) = ok();
        assert_eq!(Instance::new(t, s, vec![], vec![1]), Err(InstanceError::NoRobot { tasks: 1 }));
        let (t, s) = ok();
        let slow = Instance::new(t, s, vec![0], vec![1]).unwrap();
        assert_eq!(
            slow.clone().with_pace(vec![2.0]).map(|i| i.finish(0, &[1])),
            Ok(4.0),
            "1 s driven in 2, 2 s served"
        );
        assert_eq!(slow.clone().with_pace(vec![2.0, 1.0]), Err(InstanceError::Pace { robots: 1, paces: 2 }));
        assert_eq!(slow.with_pace(vec![0.0]), Err(InstanceError::Speed { robot: 0, value: 0.0 }));
        assert_eq!(
            InstanceError::NoRobot { tasks: 1 }.to_string(),
            "1 tasks but no robot: give at least one depot"
        );
    }
}

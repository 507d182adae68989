//! Information requests: shortest paths and path lengths to targets, and the nearest of
//! several candidates. One Dijkstra tree from the source answers them all.

use super::GeoPlanner;
use super::answers::{Answer, Nearest};
use super::cache::key;
use super::validation::invalid;
use crate::attitude::Target;
use crate::error::{Impossible, ImpossibleKind};
use crate::limits::{Checkpoint, Refusal, Unlimited};
use crate::shortest_path::Path;
use nalgebra::Point2;

impl GeoPlanner {
    /// The representative point of a target.
    pub fn target_point(&self, t: &Target) -> Result<Point2<f64>, Impossible> {
        match t {
            Target::Point(p) => {
                if p.x.is_finite() && p.y.is_finite() {
                    Ok(*p)
                } else {
                    Err(invalid("target point is not finite"))
                }
            }
            Target::Place(n) => {
                self.world.place(n).map(|p| p.point()).ok_or_else(|| invalid(format!("unknown place {n:?}")))
            }
        }
    }

    /// Shortest collision-free path for `robot` between two points.
    pub fn shortest_path(
        &self,
        robot: &str,
        from: &Point2<f64>,
        to: &Point2<f64>,
    ) -> Result<Path, Impossible> {
        self.shortest_path_in(&Unlimited, robot, from, to).map_err(Refusal::into_impossible)
    }

    /// Shortest collision-free path lengths from `from` to each target (`None`:
    /// unreachable or in collision). One Dijkstra answers all of them.
    pub fn distances(
        &self,
        robot: &str,
        from: &Point2<f64>,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, Impossible> {
        self.distances_in(&Unlimited, robot, from, targets).map_err(Refusal::into_impossible)
    }

    /// Shortest collision-free path length from `from` to `target`.
    pub fn distance(&self, robot: &str, from: &Point2<f64>, target: &Target) -> Result<f64, Impossible> {
        self.distance_in(&Unlimited, robot, from, target).map_err(Refusal::into_impossible)
    }

    /// The nearest reachable candidate (by shortest collision-free path length).
    pub fn nearest(
        &self,
        robot: &str,
        from: &Point2<f64>,
        candidates: &[Target],
    ) -> Result<Nearest, Impossible> {
        self.nearest_in(&Unlimited, robot, from, candidates).map_err(Refusal::into_impossible)
    }

    pub(crate) fn shortest_path_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &Point2<f64>,
        to: &Point2<f64>,
    ) -> Result<Path, Refusal<C::Stop>> {
        let k = key(&("path", robot, from, to));
        if let Some(Answer::Path(a)) = self.cached(&k) {
            return a.map_err(Refusal::No);
        }
        let res = (|| {
            let g = self.paths_for_in(robot, c)?;
            if let Some(m) = g.mesh() {
                return Ok(super::backend::mesh_path(m, from, to)?);
            }
            let t = self.tree_in(&g, from, c)?;
            if !g.is_free(to) {
                return Err(Impossible::new(
                    ImpossibleKind::RegionBlocked,
                    format!("goal ({}, {}) is inside an inflated obstacle or out of bounds", to.x, to.y),
                )
                .into());
            }
            let path = g
                .tree_path(&t, to)
                .ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no collision-free path"))?;
            Ok(path)
        })();
        self.remember(k, res, Answer::Path)
    }

    pub(crate) fn distances_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &Point2<f64>,
        targets: &[Target],
    ) -> Result<Vec<Option<f64>>, Refusal<C::Stop>> {
        let k = key(&("distances", robot, from, targets));
        if let Some(Answer::Distances(a)) = self.cached(&k) {
            return a.map_err(Refusal::No);
        }
        let res = (|| {
            let g = self.paths_for_in(robot, c)?;
            if let Some(m) = g.mesh() {
                // One search for all targets.
                if !m.is_free(from) {
                    return Err(Impossible::new(ImpossibleKind::StartBlocked, "start in collision").into());
                }
                let pts = targets.iter().map(|t| self.target_point(t)).collect::<Result<Vec<_>, _>>()?;
                return Ok(m.distances(from, &pts));
            }
            let t = self.tree_in(&g, from, c)?;
            targets
                .iter()
                .enumerate()
                .map(|(i, tg)| {
                    c.check(|| format!("measuring distances ({i} of {} targets done)", targets.len()))
                        .map_err(Refusal::Stopped)?;
                    Ok(g.tree_distance(&t, &self.target_point(tg)?))
                })
                .collect()
        })();
        self.remember(k, res, Answer::Distances)
    }

    pub(crate) fn distance_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &Point2<f64>,
        target: &Target,
    ) -> Result<f64, Refusal<C::Stop>> {
        let d = self.distances_in(c, robot, from, std::slice::from_ref(target))?.first().copied().flatten();
        Ok(d.ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "target unreachable"))?)
    }

    pub(crate) fn nearest_in<C: Checkpoint>(
        &self,
        c: &C,
        robot: &str,
        from: &Point2<f64>,
        candidates: &[Target],
    ) -> Result<Nearest, Refusal<C::Stop>> {
        let best = self
            .distances_in(c, robot, from, candidates)?
            .into_iter()
            .enumerate()
            .filter_map(|(index, d)| d.map(|distance| Nearest { index, distance }))
            .min_by(|a, b| a.distance.total_cmp(&b.distance));
        Ok(best.ok_or_else(|| Impossible::new(ImpossibleKind::Unreachable, "no candidate is reachable"))?)
    }
}

//! `--compare-holonomic`: the same mission planned with every robot turning on the spot,
//! and how much longer each step's path is for the mission's own vehicles (a Dubins UAV,
//! a Reeds-Shepp car): the price of a minimum turning radius.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use geo_planner::World;

use super::file::Mission;
use super::report::{PlanReport, StepReport};

/// The mission with every robot made holonomic (no turning radius, no reverse); the rest
/// of the map and the tasks unchanged.
pub fn holonomic(mission: &Mission) -> Result<Mission> {
    let mut spec = mission.world.spec().clone();
    for r in &mut spec.robots {
        r.vehicle = None;
        r.min_turn_radius = None;
        r.reverse = false;
    }
    let world = World::new(spec).context("the holonomic counterpart of the map")?;
    Ok(Mission {
        name: format!("{} (holonomic)", mission.name),
        problem: mission.problem.clone(),
        world,
        occupancy: mission.occupancy.clone(),
        backend: mission.backend,
        goals: mission.goals.clone(),
        budgets: mission.budgets,
    })
}

/// One step of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// 1-based position in the vehicle's plan.
    pub step: usize,
    /// `action arguments`.
    pub action: String,
    /// Metres driven by the holonomic robot for the same action (`None`: the holonomic
    /// plan does not have it, e.g. another robot took it).
    pub holonomic: Option<f64>,
    /// Metres driven by the mission's vehicle.
    pub vehicle: f64,
}

/// The vehicle's plan against the holonomic one.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Per step of the vehicle's plan.
    pub rows: Vec<Row>,
    /// Total metres, holonomic.
    pub holonomic: f64,
    /// Total metres, the mission's vehicles.
    pub vehicle: f64,
}

fn length(s: &StepReport) -> f64 {
    // `+ 0.0`: the empty sum of f64 is -0.0.
    s.approach.iter().chain(&s.behaviour).map(|m| m.length).sum::<f64>() + 0.0
}

fn label(s: &StepReport) -> String {
    format!("{} {}", s.action, s.args.join(" "))
}

/// Matches the steps of the two plans by action and arguments (the n-th `photo r1 A` of
/// one with the n-th of the other), since the plans may order them differently.
pub fn compare(vehicle: &PlanReport, holonomic: &PlanReport) -> Comparison {
    let mut used = vec![false; holonomic.steps.len()];
    let rows = vehicle
        .steps
        .iter()
        .map(|s| {
            let key = label(s);
            let twin = holonomic.steps.iter().enumerate().position(|(i, h)| !used[i] && label(h) == key);
            if let Some(i) = twin {
                used[i] = true;
            }
            Row {
                step: s.step,
                action: key,
                holonomic: twin.map(|i| length(&holonomic.steps[i])),
                vehicle: length(s),
            }
        })
        .collect();
    Comparison { rows, holonomic: holonomic.totals.length, vehicle: vehicle.totals.length }
}

/// `+12.3 %`, or `-` when the holonomic length is zero or unknown.
fn longer(holonomic: Option<f64>, vehicle: f64) -> String {
    match holonomic {
        Some(h) if h > 1e-9 => format!("{:+.1} %", (vehicle / h - 1.0) * 100.0),
        _ => "-".to_owned(),
    }
}

/// The comparison as a Markdown table with a total row.
pub fn table(c: &Comparison) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "| step | action | holonomic (m) | this vehicle (m) | longer |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    for r in &c.rows {
        let h = r.holonomic.map_or_else(|| "-".to_owned(), |h| format!("{h:.1}"));
        let _ = writeln!(
            out,
            "| {} | {} | {h} | {:.1} | {} |",
            r.step,
            r.action,
            r.vehicle,
            longer(r.holonomic, r.vehicle)
        );
    }
    let _ = writeln!(
        out,
        "| **total** | | {:.1} | {:.1} | {} |",
        c.holonomic,
        c.vehicle,
        longer(Some(c.holonomic), c.vehicle)
    );
    out
}

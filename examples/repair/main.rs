//! Online execution and plan repair, end to end.
//!
//! ```text
//! cargo run --release --example repair -- [--out DIR] [--scenarios N]
//! ```
//!
//! (1) The seed's mission runs and a rock appears on its way to B (`rock.toml`): the
//! monitor finds the broken step, the repair mends it, a before/after table is printed
//! and `DIR/repair.svg` shows the old trajectory, the rock and the new one. (2) A batch of
//! generated disruptions (obstacles, closed zones, delays, failures, new tasks) over the
//! mission examples and generated multi-robot missions: each repaired plan is re-checked
//! by replaying it from the state it starts in, and repair is timed against replanning
//! the rest from scratch on the same state. The last line sums the batch up.

use htn_support::mission::domain;
use htn_support::mission::file;
use htn_support::repair as generate;

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;
use htn::SearchConfig;
use htn::execute::{Executor, Mission, Scenario, Strategy};
use htn::geometric::Trajectory;

/// Command line of the repair example.
#[derive(Parser, Debug)]
struct Args {
    /// Where to write repair.svg.
    #[arg(long, value_name = "DIR", default_value = "target/repair")]
    out: PathBuf,
    /// How many generated scenarios in the batch.
    #[arg(long, value_name = "N", default_value_t = 120)]
    scenarios: u64,
}

fn config() -> SearchConfig {
    SearchConfig::first_plan()
}

fn main() -> Result<()> {
    let args = Args::parse();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    seed_mission(&dir, &args)?;
    batch(&dir, args.scenarios)
}

fn paths(steps: &[htn::Step<Trajectory>]) -> Vec<Vec<[f64; 2]>> {
    steps
        .iter()
        .flat_map(|s| s.approach.iter().chain(&s.behaviour))
        .map(|m| m.path.points.iter().map(|p| [p.x, p.y]).collect())
        .collect()
}

fn seed_mission(dir: &std::path::Path, args: &Args) -> Result<()> {
    let loaded = file::load(&dir.join("mission/seed.toml"))?;
    let scenario_path = dir.join("repair/rock.toml");
    let text = std::fs::read_to_string(&scenario_path)?;
    let scenario = Scenario::parse(&text, &scenario_path.display().to_string())?;
    let mission =
        Mission { domain: &domain::DOMAIN, problem: loaded.problem, world: loaded.world, config: config() };
    let ex = Executor::new(&mission)?;
    let before = ex.plan.clone();
    let run = ex.run(&scenario)?;
    println!("(1) the seed's mission, {}", scenario.name);
    let objects = &mission.problem.objects;
    println!("{:<4} {:<28} {:>9} | {:<28} {:>9}", "#", "planned", "length m", "executed", "length m");
    for i in 0..before.steps.len().max(run.plan.steps.len()) {
        let cell = |p: &htn::Plan<Trajectory>| {
            p.steps.get(i).map_or((String::new(), String::new()), |s| {
                (s.display(objects).to_string(), format!("{:.1}", s.length()))
            })
        };
        let (a, la) = cell(&before);
        let (b, lb) = cell(&run.plan);
        println!("{i:<4} {a:<28} {la:>9} | {b:<28} {lb:>9}");
    }
    for r in &run.repairs {
        for f in &r.findings {
            println!("  monitor: step {} {}: {}", f.step, f.action, f.what);
        }
        println!(
            "  repair: {:?}: {} ({:.2} ms, stability {:.0}%)",
            r.strategy,
            r.explanation,
            r.elapsed.as_secs_f64() * 1e3,
            r.stability * 100.0
        );
        for a in &r.advice {
            println!("  advice: {a}");
        }
    }
    println!(
        "  goals reached: {}, valid: {}, time {:.1} s",
        run.goals_reached,
        run.repairs.iter().all(|r| r.valid.is_ok()),
        run.clock
    );
    // The picture: the map, the new rock, the old trajectory (dashed) and the new one.
    let world = &mission.world;
    let b = world.bounds();
    let scale = 9.0;
    let (w, h) = ((b.max.x - b.min.x) * scale, (b.max.y - b.min.y) * scale);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#fafaf5\"/>\n"
    );
    let pt = |p: [f64; 2]| format!("{:.1},{:.1}", (p[0] - b.min.x) * scale, h - (p[1] - b.min.y) * scale);
    let poly = |vs: Vec<[f64; 2]>, style: &str| {
        let pts: Vec<String> = vs.into_iter().map(pt).collect();
        format!("<polygon points=\"{}\" style=\"{style}\"/>\n", pts.join(" "))
    };
    for o in world.obstacles() {
        svg += &poly(o.vertices.iter().map(|p| [p.x, p.y]).collect(), "fill:#888");
    }
    for e in &scenario.events {
        if let htn::execute::Event::Obstacle { vertices, .. } | htn::execute::Event::Forbid { vertices, .. } =
            e
        {
            svg += &poly(vertices.clone(), "fill:#c0392b");
        }
    }
    for p in world.places() {
        let q = p.point();
        let _ = writeln!(
            svg,
            "<circle cx=\"{}\" cy=\"{}\" r=\"5\" fill=\"#2c3e50\"/><text x=\"{}\" y=\"{}\" font-size=\"16\">{}</text>",
            (q.x - b.min.x) * scale,
            h - (q.y - b.min.y) * scale,
            (q.x - b.min.x) * scale + 7.0,
            h - (q.y - b.min.y) * scale - 7.0,
            p.name
        );
    }
    for (steps, style) in [
        (&before.steps, "stroke:#999;stroke-width:3;stroke-dasharray:8 5"),
        (&run.plan.steps, "stroke:#2980b9;stroke-width:3"),
    ] {
        for line in paths(steps) {
            let pts: Vec<String> = line.into_iter().map(pt).collect();
            let _ = writeln!(svg, "<polyline points=\"{}\" style=\"fill:none;{style}\"/>", pts.join(" "));
        }
    }
    svg += "<text x=\"10\" y=\"24\" font-size=\"18\">dashed: planned; blue: executed after repair; red: the new rock</text>\n</svg>\n";
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let out = args.out.join("repair.svg");
    std::fs::write(&out, svg).with_context(|| format!("writing {}", out.display()))?;
    println!("  wrote {}", out.display());
    Ok(())
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn batch(dir: &std::path::Path, n: u64) -> Result<()> {
    let mut missions = Vec::new();
    for name in ["seed", "search_and_rescue"] {
        let m = file::load(&dir.join(format!("mission/{name}.toml")))?;
        missions.push(m);
    }
    for seed in 0..6 {
        missions.push(
            file::parse(&generate::mission(seed)).with_context(|| format!("generated mission {seed}"))?,
        );
    }
    println!("\n(2) {n} generated disruptions over {} missions", missions.len());
    println!(
        "{:<44} {:<22} {:>9} {:>9} {:>7} {:>7} {:>6}",
        "scenario", "repair", "repair ms", "replan ms", "stab %", "replan%", "valid"
    );
    let (mut repair_ms, mut replan_ms, mut stab, mut replan_stab) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut valid, mut total, mut replan_failed) = (0, 0, 0);
    for seed in 0..n {
        let m = &missions[(seed as usize) % missions.len()];
        let mission = Mission {
            domain: &domain::DOMAIN,
            problem: m.problem.clone(),
            world: m.world.clone(),
            config: config(),
        };
        let Ok(mut ex) = Executor::new(&mission) else { continue };
        let scenario = generate::scenario(seed, &ex.plan, &mission.problem, &mission.world);
        ex.compare = true;
        total += 1;
        let run = ex.run(&scenario)?;
        let ok = run.stopped.is_none() && run.goals_reached && run.repairs.iter().all(|r| r.valid.is_ok());
        valid += usize::from(ok);
        let mut label = String::from("-");
        let (mut rms, mut pms, mut s, mut ps) = (0.0, 0.0, 1.0, 1.0);
        for r in &run.repairs {
            rms += r.elapsed.as_secs_f64() * 1e3;
            s = r.stability;
            label = match &r.strategy {
                Strategy::Subtree(t) => format!("subtree {t}"),
                other => format!("{other:?}").to_lowercase(),
            };
            if let Some(p) = &r.replan {
                pms += p.elapsed.as_secs_f64() * 1e3;
                ps = p.stability.unwrap_or(0.0);
            }
        }
        // Compared only where replanning from scratch found a plan too: a refusal's time
        // is not a replanning time (the counts say how many).
        let replanned = run.repairs.iter().all(|r| r.replan.as_ref().is_some_and(|p| p.stability.is_some()));
        replan_failed += usize::from(!run.repairs.is_empty() && !replanned);
        if !run.repairs.is_empty() && replanned {
            repair_ms.push(rms);
            replan_ms.push(pms);
            stab.push(s * 100.0);
            replan_stab.push(ps * 100.0);
        }
        let name: String = format!("{} {}", m.name, scenario.name).chars().take(44).collect();
        let label: String = label.chars().take(22).collect();
        println!(
            "{name:<44} {label:<22} {rms:>9.2} {pms:>9.2} {:>7.0} {:>7.0} {:>6}",
            s * 100.0,
            ps * 100.0,
            if ok { "yes" } else { "NO" }
        );
        if !ok {
            for r in &run.repairs {
                println!("    {}: {:?}", r.explanation, r.valid);
            }
            if let Some(st) = &run.stopped {
                println!("    stopped: {}", st.reason);
            }
        }
    }
    let (r, p) = (median(&mut repair_ms), median(&mut replan_ms));
    let speed_up = if r > 0.0 { p / r } else { 0.0 };
    println!(
        "timed on {} scenarios; replanning from scratch found no plan in {replan_failed} (left out)",
        repair_ms.len()
    );
    println!(
        "median stability: repair {:.0}%, replanning {:.0}%",
        median(&mut stab),
        median(&mut replan_stab.clone())
    );
    println!(
        "repair: {total} scenarios, valid {valid}/{total}, median repair {r:.2} ms, median replan {p:.2} ms, speed-up {speed_up:.1}, stability {:.0}%",
        median(&mut stab)
    );
    Ok(())
}

//! Time pictures of a plan: the Gantt chart (one row per robot, steps coloured by
//! action) and time ticks along the trajectories of the map.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use htn::geometric::meet::Tracks;
use nalgebra::Point2;

use super::file::Mission;
use super::report::{PlanReport, Planned};

const COLOURS: [&str; 8] =
    ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#b07aa1", "#76b7b2", "#edc948", "#9c755f"];

/// A round tick interval giving about `count` ticks over `span` seconds.
pub fn tick_interval(span: f64, count: f64) -> f64 {
    let raw = (span / count.max(1.0)).max(1e-3);
    let unit = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * unit).find(|&t| t >= raw).unwrap_or(10.0 * unit)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The objects (other than robots) that steps of two robots or more use: what may make
/// one robot's step wait for another's.
pub fn shared_objects(report: &PlanReport) -> BTreeSet<String> {
    let mut users: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    let robots: BTreeSet<&str> = report.steps.iter().filter_map(|s| s.robot.as_deref()).collect();
    for s in &report.steps {
        let Some(robot) = s.robot.as_deref() else { continue };
        for a in s.args.iter().filter(|a| !robots.contains(a.as_str())) {
            users.entry(a).or_default().insert(robot);
        }
    }
    users.into_iter().filter(|(_, r)| r.len() > 1).map(|(o, _)| o.to_owned()).collect()
}

/// The plan as a Gantt chart: one row per robot (`robots`, in order; steps without a
/// robot on a last row), each step a bar from its start to its end coloured by action,
/// a step using a shared object outlined in dashes with the object named, a wait as a
/// hatched bar before the step it holds back, and the makespan.
pub fn gantt(report: &PlanReport, robots: &[String]) -> String {
    let mut rows: Vec<String> = robots.to_vec();
    if report.steps.iter().any(|s| s.robot.as_ref().is_none_or(|r| !rows.contains(r))) {
        rows.push("(no robot)".to_owned());
    }
    let row_of = |robot: &Option<String>| {
        robot.as_ref().and_then(|r| rows.iter().position(|x| x == r)).unwrap_or(rows.len() - 1)
    };
    let mut actions: Vec<&str> = Vec::new();
    for s in &report.steps {
        if !actions.contains(&s.action.as_str()) {
            actions.push(&s.action);
        }
    }
    let shared = shared_objects(report);
    let makespan = report.totals.makespan.max(1e-9);
    let (left, right, top, row_h) = (110.0, 30.0, 40.0, 34.0);
    let width = 900.0;
    let scale = (width - left - right) / makespan;
    let x = |t: f64| left + t * scale;
    let legend_y = top + rows.len() as f64 * row_h + 34.0;
    let height = legend_y + 50.0;
    let mut o = String::new();
    let _ = writeln!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="12">"##
    );
    o.push_str(
        r##"<defs><pattern id="wait" width="6" height="6" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="6" height="6" fill="#eee"/><line x1="0" y1="0" x2="0" y2="6" stroke="#999" stroke-width="2"/></pattern></defs>
<rect width="100%" height="100%" fill="white"/>
"##,
    );
    let _ = writeln!(
        o,
        r##"<text x="{left}" y="18" font-weight="bold">{} — makespan {:.1} s (durations one after the other: {:.1} s)</text>"##,
        escape(&report.mission),
        report.totals.makespan,
        report.steps.iter().map(|s| s.time.end - s.time.start).sum::<f64>()
    );
    // Time axis.
    let tick = tick_interval(makespan, 10.0);
    let bottom = top + rows.len() as f64 * row_h;
    let _ = writeln!(o, r##"<g id="axis" stroke="#ddd" fill="#555" font-size="10">"##);
    for k in 0..=((makespan / tick).floor() as usize) {
        let t = k as f64 * tick;
        let _ = writeln!(
            o,
            r##"<line x1="{0:.1}" y1="{top:.1}" x2="{0:.1}" y2="{bottom:.1}"/><text x="{0:.1}" y="{1:.1}" stroke="none" text-anchor="middle">{2} s</text>"##,
            x(t),
            bottom + 14.0,
            t
        );
    }
    o.push_str("</g>\n");
    for (i, r) in rows.iter().enumerate() {
        let y = top + i as f64 * row_h;
        let _ = writeln!(
            o,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            left - 8.0,
            y + row_h / 2.0 + 4.0,
            escape(r)
        );
    }
    // Waits, under the steps they hold back.
    let _ = writeln!(o, r##"<g id="waits">"##);
    for w in &report.waits {
        let Some(s) = report.steps.iter().find(|s| s.step == w.step) else { continue };
        let y = top + row_of(&s.robot) as f64 * row_h + 6.0;
        let _ = writeln!(
            o,
            r##"<rect x="{:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="url(#wait)" stroke="#999"><title>{} waits {:.1} s for {}</title></rect>"##,
            x(s.time.start - w.seconds),
            (w.seconds * scale).max(1.0),
            row_h - 12.0,
            escape(&w.robot),
            w.seconds,
            escape(&w.other)
        );
    }
    o.push_str("</g>\n");
    let _ = writeln!(o, r##"<g id="steps">"##);
    for s in &report.steps {
        let y = top + row_of(&s.robot) as f64 * row_h + 6.0;
        let colour = COLOURS[actions.iter().position(|a| *a == s.action).unwrap_or(0) % COLOURS.len()];
        let uses: Vec<&str> = s.args.iter().filter(|a| shared.contains(*a)).map(String::as_str).collect();
        let outline = if uses.is_empty() {
            r##"stroke="white""##
        } else {
            r##"stroke="black" stroke-width="2" stroke-dasharray="4 2""##
        };
        let w = ((s.time.end - s.time.start) * scale).max(2.0);
        let _ = writeln!(
            o,
            r##"<rect x="{:.1}" y="{y:.1}" width="{w:.1}" height="{:.1}" fill="{colour}" {outline}><title>{} {} {} ({:.1}–{:.1} s)</title></rect>"##,
            x(s.time.start),
            row_h - 12.0,
            s.step,
            escape(&s.action),
            escape(&s.args.join(" ")),
            s.time.start,
            s.time.end
        );
        // The step's number, and the shared objects it uses, when the bar has room.
        let mut label = s.step.to_string();
        if !uses.is_empty() {
            let _ = write!(label, " ⇄ {}", uses.join(", "));
        }
        if w >= 7.0 * label.chars().count() as f64 {
            let _ = writeln!(
                o,
                r##"<text x="{:.1}" y="{:.1}" fill="white">{}</text>"##,
                x(s.time.start) + 3.0,
                y + row_h / 2.0 - 2.0,
                escape(&label)
            );
        }
    }
    o.push_str("</g>\n");
    let _ = writeln!(
        o,
        r##"<line id="makespan" x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{bottom:.1}" stroke="black" stroke-width="1.5"/>"##,
        x(makespan),
        top - 6.0
    );
    // Legend: the actions' colours, the shared objects, the waits.
    let _ = writeln!(o, r##"<g id="legend">"##);
    let mut lx = left;
    for (i, a) in actions.iter().enumerate() {
        let _ = writeln!(
            o,
            r##"<rect x="{lx:.1}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"##,
            legend_y - 10.0,
            COLOURS[i % COLOURS.len()],
            lx + 16.0,
            legend_y,
            escape(a)
        );
        lx += 28.0 + 7.0 * a.chars().count() as f64;
    }
    let note = if shared.is_empty() {
        "no object used by two robots".to_owned()
    } else {
        format!(
            "dashed: uses an object another robot uses too ({})",
            shared.into_iter().collect::<Vec<_>>().join(", ")
        )
    };
    let waits = if report.waits.is_empty() {
        "no waits".to_owned()
    } else {
        "hatched: a robot waits for another to pass".to_owned()
    };
    let _ =
        writeln!(o, r##"<text x="{left}" y="{:.1}">{} · {}</text>"##, legend_y + 20.0, escape(&note), waits);
    o.push_str("</g>\n</svg>\n");
    o
}

/// Time ticks along the trajectories of the map `svg` (drawn by
/// [`geo_planner::to_svg`] for `mission`'s world at `width` pixels): every robot's
/// position every few seconds, marked and labelled with the time, where it moved since
/// the previous tick.
pub fn with_time_ticks(svg: &str, mission: &Mission, planned: &Planned, width: f64) -> String {
    let disks = planned.geo.disks();
    let tracks = Tracks::new(&planned.plan.steps, &disks);
    let makespan = planned.plan.makespan();
    let tick = tick_interval(makespan, 12.0);
    // The frame of `to_svg`: a 20 px margin, the world's width across the picture, y up.
    let b = mission.world.bounds();
    let margin = 20.0;
    let s = (width.max(50.0) - 2.0 * margin) / b.extent().x;
    let px = |p: Point2<f64>| (margin + (p.x - b.min.x) * s, margin + (b.max.y - p.y) * s);
    let mut g = format!("<g id=\"time-ticks\" font-size=\"9\" fill=\"#222\"><title>every {tick} s</title>\n");
    for d in 0..disks.len() {
        let colour = COLOURS[d % COLOURS.len()];
        let mut last = tracks.position(d, 0.0);
        for k in 1..=((makespan / tick).floor() as usize) {
            let t = k as f64 * tick;
            let p = tracks.position(d, t);
            // Only where it moved: a robot standing still would pile its ticks up.
            if (p - last).norm() < 0.5 {
                continue;
            }
            last = p;
            let (x, y) = px(p);
            let _ = writeln!(
                g,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="2.5" fill="{colour}" stroke="white" stroke-width="0.8"/><text x="{:.1}" y="{:.1}">{t}s</text>"##,
                x + 3.5,
                y - 3.0
            );
        }
    }
    g.push_str("</g>\n");
    match svg.rfind("</svg>") {
        Some(end) => format!("{}{g}{}", &svg[..end], &svg[end..]),
        None => svg.to_owned(),
    }
}

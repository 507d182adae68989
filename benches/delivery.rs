//! The delivery domain written by hand (`support/src/delivery/hand.rs`) against the
//! same domain written with the macros (`support/src/delivery/macros.rs`), in the same
//! run, on the same problems.
//!
//! `cargo bench -p htn --bench delivery` first prints a head-to-head table (median of
//! interleaved runs, ratio macro / hand: below 1.0 means the macro version is faster),
//! then the divan benchmarks:
//!
//! - `plan`: a whole search on a prepared problem (ordered deliveries, the express
//!   robot refused at every other destination, so the search backtracks through the
//!   decompositions);
//! - `bindings`: precondition matching alone, the `carry` decomposition of `deliver`
//!   (a scan of `package_at` by package, then of every `free` robot) on a large state.

use std::hint::black_box;
use std::time::{Duration, Instant};

use htn::prelude::*;
use htn::{Problem, TaskBody};

use htn_support::delivery::hand;
use htn_support::delivery::jumps as support;
use htn_support::delivery::macros;

use support::Jumps;

/// `packages` deliveries for `robots` robots over `places` places, built by names so
/// that both domains get the same problem.
fn problem(domain: &'static Domain, packages: usize, robots: usize) -> (Problem, Vec<(Sym, Sym)>, Jumps) {
    let places = 2 * packages + 1;
    let mut b = ProblemBuilder::new(domain.schema).unwrap();
    for r in 0..robots {
        b.object_named(&format!("r{r}"), "robot").unwrap();
    }
    for l in 0..places {
        b.object_named(&format!("l{l}"), "place").unwrap();
    }
    for p in 0..packages {
        b.object_named(&format!("p{p}"), "package").unwrap();
    }
    for r in 0..robots {
        b.fact_named("free", &[&format!("r{r}")]).unwrap();
    }
    b.fact_named("express", &["r0"]).unwrap();
    for p in 0..packages {
        b.fact_named("package_at", &[&format!("p{p}"), &format!("l{}", 1 + p)]).unwrap();
        b.task_named(domain, "deliver", &[&format!("p{p}"), &format!("l{}", 1 + packages + p)]).unwrap();
    }
    let problem = b.build();
    let o = &problem.objects;
    let depot = o.get("l0").unwrap();
    let geometry = (0..robots).map(|r| (o.get(&format!("r{r}")).unwrap(), depot)).collect();
    // The express robot cannot reach every other destination: backtracking.
    let refused = (0..packages)
        .step_by(2)
        .map(|p| (o.get("r0").unwrap(), o.get(&format!("l{}", 1 + packages + p)).unwrap()))
        .collect();
    (problem, geometry, Jumps { refused, ..Jumps::default() })
}

type Setup = (Problem, Vec<(Sym, Sym)>, Jumps);

/// One search on a prepared problem (the problem is built outside the timing).
fn plan_once((problem, geometry, jumps): &Setup) -> usize {
    let jumps = Jumps { refused: jumps.refused.clone(), ..Jumps::default() };
    let solution = Planner::new(jumps).plan(problem, geometry.clone()).expect("a plan");
    solution.plan.len()
}

/// The bindings function of `deliver`'s `carry` decomposition, and a state for it.
fn carry_setup(domain: &'static Domain) -> (htn::BindingsFn, usize, Problem, [Sym; 2]) {
    let (problem, _, _) = problem(domain, 64, 64);
    let deliver = domain.task("deliver").unwrap();
    let TaskBody::Method(m) = &deliver.body else { unreachable!() };
    let d = m.decompositions.iter().find(|d| d.label == "carry").unwrap();
    let o = &problem.objects;
    let args = [o.get("p7").unwrap(), o.get("l100").unwrap()];
    (d.bindings, d.variables, problem, args)
}

fn match_once(
    f: htn::BindingsFn,
    variables: usize,
    state: &State,
    args: &[Sym],
    out: &mut Bindings,
) -> usize {
    out.reset(variables);
    f(args, state, out);
    out.len()
}

#[divan::bench(args = [8, 32, 128])]
fn plan_hand(bencher: divan::Bencher, n: usize) {
    let setup = problem(&hand::DOMAIN, n, 4);
    bencher.bench_local(|| plan_once(black_box(&setup)));
}

#[divan::bench(args = [8, 32, 128])]
fn plan_macros(bencher: divan::Bencher, n: usize) {
    let setup = problem(&macros::DOMAIN, n, 4);
    bencher.bench_local(|| plan_once(black_box(&setup)));
}

#[divan::bench]
fn bindings_hand(bencher: divan::Bencher) {
    let (f, v, problem, args) = carry_setup(&hand::DOMAIN);
    let mut out = Bindings::new(v);
    bencher.bench_local(|| match_once(f, v, black_box(&problem.state), black_box(&args), &mut out));
}

#[divan::bench]
fn bindings_macros(bencher: divan::Bencher) {
    let (f, v, problem, args) = carry_setup(&macros::DOMAIN);
    let mut out = Bindings::new(v);
    bencher.bench_local(|| match_once(f, v, black_box(&problem.state), black_box(&args), &mut out));
}

/// Median time of `f` over `rounds` rounds of `reps` calls.
fn median(rounds: &mut [Duration]) -> Duration {
    rounds.sort();
    rounds[rounds.len() / 2]
}

/// Interleaved rounds of the two versions, so that both see the same machine state.
fn head_to_head(what: &str, reps: u32, mut hand: impl FnMut() -> usize, mut macros: impl FnMut() -> usize) {
    let (mut h, mut m) = (Vec::new(), Vec::new());
    assert_eq!(hand(), macros(), "{what}: both versions must do the same work");
    for _ in 0..31 {
        let t = Instant::now();
        for _ in 0..reps {
            black_box(hand());
        }
        h.push(t.elapsed() / reps);
        let t = Instant::now();
        for _ in 0..reps {
            black_box(macros());
        }
        m.push(t.elapsed() / reps);
    }
    let (h, m) = (median(&mut h), median(&mut m));
    println!(
        "{what:<34} hand {:>12?}  macros {:>12?}  ratio macros/hand {:.3}",
        h,
        m,
        m.as_secs_f64() / h.as_secs_f64()
    );
}

fn main() {
    println!("delivery: macro-generated vs hand-written domain (median of 31 interleaved rounds)");
    for n in [8, 32, 128] {
        let reps = if n >= 128 { 5 } else { 40 };
        let (h, m) = (problem(&hand::DOMAIN, n, 4), problem(&macros::DOMAIN, n, 4));
        head_to_head(&format!("plan, {n} packages, 4 robots"), reps, || plan_once(&h), || plan_once(&m));
    }
    let (hf, hv, hp, ha) = carry_setup(&hand::DOMAIN);
    let (mf, mv, mp, ma) = carry_setup(&macros::DOMAIN);
    let (mut hout, mut mout) = (Bindings::new(hv), Bindings::new(mv));
    head_to_head(
        "bindings of `carry`, 64 robots",
        2000,
        || match_once(hf, hv, &hp.state, &ha, &mut hout),
        || match_once(mf, mv, &mp.state, &ma, &mut mout),
    );
    println!();
    divan::main();
}

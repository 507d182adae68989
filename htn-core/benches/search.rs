//! Search throughput and memory on a domain that backtracks a lot: n-queens as an HTN.
//!
//! `cargo bench -p htn-core --bench search` prints, per board size: nodes, backtracks,
//! nodes per second, bytes allocated per node, peak live heap, and for comparison the
//! bytes one copy of the state costs (what copying the state per node would allocate).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

use htn_core::prelude::*;

struct Counting;
static ALLOCATED: AtomicUsize = AtomicUsize::new(0);
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATED.fetch_add(layout.size(), Relaxed);
        let live = LIVE.fetch_add(layout.size(), Relaxed) + layout.size();
        PEAK.fetch_max(live, Relaxed);
        // SAFETY: same layout contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Relaxed);
        // SAFETY: `ptr` was allocated by `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const ROW: ObjectType = ObjectType(0);
const COL: ObjectType = ObjectType(1);
const DIAG: ObjectType = ObjectType(2);
const CELL: PredId = PredId(0);
const FREE_COL: PredId = PredId(1);
const FREE_DIAG: PredId = PredId(2);
const QUEEN: PredId = PredId(3);

static SCHEMA: Schema = Schema {
    constants: &[],
    name: "queens",
    types: &[
        TypeDecl { name: "row", parent: None, concept: None },
        TypeDecl { name: "col", parent: None, concept: None },
        TypeDecl { name: "diag", parent: None, concept: None },
    ],
    predicates: &[
        PredicateDecl { name: "cell", params: &[ROW, COL, DIAG, DIAG] },
        PredicateDecl { name: "free_col", params: &[COL] },
        PredicateDecl { name: "free_diag", params: &[DIAG] },
        PredicateDecl { name: "queen", params: &[ROW, COL] },
    ],
};

fn free_cells(row: Sym, state: &State, out: &mut Bindings) {
    for cell in state.with_arg(CELL, 0, row) {
        let (c, d1, d2) = (cell.arg(1), cell.arg(2), cell.arg(3));
        if state.holds(FREE_COL, &[c]) && state.holds(FREE_DIAG, &[d1]) && state.holds(FREE_DIAG, &[d2]) {
            out.push(&[row, c, d1, d2]);
        }
    }
}

struct Place;
impl Operator for Place {
    const NAME: &'static str = "place";
    const PARAMS: &'static [ObjectType] = &[ROW, COL, DIAG, DIAG];
    const VARIABLES: usize = 4;
    fn bindings(args: &[Sym], state: &State, out: &mut Bindings) {
        if state.holds(FREE_COL, &[args[1]])
            && state.holds(FREE_DIAG, &[args[2]])
            && state.holds(FREE_DIAG, &[args[3]])
        {
            out.push(args);
        }
    }
    fn effects(b: &[Sym], fx: &mut Effects) {
        fx.delete(FREE_COL, &[b[1]]);
        fx.delete(FREE_DIAG, &[b[2]]);
        fx.delete(FREE_DIAG, &[b[3]]);
        fx.add(QUEEN, &[b[0], b[1]]);
    }
}
static PLACE: TaskDef = TaskDef::operator::<Place>();

struct Row;
impl Method for Row {
    const NAME: &'static str = "row";
    const PARAMS: &'static [ObjectType] = &[ROW];
    const DECOMPOSITIONS: &'static [DecompositionDef] = &[DecompositionDef {
        label: "some_free_cell",
        variables: 4,
        bindings: |args, state, out| free_cells(args[0], state, out),
        subtasks: |b, net| {
            net.task(&PLACE, b);
        },
        order_by: None,
        literals: &[],
        diagnose: None,
    }];
}
static ROW_TASK: TaskDef = TaskDef::method::<Row>();

fn queens(n: usize) -> htn_core::Problem {
    let mut b = ProblemBuilder::new(&SCHEMA).expect("schema");
    let rows: Vec<Sym> = (0..n).map(|i| b.object(&format!("r{i}"), ROW).expect("row")).collect();
    let cols: Vec<Sym> = (0..n).map(|i| b.object(&format!("c{i}"), COL).expect("col")).collect();
    let up: Vec<Sym> = (0..2 * n - 1).map(|i| b.object(&format!("u{i}"), DIAG).expect("diag")).collect();
    let down: Vec<Sym> = (0..2 * n - 1).map(|i| b.object(&format!("d{i}"), DIAG).expect("diag")).collect();
    for r in 0..n {
        for c in 0..n {
            b.fact(CELL, &[rows[r], cols[c], up[r + c], down[r + n - 1 - c]]).expect("cell");
        }
    }
    for &c in &cols {
        b.fact(FREE_COL, &[c]).expect("col");
    }
    for &d in up.iter().chain(&down) {
        b.fact(FREE_DIAG, &[d]).expect("diag");
    }
    for &r in &rows {
        b.task(&ROW_TASK, &[r]).expect("task");
    }
    b.build()
}

fn main() {
    println!("n-queens as an HTN (first solution), trail-based backtracking\n");
    println!(
        "| n | nodes | backtracks | time (ms) | nodes/s | bytes alloc./node | peak live heap (KiB) | one state copy (bytes) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for n in [8, 10, 12, 14, 16, 18, 20] {
        let problem = queens(n);
        let before_copy = ALLOCATED.load(Relaxed);
        let copy = problem.state.clone();
        let copy_bytes = ALLOCATED.load(Relaxed) - before_copy;
        drop(copy);
        let base_live = LIVE.load(Relaxed);
        PEAK.store(base_live, Relaxed);
        let before = ALLOCATED.load(Relaxed);
        let started = Instant::now();
        let solution = Planner::new(NoGeometry).plan(&problem, ()).expect("n-queens has a solution");
        let secs = started.elapsed().as_secs_f64();
        let allocated = ALLOCATED.load(Relaxed) - before;
        let peak = PEAK.load(Relaxed) - base_live;
        let s = &solution.stats;
        assert_eq!(solution.plan.len(), n);
        println!(
            "| {n} | {} | {} | {:.1} | {:.2e} | {:.0} | {:.0} | {copy_bytes} |",
            s.nodes,
            s.backtracks,
            secs * 1e3,
            s.nodes as f64 / secs,
            allocated as f64 / s.nodes as f64,
            peak as f64 / 1024.0,
        );
    }
}

//! The domain language of `htn`: `domain!`, `operator!` and `method!`, checked and
//! compiled at build time into plain Rust over `htn-core`.
//!
//! Use it through the `htn` facade (`htn::domain!`, `htn::operator!`, `htn::method!`);
//! generated code refers to the runtime as `::htn::__private`, so a domain crate depends
//! on `htn` only. The full reference, with every construct and a complete domain, is
//! `docs/dsl.md`.
//!
//! # The language in one example: the seed's sweep operator
//!
//! The design card's `!Balayer` (sweep zone `?o` with a calibrated side-looking sensor:
//! 10 to 20 m from the zone, the zone abeam, at full speed; then 10 s straight at
//! constant heading and speed), and a method that sweeps every zone nearest first:
//!
//! ```
//! htn::domain! {
//!     name: "survey",
//!     types: { Rover: robot, Zone: zone, Sensor },
//!     predicates: {
//!         has(Rover, Sensor),
//!         side_sensor(Sensor),
//!         calibrated(Sensor),
//!         synthetic_image(Rover, Zone),
//!         to_survey(Zone),
//!     },
//!     tasks: [sweep, survey_all],
//! }
//!
//! htn::operator! {
//!     /// (!Balayer ?r ?o)
//!     #[name = "!balayer"]
//!     pub sweep(r: Rover, o: Zone) {
//!         pre: [has(r, c), side_sensor(c), calibrated(c)],
//!         attitude: [
//!             distance(r.pos, o.pos) in 10.0..=20.0,
//!             angle(r.pos, o.pos, r.heading) == 90 deg,
//!             r.speed == r.max_speed,
//!         ],
//!         behaviour: [duration(10.0 s), constant(r.heading), constant(r.speed)],
//!         add: [synthetic_image(r, o)],
//!     }
//! }
//!
//! htn::method! {
//!     /// Sweeps every zone still to survey, nearest first.
//!     pub survey_all(r: Rover) {
//!         next: {
//!             pre: [to_survey(z), !synthetic_image(r, z)],
//!             order_by: distance(r.pos, z.pos),
//!             tasks: [sweep(r, z), survey_all(r)],
//!         },
//!         done: { tasks: [] },
//!     }
//! }
//!
//! # fn main() -> Result<(), htn::ProblemError> {
//! use htn::prelude::*;
//!
//! // Problems are built with the same typed items: `has(c, r)` would not compile.
//! let mut problem = ProblemBuilder::new(&SCHEMA)?;
//! let r = problem.add_object::<Rover>("r1")?;
//! let c = problem.add_object::<Sensor>("c1")?;
//! let z1 = problem.add_object::<Zone>("z1")?;
//! let z2 = problem.add_object::<Zone>("z2")?;
//! problem.add_fact(has(r, c))?;
//! problem.add_fact(side_sensor(c))?;
//! problem.add_fact(calibrated(c))?;
//! problem.add_fact(to_survey(z1))?;
//! problem.add_fact(to_survey(z2))?;
//! problem.add_task(survey_all(r))?;
//! let problem = problem.build();
//!
//! // `NoGeometry` grants every request; a real path planner answers them.
//! let solution = Planner::new(NoGeometry).plan(&problem, ()).expect("a plan");
//! assert_eq!(solution.plan.display(&problem.objects).to_string(), "(!balayer r1 z1)\n(!balayer r1 z2)\n");
//! assert_eq!(solution.stats.attitude_requests, 2);
//! assert_eq!(solution.stats.behaviour_requests, 2);
//! # Ok(())
//! # }
//! ```
//!
//! # What the compiler checks
//!
//! Each object type, predicate, operator and method is an ordinary Rust item (a newtype
//! over `Sym`, or a tuple struct), and the generated code writes every user token once,
//! at its own span. So rustc itself reports unknown names, wrong arities and swapped
//! argument types, across modules and imports. The macros check the rest, and report
//! every error of a definition in one pass: variables used before anything binds them,
//! unknown properties (`r.poss`), properties a concept lacks (`o.heading` of a zone:
//! a trait error naming the type), constraints of the wrong kind (`distance` of a number,
//! an angle without a unit, an empty range `20.0..=10.0`), constraints in the wrong
//! section, and duplicate parameters or decomposition labels. A definition with errors
//! still emits its typed struct, so the code using it compiles and one mistake gives one
//! error.
//!
//! # How it is built
//!
//! Parse (`ast/`: items, lists with error recovery, preconditions, compound conditions
//! (`formulas`), effect blocks, constraints, values, the author's text) -> check
//! (`check/`: scope, preconditions, compound conditions, effects, arity, constraints,
//! agent; errors accumulate in `ctxt::Errors`; `units`) -> expand (`expand/`: operator,
//! method, domain, types, body, formulas, effects, constraint, diagnosis, variables;
//! `fallback` items on error).
//! Data flows one way: each stage reads the previous stage's output only.
//! Each operator or decomposition compiles to one generic precondition function
//! (nested loops over the state's indexes: `with_arg` on the first bound argument,
//! `holds` when every argument is bound) that `htn_core::dsl` runs either to enumerate
//! bindings or to replay one binding for its effects, constraints, subtasks and order
//! key; see `htn_core::dsl`.

#![warn(missing_docs)]

mod ast;
mod check;
mod ctxt;
mod expand;
mod hddl;

use proc_macro::TokenStream;

/// Declares a domain's object types (with their geometric concept), its typed
/// predicates and its tasks; see the `htn` crate for the language.
#[proc_macro]
pub fn domain(input: TokenStream) -> TokenStream {
    expand::domain(input.into()).into()
}

/// Defines operators (primitive tasks): typed parameters, symbolic preconditions,
/// attitude and behaviour preconditions, effects and cost; see the `htn` crate.
#[proc_macro]
pub fn operator(input: TokenStream) -> TokenStream {
    expand::operators(input.into()).into()
}

/// Defines methods (compound tasks): typed parameters and labelled decompositions,
/// each with preconditions, an order hint and a task network; see the `htn` crate.
#[proc_macro]
pub fn method(input: TokenStream) -> TokenStream {
    expand::methods(input.into()).into()
}

/// Compiles an HDDL domain file (path relative to the crate's manifest, or else to the
/// file invoking the macro, as `include_str!` reads it) into the items
/// `domain!`, `operator!` and `method!` produce, plus `HDDL` (the source, to read
/// problems with `htn::pddl::hddl::load_problem`). HDDL mistakes are compile errors
/// naming `file:line:column`; an edit of the file recompiles.
#[proc_macro]
pub fn hddl_domain(input: TokenStream) -> TokenStream {
    // The invoking file's folder: the second place the path is looked for.
    let here = proc_macro::Span::call_site().local_file().and_then(|f| f.parent().map(|d| d.to_path_buf()));
    hddl::hddl_domain(input.into(), here).into()
}

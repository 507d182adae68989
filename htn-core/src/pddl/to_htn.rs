//! Loading a PDDL problem into a compiled HTN domain: objects and initial facts.
//!
//! Goals are left to the caller, who maps them to tasks (an HTN problem is a task
//! network, not a goal).

use std::path::Path;

use super::{PddlError, PddlErrorKind, Problem, Span};
use crate::problem::ProblemBuilder;
use crate::schema::Schema;

/// What a loaded problem leaves out of the HTN state, for the caller to use otherwise
/// (e.g. the rovers' positions, which the path planner owns).
#[derive(Clone, Debug, Default)]
pub struct Skipped {
    /// Initial atoms whose predicate the HTN schema does not declare.
    pub atoms: Vec<(String, Vec<String>)>,
}

fn htn_error(span: Span, file: Option<&Path>, e: crate::ProblemError) -> PddlError {
    let err = PddlError::new(span, PddlErrorKind::Htn { message: e.to_string() });
    match file {
        Some(f) => err.with_file(f),
        None => err,
    }
}

/// Declares the problem's objects and initial facts in a [`ProblemBuilder`] over `schema`.
///
/// Object types and predicates are matched by name. Atoms of predicates in
/// `skip_predicates` (or unknown to `schema`, when `lenient`) are returned in
/// [`Skipped`] instead. Errors carry the file, line and column of the offending item.
pub fn load_into(
    schema: &'static Schema,
    problem: &Problem,
    file: Option<&Path>,
    skip_predicates: &[&str],
) -> Result<(ProblemBuilder, Skipped), PddlError> {
    let mut builder = ProblemBuilder::new(schema).map_err(|e| htn_error(problem.span, file, e))?;
    for object in &problem.objects {
        builder.object_named(&object.name, &object.ty).map_err(|e| htn_error(object.ty_span, file, e))?;
    }
    let mut skipped = Skipped::default();
    for atom in &problem.init {
        if skip_predicates.contains(&atom.predicate.as_str()) {
            skipped.atoms.push((atom.predicate.clone(), atom.args.iter().map(|a| a.name.clone()).collect()));
            continue;
        }
        let args: Vec<&str> = atom.args.iter().map(|a| a.name.as_str()).collect();
        builder.fact_named(&atom.predicate, &args).map_err(|e| htn_error(atom.span, file, e))?;
    }
    Ok((builder, skipped))
}

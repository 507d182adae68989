//! Loading a PDDL problem into a compiled HTN domain: objects and initial facts.
//!
//! Goals are left to the caller, who maps them to tasks (an HTN problem is a task
//! network, not a goal).

use std::path::Path;

use super::{PddlError, PddlErrorKind, Problem, Span};
use crate::problem::ProblemBuilder;
use crate::schema::{FunId, FunctionDecl, Schema};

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

/// Sets the numeric fluents' initial values of `problem` (`(= (energy rover0) 50)`) in
/// `builder`, whose objects are the problem's: each function is matched by name among
/// `functions` (a domain's `FUNCTIONS`), its arity and objects checked.
pub fn load_values(
    builder: &mut ProblemBuilder,
    problem: &Problem,
    functions: &[FunctionDecl],
    file: Option<&Path>,
) -> Result<(), PddlError> {
    for v in &problem.values {
        let at = |message: String| {
            let err = PddlError::new(v.span, PddlErrorKind::Htn { message });
            match file {
                Some(f) => err.with_file(f),
                None => err,
            }
        };
        let Some(index) = functions.iter().position(|f| f.name == v.function) else {
            let known: Vec<&str> = functions.iter().map(|f| f.name).collect();
            return Err(at(format!(
                "unknown function `{}`; the domain's are: {}",
                v.function,
                known.join(", ")
            )));
        };
        let decl = &functions[index];
        if decl.params.len() != v.args.len() {
            return Err(at(format!(
                "`{}` takes {} argument(s), {} given",
                v.function,
                decl.params.len(),
                v.args.len()
            )));
        }
        let args = v
            .args
            .iter()
            .map(|a| builder.sym(&a.name).map_err(|e| htn_error(a.span, file, e)))
            .collect::<Result<Vec<_>, _>>()?;
        let id = FunId(u16::try_from(index).map_err(|_| at("too many functions".into()))?);
        builder.value(id, &args, v.number());
    }
    Ok(())
}

//! The contract between a domain and a path planner: which geometric preconditions the
//! path planner can answer, checked once per domain, before any search.
//!
//! The macros accept every constraint the language defines, but a path planner answers
//! only some of them (the waypoint-graph planner knows nothing of headings). Rather than
//! discover that in the middle of a search, [`check`] shows the path planner each
//! operator's constraints before any binding ([`OperatorForm`]: each object stands for a
//! variable of the operator) and collects every constraint it refuses, named as the
//! author wrote it.
//!
//! ```
//! use htn_core::contract::{self, ConstraintRefusal, OperatorForm, Section};
//! use htn_core::prelude::*;
//! # use htn_core::{Answer, AttitudeRequest, BehaviourRequest, Impossible, InformationRequest};
//!
//! /// Answers nothing but the domain check: it refuses every behaviour.
//! struct NoBehaviours;
//! impl PathPlanner for NoBehaviours {
//!     type Geometry = ();
//!     type Path = ();
//! #   fn attitude(&mut self, _: &(), _: &AttitudeRequest) -> Answer<Self> { unimplemented!() }
//! #   fn behaviour(&mut self, _: &(), _: &BehaviourRequest) -> Answer<Self> { unimplemented!() }
//! #   fn information(&mut self, _: &(), _: &InformationRequest) -> Result<f64, Impossible> { Ok(0.0) }
//!     fn check_operator(&self, form: &OperatorForm<'_>) -> Vec<ConstraintRefusal> {
//!         (0..form.behaviour.len())
//!             .map(|i| ConstraintRefusal::new(Section::Behaviour, i, "no behaviour here"))
//!             .collect()
//!     }
//! }
//!
//! static SCHEMA: Schema = Schema { name: "empty", types: &[], predicates: &[], constants: &[] };
//! static DOMAIN: Domain = Domain { schema: &SCHEMA, tasks: &[] };
//! assert!(contract::check(&DOMAIN, &NoBehaviours).is_ok());
//! ```

use std::fmt;

use thiserror::Error;

use crate::path_planner::PathPlanner;
use crate::problem::Domain;
use crate::request::Constraints;
use crate::symbol::Sym;
use crate::task::{OperatorDef, TaskBody, TaskDef};
use crate::vocabulary::{Concept, Constraint};

/// The two sections of an operator's geometric preconditions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// `attitude: [..]`: the pose in which the action may start.
    Attitude,
    /// `behaviour: [..]`: what holds while the action runs.
    Behaviour,
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Section::Attitude => "attitude",
            Section::Behaviour => "behaviour",
        })
    }
}

/// An operator's geometric preconditions before any binding, as a path planner checks
/// them: in each [`Constraint`], object `Sym(i)` stands for the operator's variable `i`
/// (its parameters first, then the variables its precondition binds).
#[derive(Clone, Debug)]
pub struct OperatorForm<'a> {
    /// The operator's name.
    pub name: &'static str,
    /// The variable that is the moving robot, if any.
    pub agent: Option<usize>,
    /// The concept of each variable's type (`None` for a type with no concept, or a
    /// variable whose type the definition does not give).
    pub concepts: &'a [Option<Concept>],
    /// The attitude constraints, in the order written.
    pub attitude: &'a [Constraint],
    /// The behaviour constraints, in the order written.
    pub behaviour: &'a [Constraint],
}

impl OperatorForm<'_> {
    /// The concept of variable `sym` (a `Sym` of this form's constraints).
    pub fn concept(&self, sym: Sym) -> Option<Concept> {
        self.concepts.get(sym.index()).copied().flatten()
    }

    /// Whether `sym` is the operator's moving robot.
    pub fn is_agent(&self, sym: Sym) -> bool {
        self.agent == Some(sym.index())
    }

    /// The constraints of `section`.
    pub fn section(&self, section: Section) -> &[Constraint] {
        match section {
            Section::Attitude => self.attitude,
            Section::Behaviour => self.behaviour,
        }
    }
}

/// One constraint a path planner cannot plan for: where it stands in its operator and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConstraintRefusal {
    /// Its section.
    pub section: Section,
    /// Its position in the section (0-based, in the order written).
    pub index: usize,
    /// Why the path planner cannot plan for it, and what would do instead.
    pub reason: String,
}

impl ConstraintRefusal {
    /// Constraint `index` of `section` is refused because of `reason`.
    pub fn new(section: Section, index: usize, reason: impl Into<String>) -> Self {
        Self { section, index, reason: reason.into() }
    }
}

/// A constraint of a domain that the path planner cannot plan for, in the author's words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnsupportedConstraint {
    /// The operator.
    pub operator: &'static str,
    /// Its section.
    pub section: Section,
    /// The constraint as written in the domain (or rendered, for hand-written operators
    /// that give no text).
    pub constraint: String,
    /// Why, and what to write instead.
    pub reason: String,
}

impl fmt::Display for UnsupportedConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "operator `{}`, {} constraint `{}`: {}",
            self.operator, self.section, self.constraint, self.reason
        )
    }
}

/// The domain asks the path planner for constraints it cannot plan for.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{} of domain `{domain}` cannot be planned by {planner}:\n  {}",
    if .unsupported.len() == 1 { "a constraint".to_owned() } else { format!("{} constraints", .unsupported.len()) },
    .unsupported.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  "))]
#[non_exhaustive]
pub struct ContractError {
    /// The domain's name.
    pub domain: &'static str,
    /// The path planner's name ([`PathPlanner::NAME`]).
    pub planner: &'static str,
    /// Every refused constraint, in domain order.
    pub unsupported: Vec<UnsupportedConstraint>,
}

/// Shows `planner` every operator of `domain` and collects the constraints it refuses.
pub fn check<P: PathPlanner>(domain: &Domain, planner: &P) -> Result<(), ContractError> {
    let mut unsupported = Vec::new();
    for def in domain.tasks {
        if let TaskBody::Operator(op) = &def.body {
            unsupported.extend(check_operator(domain, def, op, planner));
        }
    }
    if unsupported.is_empty() {
        Ok(())
    } else {
        Err(ContractError { domain: domain.schema.name, planner: P::NAME, unsupported })
    }
}

fn check_operator<P: PathPlanner>(
    domain: &Domain,
    def: &TaskDef,
    op: &OperatorDef,
    planner: &P,
) -> Vec<UnsupportedConstraint> {
    if op.attitude.is_none() && op.behaviour.is_none() {
        return Vec::new();
    }
    // Variable i stands for itself, so each constraint names variables, not objects.
    let identity: Vec<Sym> = (0..op.variables).map(|i| Sym(i as u32)).collect();
    let mut attitude = Constraints::new();
    let mut behaviour = Constraints::new();
    if let Some(f) = op.attitude {
        f(&identity, &mut attitude);
    }
    if let Some(f) = op.behaviour {
        f(&identity, &mut behaviour);
    }
    let concepts: Vec<Option<Concept>> = (0..op.variables)
        .map(|i| {
            let ty = op.variable_types.get(i).or_else(|| def.params.get(i))?;
            domain.schema.concept_of(*ty)
        })
        .collect();
    let form = OperatorForm {
        name: def.name,
        agent: op.agent,
        concepts: &concepts,
        attitude: &attitude,
        behaviour: &behaviour,
    };
    planner
        .check_operator(&form)
        .into_iter()
        .map(|refusal| {
            let (texts, constraints) = match refusal.section {
                Section::Attitude => (op.attitude_text, &attitude),
                Section::Behaviour => (op.behaviour_text, &behaviour),
            };
            let constraint = match (texts.get(refusal.index), constraints.get(refusal.index)) {
                (Some(text), _) => (*text).to_owned(),
                (None, Some(c)) => c.display_with(|s| format!("?{}", s.0)).to_string(),
                (None, None) => format!("#{}", refusal.index + 1),
            };
            UnsupportedConstraint {
                operator: def.name,
                section: refusal.section,
                constraint,
                reason: refusal.reason,
            }
        })
        .collect()
}

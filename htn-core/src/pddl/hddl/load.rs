//! Reading an HDDL problem into a domain compiled by `htn::hddl_domain!`.

use htn_lang::did_you_mean::closest;

use super::{CONST_PREDICATE, Order, TYPE_PREDICATE, order_tree, parse_domain, parse_problem};
use crate::network::Network;
use crate::pddl::{OBJECT, PddlError, PddlErrorKind, Span};
use crate::problem::ProblemBuilder;

type Result<T> = std::result::Result<T, PddlError>;

fn err<T>(span: Span, kind: PddlErrorKind) -> Result<T> {
    Err(PddlError::new(span, kind))
}

/// compiled from, and to read it again when a problem needs an error message), what
/// reading a problem needs of it, and its tasks.
#[derive(Debug)]
pub struct Compiled {
    /// The domain file, as compiled.
    pub source: &'static str,
    /// The names and types a problem is checked against.
    pub signatures: &'static Signatures,
    /// The compiled domain.
    pub domain: &'static crate::Domain,
}

/// What reading a problem needs of its HDDL domain, as `htn::hddl_domain!` read it at
/// build time, so that a problem is read without parsing the domain's text again.
#[derive(Debug)]
pub struct Signatures {
    /// The domain's name (lowercase).
    pub name: &'static str,
    /// Each declared type and its parent, in order.
    pub types: &'static [(&'static str, &'static str)],
    /// Each constant and its type, in order.
    pub constants: &'static [(&'static str, &'static str)],
    /// Each predicate and its parameter types, in order.
    pub predicates: &'static [(&'static str, &'static [&'static str])],
    /// Each abstract task, then each action, and its parameter types.
    pub tasks: &'static [(&'static str, &'static [&'static str])],
}

/// A problem read into a compiled domain. Its `:goal` is the problem's
/// [`goal`](crate::Problem::goal): the search only returns plans that reach it.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The problem, ready to plan.
    pub problem: crate::Problem,
}

fn htn_error(span: Span, e: crate::ProblemError) -> PddlError {
    PddlError::new(span, PddlErrorKind::Htn { message: e.to_string() })
}

/// Reads HDDL problem text into `compiled`: objects (and the domain's constants) with
/// their type facts, the initial state, the initial task network (its order read as in
/// [`order_tree`]) and the goal. Every name, arity and type is checked; errors carry
/// line and column.
pub fn load_problem(compiled: &Compiled, src: &str) -> Result<Loaded> {
    // Most problems are plain: read quickly; the rest, and every mistake, read carefully.
    if let Some(loaded) = load_problem_quickly(compiled, src) {
        return Ok(loaded);
    }
    load_problem_carefully(compiled, src)
}

/// [`load_problem`]'s quick reader alone: one pass over the text, the domain's
/// [`Signatures`]; `None` for a problem outside the plain IPC form or with a mistake
/// (where [`load_problem`] reads it carefully). When it reads a problem, it reads what
/// [`load_problem_carefully`] does.
pub fn load_problem_quickly(compiled: &Compiled, src: &str) -> Option<Loaded> {
    super::fast::load(compiled, src)
}

/// [`load_problem`]'s careful reader alone: the domain's text and the problem parsed
/// into their syntax trees, every check with its message.
pub fn load_problem_carefully(compiled: &Compiled, src: &str) -> Result<Loaded> {
    let domain = parse_domain(compiled.source)?;
    let p = parse_problem(src)?;
    p.check(&domain)?;
    let schema = compiled.domain.schema;
    let mut b = ProblemBuilder::new(schema).map_err(|e| htn_error(p.pddl.span, e))?;
    for o in domain.pddl.constants.iter().chain(&p.pddl.objects) {
        let sym = b.object_named(&o.name, OBJECT).map_err(|e| htn_error(o.span, e))?;
        let mut ty = o.ty.as_str();
        // Bounded walk up the hierarchy (a cycle was refused by the domain's check).
        for _ in 0..=domain.pddl.types.len() {
            if let Some(pred) = schema.predicate_named(&format!("{TYPE_PREDICATE}{ty}")) {
                b.fact(pred, &[sym]).map_err(|e| htn_error(o.span, e))?;
            }
            match domain.pddl.types.iter().find(|t| t.name == ty) {
                Some(t) if ty != OBJECT => ty = &t.parent,
                _ => break,
            }
        }
        if let Some(pred) = schema.predicate_named(&format!("{CONST_PREDICATE}{}", o.name))
            && domain.pddl.constants.iter().any(|c| c.name == o.name)
        {
            b.fact(pred, &[sym]).map_err(|e| htn_error(o.span, e))?;
        }
    }
    for a in &p.pddl.init {
        let args: Vec<&str> = a.args.iter().map(|n| n.name.as_str()).collect();
        b.fact_named(&a.predicate, &args).map_err(|e| htn_error(a.span, e))?;
    }
    let mut tasks = Vec::new();
    for s in &p.network.subtasks {
        let Some(decl) = domain.signature(&s.task.predicate) else {
            let names = domain.tasks.iter().map(|t| t.name.as_str());
            return err(
                s.task.span,
                PddlErrorKind::UnknownAction {
                    name: s.task.predicate.clone(),
                    suggestion: closest(&s.task.predicate, names).map(str::to_owned),
                },
            );
        };
        let (types, declared) = decl;
        if types.len() != s.task.args.len() {
            return err(
                s.task.span,
                PddlErrorKind::WrongArity {
                    predicate: s.task.predicate.clone(),
                    expected: types.len(),
                    found: s.task.args.len(),
                    declared,
                },
            );
        }
        let mut syms = Vec::new();
        for (i, (a, ty)) in s.task.args.iter().zip(&types).enumerate() {
            let Some(found) = p.pddl.object_type(&domain.pddl, &a.name) else {
                let names = p.pddl.objects.iter().map(|o| o.name.as_str());
                return err(
                    a.span,
                    PddlErrorKind::UnknownObject {
                        name: a.name.clone(),
                        suggestion: closest(&a.name, names).map(str::to_owned),
                    },
                );
            };
            if !domain.pddl.is_subtype(found, ty) {
                return err(
                    a.span,
                    PddlErrorKind::WrongType {
                        name: a.name.clone(),
                        found: found.into(),
                        predicate: s.task.predicate.clone(),
                        position: i + 1,
                        expected: (*ty).into(),
                    },
                );
            }
            syms.push(b.sym(&a.name).map_err(|e| htn_error(a.span, e))?);
        }
        let def = compiled.domain.task(&s.task.predicate).ok_or_else(|| {
            PddlError::new(
                s.task.span,
                PddlErrorKind::Htn {
                    message: format!("task `{}` is not in the compiled domain", s.task.predicate),
                },
            )
        })?;
        tasks.push(b.make_task(def, &syms).map_err(|e| htn_error(s.task.span, e))?);
    }
    let order = order_tree(tasks.len(), &p.network.ordering).ok_or_else(|| {
        PddlError::new(
            p.pddl.span,
            PddlErrorKind::Htn { message: "the initial network's ordering has a cycle".into() },
        )
    })?;
    b.network(to_network(&order, &tasks)).map_err(|e| htn_error(p.pddl.span, e))?;
    for g in &p.pddl.goal {
        let pred = schema.predicate_named(&g.atom.predicate).ok_or_else(|| {
            PddlError::new(
                g.span,
                PddlErrorKind::UnknownPredicate { name: g.atom.predicate.clone(), suggestion: None },
            )
        })?;
        let args = g.atom.args.iter().map(|a| b.sym(&a.name)).collect::<std::result::Result<Vec<_>, _>>();
        let args = args.map_err(|e| htn_error(g.span, e))?;
        b.goal(pred, &args, g.positive).map_err(|e| htn_error(g.span, e))?;
    }
    Ok(Loaded { problem: b.build() })
}

pub(super) fn to_network(order: &Order, tasks: &[crate::Task]) -> Network {
    match order {
        Order::Task(i) => Network::Task(tasks[*i].clone()),
        Order::Ordered(c) => Network::Ordered(c.iter().map(|o| to_network(o, tasks)).collect()),
        Order::Unordered(c) => Network::Unordered(c.iter().map(|o| to_network(o, tasks)).collect()),
    }
}

impl Loaded {
    /// Whether the goal holds after `steps` (a plan of the symbolic search, with
    /// [`NoGeometry`](crate::NoGeometry)), replayed from the initial state: a check of a
    /// plan independent of the search (which returns only plans that reach the goal).
    pub fn goal_reached(
        &self,
        steps: &[crate::Step<()>],
    ) -> std::result::Result<bool, crate::replay::ReplayError> {
        if let Some(reached) = self.goal_reached_quickly(steps) {
            return Ok(reached);
        }
        let mut state = self.problem.state.clone();
        crate::replay::replay(
            &mut crate::NoGeometry,
            &self.problem.objects,
            &mut state,
            &mut (),
            steps,
            |_, _, _| None,
        )?;
        Ok(self.problem.goal_holds(&state))
    }

    /// [`Loaded::goal_reached`] for a plan each of whose steps applies with its own
    /// binding: the effects applied, nothing else of a replay done (no geometry here);
    /// `None` at a step that does not apply so, which the replay then explains.
    fn goal_reached_quickly(&self, steps: &[crate::Step<()>]) -> Option<bool> {
        let mut state = self.problem.state.clone();
        let mut bindings = crate::task::Bindings::default();
        let mut effects = crate::task::Effects::default();
        for step in steps {
            let crate::TaskBody::Operator(op) = &step.def.body else { return None };
            bindings.reset(op.variables);
            (op.bindings)(&step.args, &state, &mut bindings);
            if !(0..bindings.len()).any(|i| bindings.get(i) == &step.binding[..]) {
                return None;
            }
            effects.clear();
            (op.effects)(&step.binding, &mut effects);
            if let Some(numeric) = op.numeric {
                numeric(&step.binding, &state, &mut effects);
            }
            effects.apply(&mut state);
        }
        Some(self.problem.goal_holds(&state))
    }
}

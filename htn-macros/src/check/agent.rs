//! Which variable is the robot that moves.

use proc_macro2::Span;
use syn::Ident;

use super::constraints::{C, Q, robot_only};
use super::scope::{Scope, bound};
use crate::ctxt::Errors;

/// Whether the constraints use a robot-only property of `var` (then rustc already
/// checks that `var` is a robot, through that property).
pub fn uses_robot_property(constraints: &[C], var: &Ident) -> bool {
    constraints.iter().flat_map(C::props).any(|p| robot_only(p.prop) && p.var == *var)
}

/// The agent: named with `agent:`, or the one object whose robot properties
/// (`heading`, `speed`, `max_speed`) the constraints use, or the first object of the
/// first `distance` / `angle` / `reach`.
pub fn agent(
    errors: &mut Errors,
    scope: &Scope,
    explicit: Option<&Ident>,
    constraints: &[C],
    span: Span,
) -> Option<(usize, Ident)> {
    if let Some(a) = explicit {
        return bound(errors, scope, a, "`agent:`").then(|| (scope.slot(a).unwrap_or(0), a.clone()));
    }
    if constraints.is_empty() {
        return None;
    }
    let mut robots: Vec<&Ident> = Vec::new();
    for c in constraints {
        for p in c.props() {
            if robot_only(p.prop) && !robots.contains(&&p.var) {
                robots.push(&p.var);
            }
        }
    }
    let chosen = match robots.as_slice() {
        [one] => Some((*one).clone()),
        [] => constraints.iter().find_map(|c| match c {
            C::Reach { robot, .. } => Some(robot.clone()),
            C::Within { q, .. } | C::Around { q, .. } | C::Equals { q, .. } | C::Constant(q) => match q {
                Q::Distance(a, _) => Some(a.var.clone()),
                Q::Angle { from, .. } => Some(from.var.clone()),
                Q::Prop(p) => Some(p.var.clone()),
            },
            C::Duration(_) => None,
        }),
        many => {
            let names = many.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ");
            errors.error(
                many[1].span(),
                format!("several robots appear in the constraints ({names}): name the one that moves with `agent: {}`", many[0]),
            );
            return None;
        }
    };
    match chosen {
        Some(a) => scope.slot(&a).map(|slot| (slot, a)),
        None => {
            errors.error(span, "which robot performs this operator? name it with `agent: r`");
            None
        }
    }
}

/// Checks that each behaviour constraint is on the agent's own motion.
pub fn own_motion(errors: &mut Errors, agent: &Ident, behaviour: &[C]) {
    for c in behaviour {
        let q = match c {
            C::Constant(q) | C::Within { q, .. } | C::Around { q, .. } | C::Equals { q, .. } => q,
            C::Duration(_) | C::Reach { .. } => continue,
        };
        if let Q::Prop(p) = q
            && p.var != *agent
        {
            errors.error(
                p.span,
                format!(
                    "`behaviour:` constrains the motion of the agent `{agent}`, not of `{}`: a path planner drives the agent only",
                    p.var
                ),
            );
        }
    }
}

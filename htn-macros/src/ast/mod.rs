//! The typed syntax tree of the domain language, and its parser.
//!
//! Parsing only recognises the shape of the input; names, bindings, units and sections
//! are checked in [`crate::check`]. A syntax error in one entry of a list or one section
//! of a block is recorded and the parse resumes at the next comma ([`lists`]), so that
//! one mistake gives one error and the rest of the definition still compiles.

mod constraints;
mod effects;
mod formulas;
mod items;
mod lists;
mod preconditions;
mod text;
mod values;

pub use constraints::{Cmp, Constraint, Operand, PropRef, Quantity, Rhs, Written};
pub use effects::{EffectBlock, EffectBody};
pub use formulas::{Compound, Formula};
pub use items::{
    Attrs, ConstantDef, DomainDef, Header, Method, Methods, Operator, Operators, Param, PredicateDef, TypeDef,
};
pub use lists::Syntax;
pub use preconditions::{Arg, Call, Change, ChangeKind, Literal, TaskItem, path_text};
pub use values::Value;

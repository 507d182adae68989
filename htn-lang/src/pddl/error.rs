//! Errors of the PDDL reader: where (file, line, column) and what, with a hint
//! on how to fix it.

use std::fmt;
use std::path::PathBuf;

use super::ast::Span;
use crate::did_you_mean::closest;

/// An error found while reading or checking a PDDL domain or problem.
///
/// `Display` renders `file:line:col: message` when the file is known
/// (e.g. `p01.pddl:12:5: expected ...`), and `line 12, column 5: message`
/// otherwise.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PddlError {
    /// The file the text came from, when it was read from a file.
    pub file: Option<PathBuf>,
    /// Where the offending token starts.
    pub span: Span,
    /// What went wrong (boxed to keep `Result<_, PddlError>` small).
    pub kind: Box<PddlErrorKind>,
}

impl PddlError {
    /// An error at `span`, with no file attached yet.
    pub fn new(span: Span, kind: PddlErrorKind) -> Self {
        PddlError { file: None, span, kind: Box::new(kind) }
    }

    /// The same error, attributed to `file`.
    pub fn with_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.file = Some(file.into());
        self
    }

    /// 1-based line of the error.
    pub fn line(&self) -> u32 {
        self.span.line
    }

    /// 1-based column of the error.
    pub fn column(&self) -> u32 {
        self.span.col
    }
}

impl fmt::Display for PddlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{}:{}:{}: {}", file.display(), self.span.line, self.span.col, self.kind),
            None => write!(f, "line {}, column {}: {}", self.span.line, self.span.col, self.kind),
        }
    }
}

impl std::error::Error for PddlError {}

/// What went wrong, with enough detail for a caller to react programmatically.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PddlErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {message}")]
    Io {
        /// The operating system's message.
        message: String,
    },
    /// The file's bytes are not UTF-8 (the span is that of the first bad byte).
    #[error(
        "invalid UTF-8: byte 0x{byte:02x} at byte offset {offset} is not UTF-8 text; \
         save the file as UTF-8 (or plain ASCII)"
    )]
    InvalidUtf8 {
        /// Offset of the first bad byte from the start of the file (after a
        /// byte order mark, if any).
        offset: usize,
        /// Its value.
        byte: u8,
    },
    /// A `(` that is never closed (the span is that of the `(`).
    #[error("this `(` is never closed: add the missing `)`")]
    UnclosedParen,
    /// A `(` that is never closed, found by indentation: a later line that
    /// starts at its column, like a sibling, is read as its content.
    #[error(
        "this `(` is never closed: the `(` at line {}, column {}, indented as its sibling, \
         is read as its content; add the missing `)` before it",
        next.line, next.col
    )]
    UnclosedBefore {
        /// Where the sibling-looking list starts.
        next: Span,
    },
    /// Lists nested deeper than the reader allows (the span is that of the
    /// first `(` past the limit).
    #[error(
        "nesting deeper than {limit} levels: flatten the formula (nested `(and` can be \
         merged into one) or check for runaway parentheses"
    )]
    TooDeep {
        /// The limit, [`MAX_NESTING`](crate::sexpr::MAX_NESTING).
        limit: usize,
    },
    /// A `)` with no matching `(`.
    #[error("unexpected `)` with no matching `(`: remove it")]
    UnexpectedClose,
    /// Text after the end of the `(define ...)` form.
    #[error("unexpected {found} after the end of the `(define ...)` form: a file holds one definition")]
    TrailingInput {
        /// The token found.
        found: String,
    },
    /// A syntax error: something else was expected here.
    #[error("expected {expected}, found {found}{}", hint_suffix(hint))]
    Expected {
        /// What the reader expected, e.g. "`(:objects`".
        expected: String,
        /// What it found, e.g. "`(:object`".
        found: String,
        /// How to fix it; may be empty.
        hint: String,
    },
    /// A PDDL feature beyond STRIPS with typing.
    #[error(
        "unsupported PDDL feature {feature}: this reader handles STRIPS with :typing \
         (conjunctions of atoms and negated atoms in preconditions, add and delete effects){}",
        hint_suffix(hint)
    )]
    Unsupported {
        /// The feature, e.g. "`:durative-actions`" or "`(or`".
        feature: String,
        /// How to work around it; may be empty.
        hint: String,
    },
    /// A type that is not declared in the domain's `(:types ...)`.
    #[error("unknown type `{name}`: declare it in the domain's `(:types ...)`{}", suggest(suggestion))]
    UnknownType {
        /// The type name.
        name: String,
        /// The closest declared name, if any is close.
        suggestion: Option<String>,
    },
    /// A predicate that the domain does not declare.
    #[error(
        "unknown predicate `{name}`: declare it in the domain's `(:predicates ...)`{}",
        suggest(suggestion)
    )]
    UnknownPredicate {
        /// The predicate name.
        name: String,
        /// The closest declared name, if any is close.
        suggestion: Option<String>,
    },
    /// An action name that the domain does not declare.
    #[error("unknown action `{name}`: use an action the domain declares{}", suggest(suggestion))]
    UnknownAction {
        /// The action name.
        name: String,
        /// The closest declared name, if any is close.
        suggestion: Option<String>,
    },
    /// An atom with the wrong number of arguments.
    #[error(
        "`{predicate}` takes {expected} argument(s), found {found}: give it {expected} \
         (it is declared at line {}, column {})",
        declared.line, declared.col
    )]
    WrongArity {
        /// The predicate.
        predicate: String,
        /// The declared number of parameters.
        expected: usize,
        /// The number of arguments given.
        found: usize,
        /// Where the predicate is declared.
        declared: Span,
    },
    /// An object that is neither declared in `(:objects ...)` nor a domain constant.
    #[error("unknown object `{name}`: declare it in `(:objects ...)`{}", suggest(suggestion))]
    UnknownObject {
        /// The object name.
        name: String,
        /// The closest declared name, if any is close.
        suggestion: Option<String>,
    },
    /// A variable used in an action but not among its parameters.
    #[error("unknown variable `{name}` in action `{action}`: add it to `:parameters`")]
    UnknownVariable {
        /// The variable, with its `?`.
        name: String,
        /// The action.
        action: String,
    },
    /// An argument whose type does not fit the predicate's parameter.
    #[error(
        "`{name}` is of type `{found}` but argument {position} of `{predicate}` must be of type \
         `{expected}`: pass an object of type `{expected}` (or of a subtype)"
    )]
    WrongType {
        /// The object, constant or variable.
        name: String,
        /// Its declared type.
        found: String,
        /// The predicate.
        predicate: String,
        /// 1-based argument position.
        position: usize,
        /// The parameter's declared type.
        expected: String,
    },
    /// A name declared twice (object, constant, type, predicate, action, parameter).
    #[error(
        "duplicate {what} `{name}` (first declared at line {}, column {}): remove or rename one",
        first.line, first.col
    )]
    Duplicate {
        /// What kind of name: "object", "type", "predicate", "action", "parameter".
        what: &'static str,
        /// The name.
        name: String,
        /// Where it was first declared.
        first: Span,
    },
    /// The problem does not fit the compiled HTN domain it is loaded into.
    #[error("{message}")]
    Htn {
        /// What does not fit, from the model the tree is loaded into (`htn_core::ProblemError`).
        message: String,
    },
    /// The problem names a different domain.
    #[error(
        "the problem is for domain `{found}` but the domain is `{expected}`: load the problem's \
         own domain, or correct `(:domain ...)`"
    )]
    DomainMismatch {
        /// The domain's name.
        expected: String,
        /// The name in the problem's `(:domain ...)`.
        found: String,
    },
}

fn hint_suffix(hint: &str) -> String {
    if hint.is_empty() { String::new() } else { format!(" ({hint})") }
}

fn suggest(s: &Option<String>) -> String {
    match s {
        Some(s) => format!("; did you mean `{s}`?"),
        None => String::new(),
    }
}

/// [`closest`] as an error's suggestion.
pub(crate) fn closest_name<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(name, candidates).map(str::to_owned)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_with_and_without_file() {
        let e = PddlError::new(
            Span { line: 12, col: 5 },
            PddlErrorKind::Expected {
                expected: "`(:objects`".into(),
                found: "`(:object`".into(),
                hint: String::new(),
            },
        );
        assert_eq!(e.to_string(), "line 12, column 5: expected `(:objects`, found `(:object`");
        let e = e.with_file("p01.pddl");
        assert_eq!(e.to_string(), "p01.pddl:12:5: expected `(:objects`, found `(:object`");
    }

    #[test]
    fn closest_finds_typos_only() {
        assert_eq!(closest_name(":object", [":objects", ":init"]), Some(":objects".into()));
        assert_eq!(closest_name("zzz", ["rover", "waypoint"]), None);
    }
}

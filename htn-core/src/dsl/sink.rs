//! What a generated precondition function writes at its innermost point ([`Sink`]): a
//! binding, effects, constraints, subtasks, an order key, numeric effects, a duration.

use crate::network::NetworkBuilder;
use crate::request::Constraints;
use crate::symbol::Sym;
use crate::task::{Bindings, Effects};
use crate::vocabulary::Quantity;

/// A sink that keeps nothing (probing).
pub struct Discard;

impl Sink for Discard {}

/// What a generated precondition function writes at its innermost point.
pub trait Sink {
    /// Records a binding (matching).
    #[inline]
    fn push(&mut self, _row: &[Sym]) {}
    /// The effects being replayed.
    #[inline]
    fn effects(&mut self) -> Option<&mut Effects> {
        None
    }
    /// The attitude constraints being replayed.
    #[inline]
    fn attitude(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// The behaviour constraints being replayed.
    #[inline]
    fn behaviour(&mut self) -> Option<&mut Constraints> {
        None
    }
    /// The subtasks being replayed.
    #[inline]
    fn subtasks(&mut self) -> Option<&mut NetworkBuilder> {
        None
    }
    /// The order key being replayed.
    #[inline]
    fn order_by(&mut self) -> Option<&mut Option<Quantity>> {
        None
    }
    /// The numeric effects being evaluated.
    #[inline]
    fn numeric(&mut self) -> Option<&mut Effects> {
        None
    }
    /// The duration being evaluated.
    #[inline]
    fn duration(&mut self) -> Option<&mut f64> {
        None
    }
}

/// The numeric effects of a binding, evaluated in a state.
pub struct Numeric<'a>(pub &'a mut Effects);

impl Sink for Numeric<'_> {
    #[inline]
    fn numeric(&mut self) -> Option<&mut Effects> {
        Some(self.0)
    }
}

/// The duration of a binding, evaluated in a state.
pub struct DurationOf(pub f64);

impl Sink for DurationOf {
    #[inline]
    fn duration(&mut self) -> Option<&mut f64> {
        Some(&mut self.0)
    }
}

impl Sink for Bindings {
    #[inline]
    fn push(&mut self, row: &[Sym]) {
        Bindings::push(self, row);
    }
}

impl Sink for Effects {
    #[inline]
    fn effects(&mut self) -> Option<&mut Effects> {
        Some(self)
    }
}

impl Sink for NetworkBuilder {
    #[inline]
    fn subtasks(&mut self) -> Option<&mut NetworkBuilder> {
        Some(self)
    }
}

impl Sink for Option<Quantity> {
    #[inline]
    fn order_by(&mut self) -> Option<&mut Option<Quantity>> {
        Some(self)
    }
}

/// The attitude constraints of a binding.
pub struct Attitude<'a>(pub &'a mut Constraints);

impl Sink for Attitude<'_> {
    #[inline]
    fn attitude(&mut self) -> Option<&mut Constraints> {
        Some(self.0)
    }
}

/// The behaviour constraints of a binding.
pub struct Behaviour<'a>(pub &'a mut Constraints);

impl Sink for Behaviour<'_> {
    #[inline]
    fn behaviour(&mut self) -> Option<&mut Constraints> {
        Some(self.0)
    }
}

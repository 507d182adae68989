//! Checks on request inputs: a malformed request is an [`ImpossibleKind::Unsupported`]
//! answer, never a panic.

use crate::error::{Impossible, ImpossibleKind};
use crate::world::RobotState;

/// A refusal for a malformed request.
pub(crate) fn invalid(detail: impl Into<String>) -> Impossible {
    Impossible::new(ImpossibleKind::Unsupported, detail)
}

/// The robot state a request starts from must be finite.
pub(crate) fn check_state(s: &RobotState) -> Result<(), Impossible> {
    let p = s.pose.position;
    if p.x.is_finite() && p.y.is_finite() && s.pose.heading.is_finite() && s.speed.is_finite() {
        Ok(())
    } else {
        Err(invalid("robot state has non-finite values"))
    }
}

//! The domain language of `htn` (`operator!`, `method!`): filled in by the macros issue.

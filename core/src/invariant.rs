//! Fallbacks for states an earlier check rules out.
//!
//! The core denies panics, so a lookup that a check at construction (or a loop bound) already
//! guarantees still needs a value for the case that cannot happen. [`held`] gives it, and fails
//! loudly in debug builds (every test), so that a logic bug breaks a test instead of quietly
//! giving a wrong height; release builds take the fallback and stay panic-free.

/// `value`, which the invariant `what` makes `Some`; else `fallback` (release) or a panic naming
/// the invariant (debug builds).
#[inline(always)]
pub(crate) fn held<T>(value: Option<T>, fallback: T, what: &'static str) -> T {
    debug_assert!(value.is_some(), "invariant broken: {what}");
    value.unwrap_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::held;

    #[test]
    fn a_held_invariant_gives_its_value() {
        assert_eq!(held(Some(3), 0, "three"), 3);
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "invariant broken: a checked thing")]
    fn a_broken_invariant_fails_loudly_in_debug_builds() {
        let _ = held(None::<u8>, 0, "a checked thing");
    }
}

//! Settings stored as fixed point are checked as stored, after rounding (issue 22): a value
//! that passes a check on the float but rounds past the limit (or to 0) is refused by key,
//! and messages quote the value as written, not 301 digits of it.

use waveslice_bake::RangeError;
use waveslice_bake::animation::{AnimationError, AnimationSettings};
use waveslice_bake::baker::{BakeError, bake_sequence};
use waveslice_bake::presets::synthetic_scene;

fn refused_key(text: &str) -> (&'static str, String) {
    match AnimationSettings::from_toml_str(text, "anim.toml") {
        Err(e @ AnimationError::OutOfRange(RangeError { key, .. })) => (key, e.to_string()),
        other => panic!("{text}: expected a setting out of range, got {other:?}"),
    }
}

#[test]
fn q16_settings_that_round_past_their_range_are_refused_by_key() {
    for (text, key) in [
        // Below 65536 as floats, 65536 (which a U16F16 cannot hold) once rounded.
        ("[sampling]\nspeed = 65535.9999999", "sampling.speed"),
        ("[filter]\nsigma = 65535.9999999", "filter.sigma"),
        // Positive, but 0 once rounded: the baker stored 1/65536 instead.
        ("[sampling]\nspeed = 1e-9", "sampling.speed"),
        ("[filter]\nsigma = 1e-9", "filter.sigma"),
        ("[filter]\nwindow_x = 64.00001", "filter.window_x"),
    ] {
        assert_eq!(refused_key(text).0, key, "{text}");
    }
    // The largest value that rounds to the largest Q16.16 is accepted.
    let s = AnimationSettings::from_toml_str("[sampling]\nspeed = 65535.99998", "anim.toml").expect("fits");
    assert_eq!(s.sampling.speed, Some(65535.99998));
}

#[test]
fn a_huge_value_is_printed_as_written() {
    let (key, message) = refused_key("[sampling]\nspeed = 1e300");
    assert_eq!(key, "sampling.speed");
    assert!(message.contains("sampling.speed = 1e300 is out of range"), "{message}");
}

/// The default speed `4 / dt` is checked after rounding too, at bake time (it needs `dt`).
#[test]
fn a_default_speed_that_rounds_past_the_limit_is_refused_at_bake_time() {
    let (mut sequence, mut settings) = synthetic_scene();
    settings.sampling.speed = None;
    sequence.scales.dt = 4.0 / 65_535.999_999_9;
    match bake_sequence(&sequence, &settings) {
        Err(e @ BakeError::OutOfRange(RangeError { key: "sampling.speed", .. })) => {
            assert!(e.to_string().contains("the default is 4 / dt"), "{e}");
        }
        other => panic!("expected sampling.speed refused, got {other:?}"),
    }
}

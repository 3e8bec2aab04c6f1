//! The command line's clock and point parsers never accept a value that then wraps or
//! saturates: whatever they accept is the typed number to within half a Q16.16 step, and
//! inside its range (issue 22: `--tau 65535.9999999` played the clock 0, `--at 1e300,8` the
//! point 32767.99998).

use proptest::prelude::*;
use waveslice::cli_values::{Given, clock_q16, parse_point, point_q16};
use waveslice_core::fixed::types::U16F16;

/// Half a Q16.16 step: the most rounding to nearest may move a value.
const HALF_STEP: f64 = 1.0 / 131_072.0;

/// Numbers anywhere, and many close to the edges where rounding crosses a limit.
fn numbers() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        -1e-4..1e-4f64,
        65_535.999..65_536.001f64,
        -1e6..1e6f64,
        (0u32..=u32::MAX).prop_map(|raw| f64::from(raw) / 65_536.0),
    ]
}

/// The number as a user might type it.
fn typed(v: f64) -> impl Strategy<Value = String> {
    prop_oneof![Just(format!("{v:?}")), Just(format!("{v:e}")), Just(format!("{v}")), Just(format!("{v:.7}"))]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn an_accepted_clock_is_the_typed_number(text in numbers().prop_flat_map(typed)) {
        let tau: Given = text.parse().expect("formatted from an f64");
        match clock_q16(&tau) {
            Ok(clock) => {
                let played = clock.to_num::<f64>();
                prop_assert!(tau.value.is_finite());
                prop_assert!((played - tau.value).abs() <= HALF_STEP, "{text} played as {played}");
            }
            Err(e) => {
                // Refused only outside the clock's range, and the message quotes the text.
                let max = U16F16::MAX.to_num::<f64>();
                prop_assert!(
                    !(tau.value >= 0.0 && tau.value <= max),
                    "{text} refused inside 0..={max}: {e}"
                );
                prop_assert!(e.to_string().starts_with(&format!("--tau {} ", text.trim())), "{e}");
            }
        }
    }

    #[test]
    fn an_accepted_point_is_the_typed_point_inside_the_mesh(
        x in numbers().prop_flat_map(typed),
        z in numbers().prop_flat_map(typed),
        columns in 1u16..=4096,
        rows in 1u16..=4096,
    ) {
        let at = format!("{x},{z}");
        let Ok((gx, gz)) = parse_point(&at) else {
            // Only non-finite numbers fail to parse as a point.
            let finite = |t: &str| t.parse::<f64>().is_ok_and(f64::is_finite);
            prop_assert!(!(finite(&x) && finite(&z)), "{at} not parsed");
            return Ok(());
        };
        match point_q16(&at, (&gx, &gz), columns, rows) {
            Ok((xq, zq)) => {
                prop_assert!((0..=i32::from(columns) << 16).contains(&xq), "{at}: x {xq}");
                prop_assert!((0..=i32::from(rows) << 16).contains(&zq), "{at}: z {zq}");
                prop_assert!((f64::from(xq) / 65_536.0 - gx.value).abs() <= HALF_STEP, "{at}: x {xq}");
                prop_assert!((f64::from(zq) / 65_536.0 - gz.value).abs() <= HALF_STEP, "{at}: z {zq}");
            }
            Err(e) => {
                let inside = |v: f64, n: u16| v >= 0.0 && v <= f64::from(n);
                prop_assert!(!(inside(gx.value, columns) && inside(gz.value, rows)), "{at} refused: {e}");
                prop_assert!(e.to_string().starts_with(&format!("--at {at} ")), "{e}");
            }
        }
    }
}

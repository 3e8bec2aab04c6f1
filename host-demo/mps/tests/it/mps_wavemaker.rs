//! The regular piston wavemaker against Biesel's transfer function (SPEC §2, issue 9).
//!
//! `cargo test -p waveslice-mps --test it mps_wavemaker:: -- --ignored --nocapture` (the test
//! profile is optimised; the small scene runs about 3 850 steps of 3 000 particles, about 25 s:
//! ignored by `cargo test --workspace`, run by the long-tests step of `.ci/run`).

use waveslice_mps::scene::Scene;
use waveslice_mps::validation::wavemaker;

const SMALL: &str = include_str!("../../../../scenes/wavemaker-small.toml");

/// The small wavemaker's wave height within 10 % of Biesel's (the target).
///
/// Why 10 % is what this resolution supports, and not much less:
/// - The wave is H = 35.5 mm = 1.8 spacings high and the elevation is read from the
///   highest particle near each probe, so particle-scale disorder of a few millimetres adds
///   to every period's max − min (the first-harmonic height, printed beside it, is blind to
///   that noise).
/// - The wave is 61 spacings long, and the scheme's numerical dissipation over the 3
///   depths to the probes is small but not nil.
/// - Second order: the bound harmonic (Stokes, `(ka/4) cosh kh (2 + cosh 2kh) / sinh³ kh`
///   = 0.12 of the amplitude at ka = 0.092, kh = 1.04) raises crest and trough alike and
///   leaves H alone, but a piston driven at first order also radiates a free second
///   harmonic, which beats with the bound one along the tank, so H differs from probe to
///   probe; the three probes half a depth apart average part of that out.
///
/// Measured (docs/mps.md, "Wavemaker against Biesel"): the robust variant of the stabilised
/// model (`WS_GRAD=min`) gives +8.2 % (first harmonic −12.0 %), the classic model +45.4 %.
/// The default work-in-progress stabilised model of this branch's base stops on the Courant
/// guard at t = 2.64 s, before the window opens, so this test fails until its final form.
#[test]
#[ignore = "long (about 25 s): .ci/run's long-tests step runs it"]
fn wavemaker_small_matches_biesel() {
    let scene = Scene::from_toml_str(SMALL, "scenes/wavemaker-small.toml").expect("bundled scene is valid");
    let r = wavemaker::measure(&scene).expect("runs through its window");
    println!(
        "kh {:.4}, Biesel H {:.2} mm, measured H {:.2} mm ({:+.1} %), first harmonic {:.2} mm, \
         {} periods from {:.3} s, max Courant {:.3}, {:.1} s",
        r.kh,
        1e3 * r.biesel_height,
        1e3 * r.measured_height,
        100.0 * r.relative_error,
        1e3 * r.harmonic_height,
        r.periods,
        r.window_start,
        r.max_courant,
        r.wall_time_s
    );
    for p in &r.probes {
        let mm: Vec<String> = p.heights.iter().map(|h| format!("{:.2}", 1e3 * h)).collect();
        println!("  x {:.2} m: H {:.2} mm, per period [{}] mm", p.x, 1e3 * p.height, mm.join(", "));
    }
    assert!((r.kh - 1.0365).abs() < 1e-3, "the scene is the kh ≈ 1 case: {}", r.kh);
    assert!(r.periods >= 3, "the window must hold at least 3 periods: {}", r.periods);
    assert!(
        r.relative_error.abs() <= 0.10,
        "wave height {:.2} mm against Biesel's {:.2} mm ({:+.1} %)",
        1e3 * r.measured_height,
        1e3 * r.biesel_height,
        100.0 * r.relative_error
    );
}

//! Seamless loops (`[loop]`, issue 14): the seam of a looped bake is no larger than the
//! frame-to-frame change elsewhere in it, on the stored profiles and on the heights the core
//! reconstructs, while the same frames baked without `[loop]` jump; bad `[loop]` input is a
//! typed error naming the key and the value.
//!
//! The measures here are written out again rather than taken from `waveslice_bake::looping`,
//! so that a mistake there cannot hide itself.

use waveslice_bake::animation::{AnimationError, AnimationSettings, FramePolicy, LoopSettings};
use waveslice_bake::baker::{BakeError, bake_sequence};
use waveslice_bake::looping::{LoopError, MIN_LOOP_FRAMES};
use waveslice_bake::presets::synthetic_scene;
use waveslice_bake::{Given, RangeError};
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Blob, Settings};
use waveslice_frames::FrameSequence;
use waveslice_player::player;

fn looped(settings: &AnimationSettings, overlap_s: f64) -> AnimationSettings {
    let mut s = *settings;
    s.sampling.policy = FramePolicy::Wrap;
    s.looping = Some(LoopSettings { overlap_s: Some(overlap_s), overlap_frames: None });
    s
}

fn wrapped(settings: &AnimationSettings) -> AnimationSettings {
    let mut s = *settings;
    s.sampling.policy = FramePolicy::Wrap;
    s.looping = None;
    s
}

/// Column heights `round(Num / Den)` of stored frame `s`, quanta (0 where `Den = 0`).
fn profile_heights(blob: &Blob<&[u8]>, s: u32) -> Vec<f64> {
    let p = blob.profile(s).expect("frame exists");
    (0..blob.fields().columns as usize).map(|n| f64::from(p.height(n).unwrap())).collect()
}

fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64).sqrt()
}

/// The 99th percentile by nearest rank.
fn p99(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[((0.99 * v.len() as f64).ceil() as usize).max(1) - 1]
}

/// The seam (last stored frame into the first) and the p99 of the other steps, on profiles.
fn profile_seam(bytes: &[u8]) -> (f64, f64) {
    let blob = Blob::new_checked(bytes).expect("the core reads the blob");
    let frames = blob.fields().frames;
    let heights: Vec<Vec<f64>> = (0..frames).map(|s| profile_heights(&blob, s)).collect();
    let steps: Vec<f64> = heights.windows(2).map(|w| rms_difference(&w[0], &w[1])).collect();
    let seam = rms_difference(&heights[frames as usize - 1], &heights[0]);
    (seam, p99(&steps))
}

#[test]
fn the_seam_of_a_looped_bake_is_no_larger_than_the_p99_step_and_the_unlooped_seam_is() {
    let (sequence, settings) = synthetic_scene();
    let (bytes, report) = bake_sequence(&sequence, &looped(&settings, 0.5)).expect("a looped bake");
    let (seam, step) = profile_seam(&bytes);
    let (plain, _) = bake_sequence(&sequence, &wrapped(&settings)).expect("a wrapped bake");
    let (plain_seam, plain_step) = profile_seam(&plain);
    let chosen = report.looped.expect("the report describes the loop");
    println!(
        "looped: seam {seam:.1} quanta, p99 step {step:.1} (ratio {:.3}); unlooped: seam {plain_seam:.1}, \
         p99 step {plain_step:.1} (ratio {:.2}); {chosen}",
        seam / step,
        plain_seam / plain_step
    );
    assert!(seam <= step, "looped seam {seam} > p99 step {step}");
    // The check can fail: the same frames without [loop] jump at the seam.
    assert!(plain_seam > step.max(plain_step), "unlooped seam {plain_seam} <= p99 step {plain_step}");
    // The report's own measure agrees with this one.
    assert!((chosen.seam.seam - seam).abs() <= 1e-9 * seam.max(1.0), "{chosen:?}");
    assert!((chosen.seam.p99 - step).abs() <= 1e-9 * step.max(1.0), "{chosen:?}");
}

#[test]
fn a_looped_blob_is_the_continuation_faded_into_the_start_then_the_frames_as_they_are() {
    let (sequence, settings) = synthetic_scene();
    let (bytes, report) = bake_sequence(&sequence, &looped(&settings, 0.5)).unwrap();
    let plan = report.looped.unwrap().plan;
    let (end, overlap) = (plan.end_frame, plan.overlap_frames);
    assert_eq!(overlap, 25, "0.5 s at dt = 0.02 s");
    assert_eq!(report.frames, end);
    let (first, last) = plan.searched;
    assert!(first >= 2 * overlap && first <= end && end <= last && last == 256 - overlap, "{plan:?}");
    // The frames the loop is made of (0..E + L), baked as they are: the same quantum and
    // weight bits, so stored frames compare bit for bit.
    let used = FrameSequence { scales: sequence.scales, frames: sequence.frames[..end + overlap].to_vec() };
    let (plain, plain_report) = bake_sequence(&used, &wrapped(&settings)).unwrap();
    assert_eq!(plain_report.height_quantum, report.height_quantum);
    let (blob, plain) = (Blob::new_checked(&bytes[..]).unwrap(), Blob::new_checked(&plain[..]).unwrap());
    assert_eq!(blob.fields().frames as usize, end);
    let planes = |b: &Blob<&[u8]>, s: usize| {
        let p = b.profile(s as u32).unwrap();
        p.columns.to_vec()
    };
    assert_eq!(planes(&blob, 0), planes(&plain, end), "stored frame 0 is frame E exactly");
    for s in overlap..end {
        assert_eq!(planes(&blob, s), planes(&plain, s), "stored frame {s} is frame {s}");
    }
    // Inside the cross-fade, the column heights lie between the two frames' (up to rounding).
    for i in 1..overlap {
        let h = profile_heights(&blob, i as u32);
        let (a, b) = (profile_heights(&plain, (end + i) as u32), profile_heights(&plain, i as u32));
        for n in 0..h.len() {
            let (lo, hi) = (a[n].min(b[n]), a[n].max(b[n]));
            assert!(
                h[n] >= lo - 1.0 && h[n] <= hi + 1.0,
                "frame {i} column {n}: {} not in [{lo}, {hi}]",
                h[n]
            );
        }
    }
    // Splashes: the outgoing frame's before the midpoint, the incoming frame's after it.
    for i in 0..overlap {
        let source = if 2 * i < overlap { end + i } else { i };
        let got: Vec<_> = blob.splashes(i as u32).collect();
        let want: Vec<_> = plain.splashes(source as u32).collect();
        assert_eq!(got, want, "stored frame {i} keeps frame {source}'s splashes");
    }
}

/// Max RMS change of the played field over the clock steps where some slice wraps from the
/// end of the frames to the start, and the p99 of the change over the other steps.
fn played_seam(bytes: &[u8]) -> (f64, f64, usize) {
    let blob = Blob::new_checked(bytes).unwrap();
    let fields = *blob.fields();
    let speed = fields.speed_q16 as f64 / 65536.0;
    let mut animator = player(blob, Settings::from_blob(&blob)).expect("a host size");
    // One frame per step for a slice at rest in the noise; two passes through the loop.
    let steps = 2 * fields.frames as usize + 8;
    let mut previous: Option<(Vec<i16>, Vec<u16>)> = None;
    let (mut seam, mut other) = (Vec::new(), Vec::new());
    for j in 0..steps {
        animator.set_clock(U16F16::from_num(j as f64 / speed));
        let (field, lines) = (animator.field().quanta, animator.line_frames());
        if let Some((field_before, lines_before)) = &previous {
            let (now, before): (Vec<f64>, Vec<f64>) =
                field.iter().zip(field_before).map(|(&a, &b)| (f64::from(a), f64::from(b))).unzip();
            let change = rms_difference(&now, &before);
            let wraps = lines.iter().zip(lines_before).any(|(&now, &before)| now < before);
            if wraps { seam.push(change) } else { other.push(change) }
        }
        previous = Some((field, lines));
    }
    (seam.iter().copied().fold(0.0, f64::max), p99(&other), seam.len())
}

#[test]
fn the_heights_the_core_plays_do_not_jump_where_the_slices_wrap_in_a_looped_bake() {
    let (sequence, mut settings) = synthetic_scene();
    // A small mesh the host player has (64 x 64, K = 64), with the paper's F = 0.3.
    settings.mesh.columns = 64;
    settings.mesh.rows = 64;
    settings.slices.count = 64;
    settings.noise.cutoff = 32.0;
    let (bytes, _) = bake_sequence(&sequence, &looped(&settings, 0.5)).unwrap();
    let (seam, step, wrapping_steps) = played_seam(&bytes);
    let (plain, _) = bake_sequence(&sequence, &wrapped(&settings)).unwrap();
    let (plain_seam, plain_step, plain_wrapping) = played_seam(&plain);
    println!(
        "played, looped: worst change where slices wrap {seam:.1} quanta over {wrapping_steps} steps, \
         p99 elsewhere {step:.1} (ratio {:.3}); unlooped: {plain_seam:.1} over {plain_wrapping} steps, \
         p99 {plain_step:.1} (ratio {:.2})",
        seam / step,
        plain_seam / plain_step
    );
    assert!(wrapping_steps > 0 && plain_wrapping > 0, "the clocks must cross the seam");
    assert!(seam <= step, "looped: {seam} > p99 {step}");
    assert!(plain_seam > plain_step, "unlooped: {plain_seam} <= p99 {plain_step}: the check cannot fail");
}

#[test]
fn a_loop_the_frames_cannot_hold_is_a_typed_error_naming_the_key_and_value() {
    let (sequence, settings) = synthetic_scene();
    // 256 frames allow at most 85 frames of overlap (a third).
    let mut s = looped(&settings, 0.5);
    s.looping = Some(LoopSettings { overlap_s: None, overlap_frames: Some(86) });
    match bake_sequence(&sequence, &s) {
        Err(
            e @ BakeError::Loop(LoopError::OverlapTooLong {
                key: "loop.overlap_frames",
                overlap_frames: 86.0,
                frames: 256,
                max_frames: 85,
                ..
            }),
        ) => {
            let text = e.to_string();
            assert!(
                text.contains("loop.overlap_frames = 86") && text.contains("at most 85 frames"),
                "{text}"
            );
        }
        other => panic!("expected the overlap refused, got {other:?}"),
    }
    s.looping = Some(LoopSettings { overlap_s: None, overlap_frames: Some(85) });
    assert!(bake_sequence(&sequence, &s).is_ok(), "a third exactly is allowed");
    // 2 s at dt = 0.02 s is 100 frames.
    match bake_sequence(&sequence, &looped(&settings, 2.0)) {
        Err(
            e @ BakeError::Loop(LoopError::OverlapTooLong {
                key: "loop.overlap_s",
                overlap_frames: 100.0,
                ..
            }),
        ) => {
            assert!(e.to_string().contains("loop.overlap_s = 2"), "{e}");
        }
        other => panic!("expected the overlap refused, got {other:?}"),
    }
    // More frames than any integer holds: the value as given, and the frames as a float (an
    // `as usize` saturated them to 18446744073709551615).
    match bake_sequence(&sequence, &looped(&settings, 1e300)) {
        Err(e @ BakeError::Loop(LoopError::OverlapTooLong { key: "loop.overlap_s", .. })) => {
            let text = e.to_string();
            assert!(text.contains("loop.overlap_s = 1e300 is out of range: 5"), "{text}");
            assert!(text.contains("e301 frames") && !text.contains("18446744073709551615"), "{text}");
        }
        other => panic!("expected the overlap refused, got {other:?}"),
    }
    // Less than half a frame rounds to none.
    match bake_sequence(&sequence, &looped(&settings, 0.009)) {
        Err(e @ BakeError::Loop(LoopError::OverlapUnderOneFrame { key: "loop.overlap_s", .. })) => {
            assert!(e.to_string().contains("loop.overlap_s = 0.009"), "{e}");
        }
        other => panic!("expected the overlap refused, got {other:?}"),
    }
    // A scene too short to hold any loop.
    let short = FrameSequence { scales: sequence.scales, frames: sequence.frames[..2].to_vec() };
    let mut short_settings = looped(&settings, 0.02);
    short_settings.sampling.speed = Some(1.0);
    match bake_sequence(&short, &short_settings) {
        Err(e @ BakeError::Loop(LoopError::SceneTooShort { frames: 2, needed: MIN_LOOP_FRAMES })) => {
            assert!(e.to_string().contains("2 frames") && e.to_string().contains("at least 3"), "{e}");
        }
        other => panic!("expected the scene refused, got {other:?}"),
    }
    let three = FrameSequence { scales: sequence.scales, frames: sequence.frames[..3].to_vec() };
    let (_, report) = bake_sequence(&three, &short_settings).expect("3 frames hold a one-frame loop");
    assert_eq!(report.frames, 2);
}

#[test]
fn bad_loop_settings_are_refused_by_key_and_value() {
    let wrap = "[sampling]\npolicy = \"wrap\"\n[loop]\n";
    let out_of_range = [
        ("overlap_s = 0.0", "loop.overlap_s", 0.0),
        ("overlap_s = -0.5", "loop.overlap_s", -0.5),
        ("overlap_s = inf", "loop.overlap_s", f64::INFINITY),
    ];
    for (line, key, value) in out_of_range {
        let text = format!("{wrap}{line}");
        match &AnimationSettings::from_toml_str(&text, "anim.toml") {
            Err(e @ AnimationError::OutOfRange(RangeError { key: k, value: v, .. })) => {
                assert_eq!(*k, key, "{text}");
                assert_eq!(*v, Given::Float(value), "{text}");
                assert!(e.to_string().contains(key), "{e}");
            }
            other => panic!("{text}: expected {key} out of range, got {other:?}"),
        }
    }
    // Frame counts stay integers, printed exactly (as a float, i64::MAX showed as
    // 9223372036854775808).
    for value in [0, -3, 30000, i64::MAX, i64::MIN] {
        let text = format!("{wrap}overlap_frames = {value}");
        match &AnimationSettings::from_toml_str(&text, "anim.toml") {
            Err(e @ AnimationError::OutOfRange(RangeError { key: "loop.overlap_frames", value: v, .. })) => {
                assert_eq!(*v, Given::Int(value), "{text}");
                assert!(e.to_string().contains(&format!("loop.overlap_frames = {value} ")), "{e}");
            }
            other => panic!("{text}: expected loop.overlap_frames out of range, got {other:?}"),
        }
    }
    let nan = AnimationSettings::from_toml_str(&format!("{wrap}overlap_s = nan"), "anim.toml");
    assert!(
        matches!(nan, Err(AnimationError::OutOfRange(RangeError { key: "loop.overlap_s", .. }))),
        "{nan:?}"
    );
    match AnimationSettings::from_toml_str(
        &format!("{wrap}overlap_s = 0.5\noverlap_frames = 10"),
        "anim.toml",
    ) {
        Err(e @ AnimationError::Exclusive { key: "loop.overlap_s", other: "loop.overlap_frames" }) => {
            assert!(e.to_string().contains("loop.overlap_frames"), "{e}");
        }
        other => panic!("expected both keys refused, got {other:?}"),
    }
    // [loop] needs wrap: clamp (the default policy) is refused, naming both.
    for text in ["[loop]\noverlap_s = 0.5", "[sampling]\npolicy = \"clamp\"\n[loop]"] {
        match AnimationSettings::from_toml_str(text, "anim.toml") {
            Err(e @ AnimationError::LoopNeedsWrap { policy: "clamp" }) => {
                let message = e.to_string();
                assert!(
                    message.contains("[loop]") && message.contains("sampling.policy = \"clamp\""),
                    "{message}"
                );
            }
            other => panic!("{text}: expected [loop] refused with clamp, got {other:?}"),
        }
    }
    let err = AnimationSettings::from_toml_str(&format!("{wrap}overlap = 0.5"), "anim.toml").unwrap_err();
    assert!(err.to_string().contains("overlap"), "{err}");
    // Accepted: one key, or none (the default 0.5 s).
    let s = AnimationSettings::from_toml_str(&format!("{wrap}overlap_frames = 12"), "anim.toml").unwrap();
    assert_eq!(s.looping, Some(LoopSettings { overlap_s: None, overlap_frames: Some(12) }));
    let s = AnimationSettings::from_toml_str(wrap, "anim.toml").unwrap();
    assert_eq!(s.looping.unwrap().overlap().value(), 0.5);
    assert_eq!(AnimationSettings::from_toml_str("", "anim.toml").unwrap().looping, None);
}

//! `[loop]`: a seamless loop's cross-fade, in seconds or in stored frames.

use super::*;

/// The cross-fade length of the `[loop]` table when neither key is given, seconds.
pub const DEFAULT_OVERLAP_S: f64 = 0.5;

/// The loop table (`[loop]`): present means "bake a seamless loop" (issue 14).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    /// The cross-fade in seconds of simulation, > 0, at most a third of the frames' span
    /// (checked at bake time, when the frames give `dt`); rounded to whole frames. Default
    /// [`DEFAULT_OVERLAP_S`] when `overlap_frames` is not given either.
    pub overlap_s: Option<f64>,
    /// The cross-fade in stored frames, >= 1, at most a third of the frames; instead of
    /// `overlap_s` (giving both is refused). Signed so that a negative value is refused by
    /// name rather than by the TOML parser.
    pub overlap_frames: Option<i64>,
}

/// The cross-fade length as the file gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Overlap {
    /// Seconds (`loop.overlap_s`, or the default).
    Seconds(f64),
    /// Stored frames (`loop.overlap_frames`).
    Frames(u32),
}

impl Overlap {
    /// The key the value came from (the default counts as `loop.overlap_s`).
    pub const fn key(self) -> &'static str {
        match self {
            Overlap::Seconds(_) => "loop.overlap_s",
            Overlap::Frames(_) => "loop.overlap_frames",
        }
    }

    /// The value as given, in its key's unit.
    pub fn value(self) -> f64 {
        match self {
            Overlap::Seconds(s) => s,
            Overlap::Frames(f) => f64::from(f),
        }
    }
}

impl LoopSettings {
    /// The overlap: `overlap_frames`, else `overlap_s`, else [`DEFAULT_OVERLAP_S`]. Only
    /// meaningful after [`AnimationSettings::validate`] (which refuses both, and values <= 0).
    pub fn overlap(&self) -> Overlap {
        match (self.overlap_frames, self.overlap_s) {
            (Some(frames), _) => Overlap::Frames(u32::try_from(frames).unwrap_or(0)),
            (None, Some(seconds)) => Overlap::Seconds(seconds),
            (None, None) => Overlap::Seconds(DEFAULT_OVERLAP_S),
        }
    }

    pub(super) fn validate(&self, policy: FramePolicy) -> Result<(), AnimationError> {
        if self.overlap_s.is_some() && self.overlap_frames.is_some() {
            return Err(AnimationError::Exclusive { key: "loop.overlap_s", other: "loop.overlap_frames" });
        }
        if let Some(s) = self.overlap_s {
            check("loop.overlap_s", s, s > 0.0, "> 0 s, at most a third of the frames' span")?;
        }
        if let Some(f) = self.overlap_frames
            && !(1..=i64::from(MAX_FRAMES / 3)).contains(&f)
        {
            let allowed = format!("1..={} frames, at most a third of the frames", MAX_FRAMES / 3);
            return Err(RangeError::new("loop.overlap_frames", f, allowed).into());
        }
        if policy != FramePolicy::Wrap {
            return Err(AnimationError::LoopNeedsWrap { policy: policy.name() });
        }
        Ok(())
    }
}

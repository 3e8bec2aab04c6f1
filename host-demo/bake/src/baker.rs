//! Baking: frames, animation settings and a noise table into a blob, through the core's emit.
//!
//! The baker chooses the two quantisation scales the format leaves open (and records them in
//! the header): the height quantum, so that the largest surface deviation from the rest level
//! uses 32 000 of the 32 767 available quanta, and the x-weight bits `q_x`, the largest
//! (at most 14, or `filter.max_weight_bits_x`) for which no column's weight sum can exceed
//! 32 767.
//!
//! The scene (`[scene]`, SPEC §7, `docs/decisions.md`) decides the rest:
//!
//! - surge: one noise table, the blob's lengths are the simulated `Lx` and `Lz`;
//! - ripple: one noise table per direction (direction d's white-noise seed is
//!   `noise.seed + d`, [`noise_tables`]), and the blob's lengths are the *output* lengths
//!   `s · Lx × s · Lz` with `s =` [`ripple_scale`] (the profiles are still built over the
//!   simulated `Lx`: each direction's local grid is the simulated one);
//! - whirlpool: one noise table and the per-cell map of [`crate::whirlpool_map`].
//!
//! Constraint (6) and the monotonicity report are checked against every table.
//!
//! With `[loop]` the blob stores a seamless loop of the frames instead of all of them: the
//! end frame and the cross-fade are [`crate::looping`]'s, the profiles are blended here at
//! the integer `(Num, Den)` stage, and the report says what was chosen ([`LoopReport`]).

use std::fmt;

use waveslice_core::blob::{BlobWriter, HeaderFields, Scene, blob_len, ripple_scale};
use waveslice_core::fixed_point::{Q14_ONE, checked_to_q16, fluctuation_to_q14, from_q14, from_q16, to_q16};
use waveslice_core::limits::{
    CLOCK_AND_SPEED_LIMIT, FRAMES_RANGE, MAX_COLUMN_WEIGHT, MAX_FRAMES, MAX_WEIGHT_BITS,
};
use waveslice_core::noise::{Monotonicity, NoiseLookup, to_q14};
use waveslice_core::profile::{ProfileBuilder, columns_in_window};
use waveslice_core::{EmitError, ProfileError};

use crate::animation::{AnimationSettings, FilterSettings};
use crate::fbm::{NoiseError, NoiseTable};
use crate::looping::{
    LoopError, LoopReport, SeamStats, StoredFrame, blend_profiles, picture_period_rows, plan_loop,
    stored_frames,
};
use crate::whirlpool_map::WhirlpoolGeometry;
use waveslice_frames::{FrameScales, SurfaceFrame};
use waveslice_range::RangeError;

/// Quanta the largest surface deviation maps to (of the 32 767 a height may use).
const HEIGHT_QUANTA_USED: f64 = 32000.0;

/// A float64 noise table, row-major `rows × slices`, peak-normalised.
#[derive(Debug, Clone, Copy)]
pub struct NoiseGrid<'a> {
    /// T.
    pub rows: usize,
    /// K.
    pub slices: usize,
    /// `rows · slices` values in [-1, 1].
    pub values: &'a [f64],
}

/// What went wrong while baking.
#[derive(Debug, Clone, PartialEq)]
pub enum BakeError {
    /// A frame's particles could not be profiled.
    Profile {
        /// The frame.
        frame: usize,
        /// Why.
        source: ProfileError,
    },
    /// The core refused the blob.
    Emit(EmitError),
    /// More frames than the format holds, or none.
    FrameCount {
        /// Frames given.
        frames: usize,
    },
    /// Not one noise table per ripple direction (or one for the other scenes).
    NoiseTables {
        /// Tables the scene needs.
        expected: usize,
        /// Tables given.
        got: usize,
    },
    /// A noise table does not have `noise.rows × slices.count` entries.
    NoiseShape {
        /// Entries expected.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// Constraint (6) fails: `F · max|N| > 1` for the actual (quantised) table.
    Constraint6 {
        /// The table (ripple direction) that fails.
        table: usize,
        /// F.
        fluctuation: f64,
        /// max|N| of the table.
        max_abs: f64,
    },
    /// An animation setting is out of range.
    Settings(crate::animation::AnimationError),
    /// The noise settings cannot make a table.
    Noise(crate::fbm::NoiseError),
    /// The core refuses the scene for the frames' lengths ([`waveslice_core::blob::Scene::validate`]):
    /// a ripple whose angles leave too small an output domain.
    Scene(waveslice_core::BlobError),
    /// The frames cannot hold the `[loop]` asked for.
    Loop(LoopError),
    /// A setting that only the frames can check.
    OutOfRange(RangeError),
}

impl fmt::Display for BakeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // The cause follows through `source()` (shown as "frame 3: …" by `{:#}` reporters).
            BakeError::Profile { frame, .. } => write!(f, "frame {frame}"),
            BakeError::Emit(e) => write!(f, "{e}"),
            BakeError::FrameCount { frames } => {
                write!(f, "{frames} frames: a blob holds {FRAMES_RANGE} frames (raise the bake stride)")
            }
            BakeError::NoiseTables { expected, got } => {
                write!(f, "{got} noise tables given, the scene needs {expected} (one per ripple direction)")
            }
            // Named as the animation file's keys: these are settings, not a blob's header.
            BakeError::Scene(waveslice_core::BlobError::OutOfRange { field, found, allowed }) => {
                let (table, key) = match *field {
                    "length_z" => ("mesh.", "length_z"),
                    "length_x" => ("frames.toml ", "length_x"),
                    other => ("scene.", other),
                };
                write!(
                    f,
                    "[scene] settings for these frames: {table}{key} = {found} is out of range (allowed: {allowed})"
                )
            }
            BakeError::Scene(e) => write!(f, "[scene] settings for these frames: {e}"),
            BakeError::NoiseShape { expected, got } => {
                write!(f, "noise table has {got} entries, expected noise.rows x slices.count = {expected}")
            }
            BakeError::Constraint6 { table, fluctuation, max_abs } => write!(
                f,
                "sampling.fluctuation = {fluctuation} times max|N| = {max_abs} of noise table {table} exceeds 1 (constraint 6): lower F"
            ),
            BakeError::OutOfRange(e) => write!(f, "{e}"),
            BakeError::Noise(_) => write!(f, "[noise] settings"),
            BakeError::Settings(e) => write!(f, "{e}"),
            BakeError::Loop(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for BakeError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BakeError::Profile { source, .. } => Some(source),
            BakeError::Noise(e) => Some(e),
            // Shown as themselves (the Display above is theirs): their causes, if any.
            BakeError::Emit(e) => e.source(),
            BakeError::Settings(e) => e.source(),
            BakeError::Scene(_)
            | BakeError::FrameCount { .. }
            | BakeError::NoiseTables { .. }
            | BakeError::NoiseShape { .. }
            | BakeError::Constraint6 { .. }
            | BakeError::Loop(_)
            | BakeError::OutOfRange(_) => None,
        }
    }
}

/// What the baker chose and found, for the user.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeReport {
    /// Metres per height quantum.
    pub height_quantum: f64,
    /// Fractional bits of the x weights.
    pub weight_bits_x: u16,
    /// Whether F keeps the frames monotone, against the stored tables: the worst over a
    /// ripple's tables (largest drop and `max|N|`, monotone and within one row only if every
    /// table is).
    pub monotonicity: Monotonicity,
    /// Frames stored.
    pub frames: usize,
    /// Splash particles stored.
    pub splashes: usize,
    /// Blob bytes.
    pub bytes: usize,
    /// With `[loop]`: the loop chosen, its distance and its seam.
    pub looped: Option<LoopReport>,
}

/// The quantum for the largest surface deviation from the rest level.
fn height_quantum(frames: &[SurfaceFrame], rest_level: f64) -> f64 {
    let deviation = frames
        .iter()
        .flat_map(|f| f.surface.iter())
        .map(|p| (p[1] - rest_level).abs())
        .filter(|d| d.is_finite())
        .fold(0.0f64, f64::max);
    if deviation > 0.0 { deviation / HEIGHT_QUANTA_USED } else { 1e-6 }
}

/// The largest `q <= max_bits` (at most 14) for which every column's weight sum
/// `Σ floor(2^q g + ½)` fits [`MAX_COLUMN_WEIGHT`] (32 767, a signed 16-bit half of the column
/// record): that sum is at most `Σ (2^q g + ½)`, which [`column_bound`] computes.
fn weight_bits(frames: &[SurfaceFrame], columns: usize, length_x: f64, f: &FilterSettings) -> u16 {
    let (sigma, half_window) = (f.sigma, f.window_x / 2.0);
    let cell = length_x / columns as f64;
    (1..=f.max_weight_bits_x.min(MAX_WEIGHT_BITS) as u16)
        .rev()
        .find(|&q| {
            frames.iter().all(|frame| {
                column_bound(frame, columns, cell, sigma, half_window, q) <= MAX_COLUMN_WEIGHT as f64
            })
        })
        .unwrap_or(1)
}

/// `max_n Σ_l (2^q g_x(u_l) + ½)` over the columns of one frame.
fn column_bound(
    frame: &SurfaceFrame,
    columns: usize,
    cell: f64,
    sigma: f64,
    half_window: f64,
    q: u16,
) -> f64 {
    let mut bound = vec![0.0f64; columns];
    for &[x, _] in &frame.surface {
        for (n, u) in columns_in_window(x, cell, half_window, columns) {
            bound[n] += libm::exp(-(u * u) / (2.0 * sigma * sigma)) * (1u32 << q) as f64 + 0.5;
        }
    }
    bound.into_iter().fold(0.0, f64::max)
}

/// Bakes `frames` with `settings` and the float64 `noise` tables into blob bytes: one table
/// per ripple direction (direction d's is `noise[d]`), one for the other scenes.
pub fn bake(
    frames: &[SurfaceFrame],
    scales: &FrameScales,
    settings: &AnimationSettings,
    noise: &[NoiseGrid<'_>],
) -> Result<(Vec<u8>, BakeReport), BakeError> {
    settings.validate().map_err(BakeError::Settings)?;
    if frames.is_empty() || frames.len() > MAX_FRAMES as usize {
        return Err(BakeError::FrameCount { frames: frames.len() });
    }
    let expected = settings.scene.noise_tables() as usize;
    if noise.len() != expected {
        return Err(BakeError::NoiseTables { expected, got: noise.len() });
    }
    let noise_q14 =
        noise.iter().map(|&grid| quantised_noise(settings, grid)).collect::<Result<Vec<_>, _>>()?;
    let speed = checked_speed(settings, scales.dt)?;
    let fluctuation_q14 = checked_fluctuation(settings, &noise_q14)?;
    let local = local_lengths(scales, settings);
    settings.validate_scene_lengths(local.0, local.1).map_err(BakeError::Scene)?;
    let plan = match &settings.looping {
        Some(looping) => Some(plan_loop(frames, scales, settings, looping).map_err(BakeError::Loop)?),
        None => None,
    };
    let stored = stored_frames(frames.len(), plan.as_ref());
    // The blob is made of frames 0..E + L of a loop: they set the quantum and the weight bits.
    let used = frames.get(..plan.map_or(frames.len(), |p| p.used_frames())).unwrap_or(frames);
    let fields = header_fields(used, &stored, scales, settings, speed, fluctuation_q14)?;
    let (bytes, monotonicity, seam) =
        write_blob(frames, &stored, &fields, local, &noise_q14, plan.is_some())?;
    let looped = plan.map(|plan| LoopReport {
        plan,
        frames_given: frames.len(),
        dt: scales.dt,
        seam,
        height_quantum: fields.height_quantum,
        frame_period_rows: plan.end_frame as f64 / from_q16(fields.speed_q16),
        noise_period_rows: fields.noise_rows,
        picture_period_rows: picture_period_rows(fields.noise_rows, fields.speed_q16, fields.frames),
    });
    let report = BakeReport {
        height_quantum: fields.height_quantum,
        weight_bits_x: fields.weight_bits_x,
        monotonicity,
        frames: stored.len(),
        splashes: fields.splash_total as usize,
        bytes: bytes.len(),
        looped,
    };
    Ok((bytes, report))
}

/// The noise table in Q1.14, after checking it has `noise.rows × slices.count` entries.
fn quantised_noise(settings: &AnimationSettings, noise: NoiseGrid<'_>) -> Result<Vec<i16>, BakeError> {
    let (rows, slices) = (settings.noise.rows as usize, settings.slices.count as usize);
    if noise.rows != rows || noise.slices != slices || noise.values.len() != rows * slices {
        return Err(BakeError::NoiseShape { expected: rows * slices, got: noise.values.len() });
    }
    Ok(noise.values.iter().map(|&v| to_q14(v)).collect())
}

/// A in frames per noise row for these frames (the default depends on their `dt`).
fn checked_speed(settings: &AnimationSettings, dt: f64) -> Result<f64, BakeError> {
    let speed = settings.speed(dt);
    // Checked as stored (Q16.16, rounded): a value that rounds to 0 or past the limit is refused.
    if checked_to_q16(speed).is_none_or(|q| q == 0) {
        let allowed = format!(
            ">= 1/65536 and < {CLOCK_AND_SPEED_LIMIT} frames per noise row (Q16.16; the default is 4 / dt)"
        );
        return Err(BakeError::OutOfRange(RangeError::new("sampling.speed", speed, allowed)));
    }
    Ok(speed)
}

/// F in Q2.14, after checking constraint (6) against every quantised table (as the core will).
fn checked_fluctuation(settings: &AnimationSettings, noise_q14: &[Vec<i16>]) -> Result<u16, BakeError> {
    let fluctuation_q14 = fluctuation_to_q14(settings.sampling.fluctuation);
    for (table, values) in noise_q14.iter().enumerate() {
        let max_abs_q14 = values.iter().map(|v| v.unsigned_abs() as u64).max().unwrap_or(0);
        // Constraint (6) in Q28: both factors are Q14.
        if fluctuation_q14 as u64 * max_abs_q14 > (Q14_ONE as u64) << 14 {
            return Err(BakeError::Constraint6 {
                table,
                fluctuation: settings.sampling.fluctuation,
                max_abs: from_q14(max_abs_q14 as i32),
            });
        }
    }
    Ok(fluctuation_q14)
}

/// The simulated domain's lengths `(Lx, Lz)`: each ripple direction's local grid, and the
/// blob's lengths for the other scenes.
fn local_lengths(scales: &FrameScales, settings: &AnimationSettings) -> (f64, f64) {
    (scales.length_x, settings.mesh.length_z.unwrap_or(scales.length_x))
}

/// The blob's lengths: the output domain, `s` times the local grid's for a ripple
/// ([`ripple_scale`]), the local grid's otherwise.
pub fn output_lengths(scene: &Scene, local_x: f64, local_z: f64) -> (f64, f64) {
    match scene {
        Scene::Ripple { .. } => {
            let s = ripple_scale(scene.angles_deg(), local_x, local_z);
            (s * local_x, s * local_z)
        }
        _ => (local_x, local_z),
    }
}

/// The header: the settings in the blob's fixed-point formats, and the two scales the baker
/// chooses from the frames the blob is made of, `used` (height quantum and x-weight bits), for
/// the `stored` frames.
fn header_fields(
    used: &[SurfaceFrame],
    stored: &[StoredFrame],
    scales: &FrameScales,
    settings: &AnimationSettings,
    speed: f64,
    fluctuation_q14: u16,
) -> Result<HeaderFields, BakeError> {
    let f = &settings.filter;
    let columns = settings.mesh.columns as usize;
    let splash_total: usize =
        stored.iter().filter_map(|s| used.get(s.splash_source())).map(|fr| fr.splash.len()).sum();
    let scene = settings.scene.scene();
    let (local_x, local_z) = local_lengths(scales, settings);
    let (length_x, length_z) = output_lengths(&scene, local_x, local_z);
    Ok(HeaderFields {
        columns: columns as u16,
        rows: settings.mesh.rows as u16,
        slices: settings.slices.count as u16,
        noise_rows: settings.noise.rows as u16,
        frames: stored.len() as u32,
        splash_total: u32::try_from(splash_total).map_err(|_| {
            BakeError::OutOfRange(RangeError::new("splash particles", splash_total, "< 2^32"))
        })?,
        inserted: settings.slices.inserted,
        weight_bits_x: weight_bits(used, columns, scales.length_x, f),
        length_x,
        length_z,
        rest_level: scales.rest_level,
        height_quantum: height_quantum(used, scales.rest_level),
        frame_dt: scales.dt,
        sigma_q16: to_q16(f.sigma),
        window_x_q16: to_q16(f.window_x),
        window_z_q16: to_q16(f.window_z),
        speed_q16: to_q16(speed).max(1),
        fluctuation_q14,
        policy: settings.sampling.policy,
        noise_filter: settings.noise.filter,
        noise_seed: settings.noise.seed,
        noise_beta: settings.noise.beta,
        noise_gamma: settings.gamma(),
        noise_cutoff: settings.noise.cutoff,
        scene,
    })
}

/// Emits the blob: noise tables, the whirlpool's map, then each stored frame's profile (a
/// simulation frame's, or the blend of two) and splashes. The profiles are built over the
/// simulated domain `local` (a ripple's local grid; the blob's own lengths otherwise).
/// Returns the bytes, the monotonicity of F against the tables as stored (the worst of
/// them) and, if `measure_seam`, the stored profiles' seam ([`SeamStats`]; NaN otherwise).
fn write_blob(
    frames: &[SurfaceFrame],
    stored: &[StoredFrame],
    fields: &HeaderFields,
    (local_x, local_z): (f64, f64),
    noise_q14: &[Vec<i16>],
    measure_seam: bool,
) -> Result<(Vec<u8>, Monotonicity, SeamStats), BakeError> {
    let mut bytes = vec![0u8; blob_len(fields).map_err(BakeError::Emit)?];
    let local = HeaderFields { length_x: local_x, length_z: local_z, ..*fields };
    let builder = ProfileBuilder::new(&local).map_err(|source| BakeError::Profile { frame: 0, source })?;
    let mut writer = BlobWriter::new(&mut bytes, fields).map_err(BakeError::Emit)?;
    for (d, table) in noise_q14.iter().enumerate() {
        let d = u16::try_from(d).map_err(|_| BakeError::NoiseTables {
            expected: fields.scene.noise_tables() as usize,
            got: noise_q14.len(),
        })?;
        writer.set_noise_table(d, table).map_err(BakeError::Emit)?;
    }
    if let Scene::Whirlpool { spiral_a, spiral_b } = fields.scene {
        let geometry = WhirlpoolGeometry {
            columns: fields.columns,
            rows: fields.rows,
            slices: fields.slices,
            spiral_a,
            spiral_b,
        };
        writer.set_whirlpool_map(&geometry.map()).map_err(BakeError::Emit)?;
    }
    let columns = fields.columns as usize;
    let (mut den, mut num) = (vec![0u16; columns], vec![0i32; columns]);
    let (mut den_in, mut num_in) = (vec![0u16; columns], vec![0i32; columns]);
    let (mut den_out, mut num_out) = (vec![0u16; columns], vec![0i32; columns]);
    let frame_at = |index: usize| frames.get(index).ok_or(BakeError::FrameCount { frames: frames.len() });
    for &entry in stored {
        match entry {
            StoredFrame::Copy(index) => builder
                .build(&frame_at(index)?.surface, &mut den, &mut num)
                .map_err(|source| BakeError::Profile { frame: index, source })?,
            StoredFrame::Blend { outgoing, incoming, weight_q16 } => {
                builder
                    .build(&frame_at(outgoing)?.surface, &mut den_out, &mut num_out)
                    .map_err(|source| BakeError::Profile { frame: outgoing, source })?;
                builder
                    .build(&frame_at(incoming)?.surface, &mut den_in, &mut num_in)
                    .map_err(|source| BakeError::Profile { frame: incoming, source })?;
                // The buffers are all N long, so the blend always succeeds.
                blend_profiles((&den_out, &num_out), (&den_in, &num_in), weight_q16, (&mut den, &mut num));
            }
        }
        let index = entry.splash_source();
        let profile_error = |source| BakeError::Profile { frame: index, source };
        let splashes = frame_at(index)?
            .splash
            .iter()
            .enumerate()
            .map(|(i, &p)| builder.splash(i as u32, p))
            .collect::<Result<Vec<_>, _>>()
            .map_err(profile_error)?;
        writer.push_frame(&den, &num, &splashes).map_err(BakeError::Emit)?;
    }
    let blob = writer.finish().map_err(BakeError::Emit)?;
    let seam = if measure_seam { SeamStats::of(&blob) } else { SeamStats { seam: f64::NAN, p99: f64::NAN } };
    let mut monotonicity =
        Monotonicity { max_drop_q15: 0, max_abs_q14: 0, monotone: true, within_one_row: true };
    for d in 0..fields.scene.noise_tables() {
        let table = blob.noise_table(d).and_then(|v| NoiseLookup::new(v, fields.noise_rows, fields.slices));
        if let Some(m) = table.map(|l| l.monotonicity(fields.fluctuation_q14)) {
            monotonicity = worst(monotonicity, m);
        }
    }
    Ok((bytes, monotonicity, seam))
}

/// The worse of two tables' monotonicity reports.
fn worst(a: Monotonicity, b: Monotonicity) -> Monotonicity {
    Monotonicity {
        max_drop_q15: a.max_drop_q15.max(b.max_drop_q15),
        max_abs_q14: a.max_abs_q14.max(b.max_abs_q14),
        monotone: a.monotone && b.monotone,
        within_one_row: a.within_one_row && b.within_one_row,
    }
}

/// The fBm parameters of an animation's `[noise]` table.
pub fn noise_params(settings: &AnimationSettings) -> crate::fbm::NoiseParams {
    crate::fbm::NoiseParams {
        rows: settings.noise.rows as usize,
        slices: settings.slices.count as usize,
        beta: settings.noise.beta,
        gamma: settings.noise.gamma,
        cutoff: settings.noise.cutoff,
        filter: settings.noise.filter,
        seed: settings.noise.seed,
    }
}

/// The animation's noise tables: one per ripple direction, direction d's white noise seeded
/// with `noise.seed + d` (wrapping), otherwise the one table of `noise.seed`.
pub fn noise_tables(settings: &AnimationSettings) -> Result<Vec<NoiseTable>, NoiseError> {
    let params = noise_params(settings);
    (0..u64::from(settings.scene.noise_tables()))
        .map(|d| {
            crate::fbm::synthesize(&crate::fbm::NoiseParams { seed: params.seed.wrapping_add(d), ..params })
        })
        .collect()
}

/// The baker's views of `tables`.
pub fn noise_grids(tables: &[NoiseTable]) -> Vec<NoiseGrid<'_>> {
    tables.iter().map(|t| NoiseGrid { rows: t.rows, slices: t.slices, values: &t.values }).collect()
}

/// Synthesises the animation's noise tables and bakes the frame sequence with them.
pub fn bake_sequence(
    sequence: &waveslice_frames::FrameSequence,
    settings: &AnimationSettings,
) -> Result<(Vec<u8>, BakeReport), BakeError> {
    let tables = noise_tables(settings).map_err(BakeError::Noise)?;
    bake(&sequence.frames, &sequence.scales, settings, &noise_grids(&tables))
}

/// Writes `bytes` to `path` atomically, never through a planted link: the host crates' one
/// output writer ([`waveslice_files`]), here where the commands have always found it.
pub use waveslice_files::write_atomically;

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn max_weight_bits_x_caps_the_bits_the_baker_picks() {
        let (sequence, mut settings) = crate::presets::synthetic_scene();
        // About 9.4 particles per 3-cell window: 2^12 · 9.4 > 32 767, so 11 bits at most.
        let (_, free) = bake_sequence(&sequence, &settings).unwrap();
        assert_eq!(free.weight_bits_x, 11, "the column weight sum allows 11 bits here");
        settings.filter.max_weight_bits_x = 14;
        assert_eq!(bake_sequence(&sequence, &settings).unwrap().1.weight_bits_x, 11, "a cap above is no-op");
        for cap in [8, 10] {
            settings.filter.max_weight_bits_x = cap;
            let (bytes, report) = bake_sequence(&sequence, &settings).unwrap();
            assert_eq!(report.weight_bits_x as u32, cap);
            let blob = waveslice_core::Blob::new_checked(&bytes[..]).unwrap();
            assert_eq!(blob.fields().weight_bits_x as u32, cap, "the header records the capped bits");
        }
    }

    #[test]
    fn a_profile_error_names_the_frame_and_chains_its_cause() {
        let (mut sequence, settings) = crate::presets::synthetic_scene();
        sequence.frames[2].surface[0][0] = f64::NAN;
        let err = bake_sequence(&sequence, &settings).unwrap_err();
        assert_eq!(err.to_string(), "frame 2");
        let cause = err.source().expect("the profile error is the source");
        assert_eq!(cause.to_string(), ProfileError::NonFinite { particle: 0 }.to_string());
    }
}

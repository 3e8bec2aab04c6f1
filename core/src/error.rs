//! Error types: small, `Copy`, one per operation, each naming what was wrong.
//!
//! The enums are `#[non_exhaustive]` so that a new check can add a variant without a breaking
//! release; callers outside the crate match with a wildcard arm.

use core::fmt;

use crate::fixed_point::Q14_ONE;
use crate::limits::{MAX_COLUMN_WEIGHT, MAX_HEIGHT_QUANTA};

/// A value that was out of range, as found in the input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Found {
    /// An integer field.
    Int(i64),
    /// A floating-point field (metadata such as lengths and scales).
    Float(f64),
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::Int(v) => write!(f, "{v}"),
            // Far from 1, a float prints in scientific notation: `{}` writes 5.36e159 out as a
            // 160-digit number.
            Found::Float(v) if *v != 0.0 && !(1e-4..1e6).contains(&v.abs()) => write!(f, "{v:e}"),
            Found::Float(v) => write!(f, "{v}"),
        }
    }
}

/// Why [`Blob::new_checked`](crate::blob::Blob::new_checked) refused a byte slice.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum BlobError {
    /// The slice ends before the structure it must hold.
    Truncated {
        /// What was being read when the bytes ran out.
        section: &'static str,
        /// Bytes the blob needs up to the end of that section.
        needed: u64,
        /// Bytes there are.
        got: u64,
    },
    /// The header's `total_len` disagrees with the slice length.
    LengthMismatch {
        /// Length the header promises.
        header_says: u64,
        /// Length of the slice.
        got: u64,
    },
    /// The first four bytes are not `WSLB`.
    BadMagic {
        /// The bytes found.
        found: [u8; 4],
    },
    /// A format version this build does not read.
    UnsupportedVersion {
        /// Version in the blob.
        found: u16,
        /// Version this build reads.
        supported: u16,
    },
    /// Section sizes computed from the header's counts overflow 64 bits or the slice.
    CountsOverflow {
        /// The count whose section could not be sized.
        field: &'static str,
    },
    /// A header field outside its allowed range.
    OutOfRange {
        /// Header field name (as in the format table).
        field: &'static str,
        /// The value found.
        found: Found,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The CRC-32 over the content does not match the stored one.
    ChecksumMismatch {
        /// CRC stored in the last four bytes.
        stored: u32,
        /// CRC computed over the content.
        computed: u32,
    },
    /// A noise table entry with `|N| > 1` (Q14 magnitude above 16384).
    NoiseOutOfRange {
        /// Noise row (time).
        row: u16,
        /// Noise column (slice).
        slice: u16,
        /// The Q14 value found.
        found: i16,
    },
    /// A profile column record out of range: `Den` above `MAX_COLUMN_WEIGHT`, a height beyond
    /// `MAX_HEIGHT_QUANTA`, or a height in a column without weight.
    ProfileOutOfRange {
        /// The frame.
        frame: u32,
        /// The mesh column.
        column: u16,
    },
    /// The splash index of a frame goes backwards or past the splash total.
    BadSplashIndex {
        /// Frame whose index entry is wrong.
        frame: u32,
    },
    /// The scene block after the header does not hold a valid scene of the header's
    /// `scene_kind` (a surging blob relabelled a ripple reads its noise as a scene block).
    SceneBlockMismatch {
        /// The header's `scene_kind`.
        scene_kind: u16,
        /// The block's field that is wrong.
        field: &'static str,
        /// Its value.
        found: Found,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// `total_len` agrees with the blob's length, but the sections the header's counts and
    /// `scene_kind` imply do not fill it.
    SectionsMismatch {
        /// The header's `scene_kind`.
        scene_kind: u16,
        /// Bytes the sections of that kind and those counts take.
        sections_len: u64,
        /// Bytes of the blob (and its `total_len`).
        got: u64,
        /// The other scene kind whose sections would fill the blob exactly, if one does.
        sized_for: Option<u16>,
    },
    /// A whirlpool map entry that is neither a point of the parameter plane nor the
    /// outside-the-annulus mark.
    MapEntryOutOfRange {
        /// The output cell's row.
        row: u32,
        /// The output cell's column.
        column: u32,
        /// The entry's column coordinate, Q16.16.
        x_q16: u32,
        /// The entry's slice coordinate, Q16.16.
        slice_q16: u32,
        /// N: column coordinates must be at most `N − 1`.
        columns: u16,
        /// K: slice coordinates must be below `K`.
        slices: u16,
    },
}

/// The name of scene kind `code` as the header stores it.
const fn kind_name(code: u16) -> &'static str {
    match code {
        0 => "surge",
        1 => "ripple",
        2 => "whirlpool",
        _ => "unknown",
    }
}

impl fmt::Display for BlobError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            BlobError::Truncated { section, needed, got } => {
                write!(f, "blob truncated in the {section}: needs {needed} bytes, got {got}")
            }
            BlobError::LengthMismatch { header_says, got } => {
                write!(f, "blob length {got} bytes disagrees with the header's total_len {header_says}")
            }
            BlobError::BadMagic { found } => {
                write!(f, "not a waveslice blob: magic {found:02x?}, expected \"WSLB\"")
            }
            BlobError::UnsupportedVersion { found, supported } => write!(
                f,
                "blob format version {found} is not supported (this build reads version {supported}; \
                 re-bake the scene with this build)"
            ),
            BlobError::CountsOverflow { field } => {
                write!(f, "header count {field} makes the blob larger than addressable")
            }
            BlobError::OutOfRange { field, found, allowed } => {
                write!(f, "header field {field} = {found} is out of range (allowed: {allowed})")
            }
            BlobError::ChecksumMismatch { stored, computed } => write!(
                f,
                "blob CRC-32 mismatch: stored {stored:#010x}, computed {computed:#010x} (corrupted blob)"
            ),
            BlobError::NoiseOutOfRange { row, slice, found } => write!(
                f,
                "noise table entry (row {row}, slice {slice}) = {found} exceeds |N| <= 1 (Q14: {Q14_ONE})"
            ),
            BlobError::ProfileOutOfRange { frame, column } => write!(
                f,
                "profile of frame {frame}, column {column}: Den above {MAX_COLUMN_WEIGHT}, a mean height beyond \
                 {MAX_HEIGHT_QUANTA} quanta, or a height without weight"
            ),
            BlobError::BadSplashIndex { frame } => {
                write!(f, "splash index of frame {frame} decreases or passes splash_total")
            }
            BlobError::SceneBlockMismatch { scene_kind, field, found, allowed } => {
                let name = kind_name(scene_kind);
                write!(
                    f,
                    "scene_kind = {scene_kind} ({name}), but the scene block after the header does not hold a \
                     {name}'s parameters: its {field} = {found} (allowed: {allowed}); the scene kind does not \
                     match the block (corrupted blob)"
                )
            }
            BlobError::SectionsMismatch { scene_kind, sections_len, got, sized_for } => {
                let name = kind_name(scene_kind);
                match sized_for {
                    Some(other) => write!(
                        f,
                        "scene_kind = {scene_kind} ({name}), but the blob's {got} bytes are sized for a {} scene \
                         (kind {other}) with its scene block: the scene kind does not match the block (corrupted blob)",
                        kind_name(other)
                    ),
                    None => write!(
                        f,
                        "the header's counts and scene_kind = {scene_kind} ({name}) make a blob of {sections_len} \
                         bytes, but the blob and its total_len are {got}: a count or the scene kind is corrupted"
                    ),
                }
            }
            BlobError::MapEntryOutOfRange { row, column, x_q16, slice_q16, columns, slices } => write!(
                f,
                "whirlpool map entry of output cell (row {row}, column {column}) = (column {}, slice {}) \
                 (Q16.16 {x_q16}, {slice_q16}) is out of range (allowed: column <= {}, slice < {slices}, or \
                 both {} outside the annulus)",
                Found::Float(x_q16 as f64 / 65_536.0),
                Found::Float(slice_q16 as f64 / 65_536.0),
                columns.saturating_sub(1),
                u32::MAX
            ),
        }
    }
}

impl core::error::Error for BlobError {}

/// Why an [`Surge`](crate::Surge) could not be built from a blob and settings.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SettingsError {
    /// A const-generic size of the animator disagrees with the blob.
    SizeMismatch {
        /// `"columns"` or `"slices"`.
        what: &'static str,
        /// Size in the blob.
        blob: u32,
        /// Size of the animator type.
        animator: u32,
    },
    /// A setting outside its allowed range.
    OutOfRange {
        /// Setting name (as in the animation file).
        field: &'static str,
        /// The value found.
        found: Found,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// Constraint (6) `F · max|N| <= 1` fails for this table.
    FluctuationTooLarge {
        /// `F · max|N|` in Q28 (1.0 = 2^28).
        f_times_max_q28: u64,
    },
    /// The z kernel of the window needs more entries than the animator holds.
    KernelTooLarge {
        /// Entries needed: `2 * floor(window_z * K / gcd(M, K)) + 1`.
        needed: u32,
        /// [`KERNEL_CAPACITY`](crate::KERNEL_CAPACITY).
        capacity: u32,
    },
    /// The blob animates another scene than the animator type was built for.
    SceneMismatch {
        /// The blob's scene (`"surge"`, `"ripple"`, `"whirlpool"`).
        blob: &'static str,
        /// The animator's.
        animator: &'static str,
    },
    /// A const-generic capacity of a ripple animator is too small for the blob.
    CapacityTooSmall {
        /// `"directions"` (D) or `"ring rows"` (R).
        what: &'static str,
        /// What the blob needs.
        needed: u32,
        /// What the animator type holds.
        capacity: u32,
    },
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SettingsError::SizeMismatch { what, blob, animator } => {
                write!(f, "the blob has {blob} {what} but the animator type was built for {animator}")
            }
            SettingsError::OutOfRange { field, found, allowed } => {
                write!(f, "setting {field} = {found} is out of range (allowed: {allowed})")
            }
            SettingsError::FluctuationTooLarge { f_times_max_q28 } => write!(
                f,
                "fluctuation F times max|N| = {:.6} violates constraint (6) F*|N| <= 1",
                f_times_max_q28 as f64 / (1u64 << 28) as f64
            ),
            SettingsError::KernelTooLarge { needed, capacity } => write!(
                f,
                "the z window needs a {needed}-entry kernel but the animator holds {capacity}: \
                 choose M and K with a larger common divisor or a narrower window_z"
            ),
            SettingsError::SceneMismatch { blob, animator } => {
                write!(f, "the blob animates a {blob} scene but this is a {animator} animator")
            }
            SettingsError::CapacityTooSmall { what, needed, capacity } => {
                write!(f, "the blob needs {needed} {what} but the animator type holds {capacity}")
            }
        }
    }
}

impl core::error::Error for SettingsError {}

/// Why [`BlobWriter`](crate::blob::BlobWriter) refused to emit.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum EmitError {
    /// The output buffer is not exactly [`blob_len`](crate::blob::blob_len) bytes.
    BufferSize {
        /// Bytes needed.
        needed: u64,
        /// Bytes given.
        got: u64,
    },
    /// The header description is invalid (the same checks `parse` applies).
    Header(BlobError),
    /// A slice handed to the writer has the wrong length.
    WrongLength {
        /// Which input.
        what: &'static str,
        /// Length expected.
        expected: u32,
        /// Length given.
        got: u32,
    },
    /// More frames or splash particles pushed than the header declares.
    TooMany {
        /// `"frames"` or `"splash particles"`.
        what: &'static str,
        /// What the header declares.
        declared: u32,
    },
    /// `finish` was called before every declared frame or splash was pushed.
    Incomplete {
        /// `"frames"` or `"splash particles"`.
        what: &'static str,
        /// What the header declares.
        declared: u32,
        /// What was pushed.
        pushed: u32,
    },
    /// A profile column the format cannot hold: `Den` above `MAX_COLUMN_WEIGHT`, or
    /// `|Num| > 32767 · Den` (not a mean of heights).
    ProfileColumn {
        /// The frame being pushed.
        frame: u32,
        /// The mesh column.
        column: u32,
        /// Its `Den`.
        den: u16,
    },
}

impl fmt::Display for EmitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            EmitError::BufferSize { needed, got } => {
                write!(f, "blob buffer is {got} bytes, the header needs exactly {needed}")
            }
            EmitError::Header(e) => write!(f, "invalid blob header: {e}"),
            EmitError::WrongLength { what, expected, got } => {
                write!(f, "{what} has {got} entries, expected {expected}")
            }
            EmitError::TooMany { what, declared } => {
                write!(f, "more {what} pushed than the {declared} the header declares")
            }
            EmitError::Incomplete { what, declared, pushed } => {
                write!(f, "only {pushed} of the {declared} declared {what} were pushed")
            }
            EmitError::ProfileColumn { frame, column, den } => write!(
                f,
                "frame {frame}, column {column}: Den = {den} above {MAX_COLUMN_WEIGHT}, or a Num that is not \
                 a mean of heights within {MAX_HEIGHT_QUANTA} quanta"
            ),
        }
    }
}

impl core::error::Error for EmitError {}

/// Why a frame's particles could not be turned into a column profile at bake time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ProfileError {
    /// A particle coordinate is NaN or infinite.
    NonFinite {
        /// Index of the particle in the frame.
        particle: u32,
    },
    /// A particle lies outside `0 <= x <= length_x`.
    OutsideDomain {
        /// Index of the particle in the frame.
        particle: u32,
        /// Its x in m.
        x: f64,
    },
    /// A height does not fit the blob's height quantum: `|y - rest| / quantum > 32767`.
    HeightOutOfRange {
        /// Index of the particle in the frame.
        particle: u32,
        /// Its y in m.
        y: f64,
    },
    /// A column's weight sum exceeds [`MAX_COLUMN_WEIGHT`] (32767) at the chosen weight bits:
    /// too many surface particles in its x window.
    DenominatorOverflow {
        /// The mesh column.
        column: u32,
        /// The x-weight bits the sum was formed at (1 is the fewest the format has).
        weight_bits: u32,
    },
    /// A splash particle's value does not fit its `i32` record at the blob's height quantum.
    SplashOutOfRange {
        /// Index of the splash particle in the frame.
        particle: u32,
        /// `"x"`, `"y"`, `"vx"` or `"vy"`.
        field: &'static str,
        /// The value, m (`x`, `y`) or m/s (`vx`, `vy`).
        value: f64,
        /// The largest magnitude the record holds in the same unit (`y` from the rest level).
        limit: f64,
    },
    /// The profiler's parameters are out of range.
    BadParameters {
        /// Which one.
        field: &'static str,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ProfileError::NonFinite { particle } => {
                write!(f, "particle {particle} has a non-finite coordinate")
            }
            ProfileError::OutsideDomain { particle, x } => {
                write!(f, "particle {particle} at x = {x} m lies outside the domain [0, length_x]")
            }
            ProfileError::HeightOutOfRange { particle, y } => write!(
                f,
                "particle {particle} at y = {y} m is beyond {MAX_HEIGHT_QUANTA} height quanta from the rest level"
            ),
            ProfileError::DenominatorOverflow { column, weight_bits: 1 } => write!(
                f,
                "too many particles per column: the surface particles in column {column}'s x window weigh more \
                 than {MAX_COLUMN_WEIGHT} even at the fewest weight bits (1); thin the particles, or use more \
                 mesh columns or a narrower x window"
            ),
            ProfileError::DenominatorOverflow { column, weight_bits } => write!(
                f,
                "too many particles per column: the surface particles in column {column}'s x window weigh more \
                 than {MAX_COLUMN_WEIGHT} at {weight_bits} weight bits; use fewer weight bits or fewer particles"
            ),
            ProfileError::SplashOutOfRange { particle, field, value, limit } => {
                let (unit, from) = match field {
                    "vx" | "vy" => (" m/s", ""),
                    "y" => (" m", " from the rest level"),
                    _ => (" m", ""),
                };
                write!(
                    f,
                    "splash particle {particle}: {field} = {}{unit} does not fit the blob's splash record \
                     (allowed: |{field}| <= {limit:.3e}{unit}{from}, {} height quanta)",
                    Found::Float(value),
                    i32::MAX
                )
            }
            ProfileError::BadParameters { field, allowed } => {
                write!(f, "profiler parameter {field} out of range (allowed: {allowed})")
            }
        }
    }
}

impl core::error::Error for ProfileError {}

/// Why an [`ArtificialSplashes`](crate::splashes::ArtificialSplashes) store could not be built.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SplashError {
    /// The const-generic capacity is 0: the store could never hold a particle.
    ZeroCapacity,
    /// A splash setting outside its allowed range.
    OutOfRange {
        /// Setting name (as in [`SplashSettings`](crate::splashes::SplashSettings)).
        field: &'static str,
        /// The value found.
        found: Found,
        /// The allowed range, in words.
        allowed: &'static str,
    },
}

impl fmt::Display for SplashError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SplashError::ZeroCapacity => {
                write!(f, "an artificial splash store of capacity 0 cannot hold any particle")
            }
            SplashError::OutOfRange { field, found, allowed } => {
                write!(f, "splash setting {field} = {found} is out of range (allowed: {allowed})")
            }
        }
    }
}

impl core::error::Error for SplashError {}

/// A name that is not one of a named enum's (such as [`FramePolicy`](crate::FramePolicy)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named, e.g. `"noise filter"`.
    pub what: &'static str,
    /// The names accepted.
    pub allowed: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "not a {}: expected one of ", self.what)?;
        for (i, name) in self.allowed.iter().enumerate() {
            let separator = if i == 0 { "" } else { ", " };
            write!(f, "{separator}{name}")?;
        }
        Ok(())
    }
}

impl core::error::Error for UnknownName {}

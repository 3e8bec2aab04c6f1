//! The fixed 128-byte header, its validation and the section layout derived from it.

use zerocopy::little_endian::{F64, U16, U32, U64};
use zerocopy::{FromBytes, Immutable, IntoBytes, KnownLayout, Unaligned};

use core::fmt;
use core::str::FromStr;

use super::scene::{SCENE_BLOCK_LEN, Scene};
use crate::error::{BlobError, Found, UnknownName};
use crate::fixed_point::{Q14_ONE, Q16_ONE};
use crate::limits::{
    COLUMNS_RANGE, FRAME_DT_RANGE, FRAMES_RANGE, HEIGHT_QUANTUM_RANGE, LENGTH_RANGE, LEVEL_RANGE,
    MAX_COLUMNS, MAX_FRAME_DT_S, MAX_FRAMES, MAX_HEIGHT_QUANTUM_M, MAX_LENGTH_M, MAX_LEVEL_M, MAX_NOISE_ROWS,
    MAX_ROWS, MAX_SLICES, MAX_WEIGHT_BITS, MAX_WINDOW_CELLS, NOISE_ROWS_RANGE, ROWS_RANGE, SLICES_RANGE,
    WEIGHT_BITS_RANGE, WINDOW_Q16_RANGE,
};

/// The four bytes every blob starts with.
pub const MAGIC: [u8; 4] = *b"WSLB";
/// The format version this build reads and writes, for every scene: version 3 stores each
/// profile column as one 4-byte record (the column's mean height and its weight `Den`);
/// versions 1 and 2 (three 16-bit planes per profile) are refused with
/// [`BlobError::UnsupportedVersion`]: re-bake them.
pub const FORMAT_VERSION: u16 = 3;
/// Header size in bytes.
pub const HEADER_LEN: u16 = 128;

/// Bytes of one profile column record: the mean height `h` (`i16`) and `Den` (`u16`).
pub(crate) const COLUMN_RECORD_LEN: u64 = 4;
/// Bytes of one splash record: four `i32`.
pub(crate) const SPLASH_RECORD_LEN: u64 = 16;
/// Bytes of the trailing CRC.
pub(crate) const CRC_LEN: u64 = 4;

/// The header exactly as stored (see the format table in [`crate::blob`]).
#[derive(Debug, Clone, Copy, FromBytes, IntoBytes, KnownLayout, Immutable, Unaligned)]
#[repr(C)]
pub struct Header {
    pub(crate) magic: [u8; 4],
    pub(crate) version: U16,
    pub(crate) header_len: U16,
    pub(crate) total_len: U32,
    pub(crate) columns: U16,
    pub(crate) rows: U16,
    pub(crate) slices: U16,
    pub(crate) noise_rows: U16,
    pub(crate) frames: U32,
    pub(crate) splash_total: U32,
    pub(crate) flags: U16,
    pub(crate) weight_bits_x: U16,
    pub(crate) length_x: F64,
    pub(crate) length_z: F64,
    pub(crate) rest_level: F64,
    pub(crate) height_quantum: F64,
    pub(crate) frame_dt: F64,
    pub(crate) sigma: U32,
    pub(crate) window_x: U32,
    pub(crate) window_z: U32,
    pub(crate) speed: U32,
    pub(crate) fluctuation: U16,
    pub(crate) policy: U16,
    pub(crate) noise_filter: U16,
    /// The scene kind ([`Scene::code`]): 0 surge, 1 ripple, 2 whirlpool.
    pub(crate) scene_kind: U16,
    pub(crate) noise_seed: U64,
    pub(crate) noise_beta: F64,
    pub(crate) noise_gamma: F64,
    pub(crate) noise_cutoff: F64,
}

const _: () = assert!(core::mem::size_of::<Header>() == HEADER_LEN as usize);

/// What happens when a slice's frame index leaves `[0, S − 1]` (SPEC §5).
///
/// Named `"clamp"` and `"wrap"` in animation files and on the command line ([`Self::name`],
/// [`FromStr`], and serde with the `serde` feature).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum FramePolicy {
    /// Clamp to the first or last frame (the default: simulations rarely loop).
    #[default]
    Clamp,
    /// Wrap modulo S (for periodic simulation data).
    Wrap,
}

impl FramePolicy {
    /// Every policy, in the order [`Self::NAMES`] lists them.
    pub const ALL: [FramePolicy; 2] = [FramePolicy::Clamp, FramePolicy::Wrap];
    /// The accepted names, for help texts and "expected one of" messages.
    pub const NAMES: [&'static str; 2] = [FramePolicy::Clamp.name(), FramePolicy::Wrap.name()];

    /// The policy's name in animation files.
    pub const fn name(self) -> &'static str {
        match self {
            FramePolicy::Clamp => "clamp",
            FramePolicy::Wrap => "wrap",
        }
    }

    /// The policy's code in the header: 0 clamp, 1 wrap.
    pub const fn code(self) -> u16 {
        match self {
            FramePolicy::Clamp => 0,
            FramePolicy::Wrap => 1,
        }
    }

    /// The policy of a header code ([`Self::code`]), `None` for any other value.
    pub const fn from_code(code: u16) -> Option<FramePolicy> {
        match code {
            0 => Some(FramePolicy::Clamp),
            1 => Some(FramePolicy::Wrap),
            _ => None,
        }
    }
}

/// Which side of the cut-off the fBm table kept (metadata: the table is already filtered).
///
/// Named `"lpf"`, `"hpf"` and `"none"` in animation files and on the command line
/// ([`Self::name`], [`FromStr`], and serde with the `serde` feature). The variants are
/// declared in that order, which serde's "expected one of" message follows; the header codes
/// are assigned explicitly (0 none, 1 low-pass, 2 high-pass), not by declaration order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NoiseFilter {
    /// Low-pass: `f <= fc` kept (the paper's Table 4).
    #[cfg_attr(feature = "serde", serde(rename = "lpf"))]
    LowPass,
    /// High-pass: `f > fc` kept.
    #[cfg_attr(feature = "serde", serde(rename = "hpf"))]
    HighPass,
    /// No filter: every frequency but DC kept.
    #[cfg_attr(feature = "serde", serde(rename = "none"))]
    None,
}

impl NoiseFilter {
    /// Every filter, in the order [`Self::NAMES`] lists them.
    pub const ALL: [NoiseFilter; 3] = [NoiseFilter::LowPass, NoiseFilter::HighPass, NoiseFilter::None];
    /// The accepted names, for help texts and "expected one of" messages.
    pub const NAMES: [&'static str; 3] =
        [NoiseFilter::LowPass.name(), NoiseFilter::HighPass.name(), NoiseFilter::None.name()];

    /// The filter's name in animation files.
    pub const fn name(self) -> &'static str {
        match self {
            NoiseFilter::LowPass => "lpf",
            NoiseFilter::HighPass => "hpf",
            NoiseFilter::None => "none",
        }
    }
}

/// Parses a name of [`FramePolicy::NAMES`] or [`NoiseFilter::NAMES`] (exact, lowercase).
fn parse_name<T: Copy>(
    s: &str,
    all: &[T],
    name: fn(T) -> &'static str,
    what: &'static str,
    allowed: &'static [&'static str],
) -> Result<T, UnknownName> {
    all.iter().copied().find(|&v| name(v) == s).ok_or(UnknownName { what, allowed })
}

impl FromStr for FramePolicy {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, UnknownName> {
        parse_name(s, &Self::ALL, Self::name, "frame policy", &Self::NAMES)
    }
}

impl FromStr for NoiseFilter {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, UnknownName> {
        parse_name(s, &Self::ALL, Self::name, "noise filter", &Self::NAMES)
    }
}

impl fmt::Display for FramePolicy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for NoiseFilter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The header's fields as plain values, for writing a blob (and for tests).
///
/// Fixed-point fields are raw integers in the formats of [`crate::fixed_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeaderFields {
    /// Mesh columns N (along x), 1..=4096.
    pub columns: u16,
    /// Default mesh rows M (along z), 1..=4096.
    pub rows: u16,
    /// Real slices K, 1..=8192.
    pub slices: u16,
    /// Noise table rows T, 1..=4096.
    pub noise_rows: u16,
    /// Stored frames S, 1..=65535.
    pub frames: u32,
    /// Splash particles over all frames.
    pub splash_total: u32,
    /// Whether inserted slices (κ = k + ½) take part in the reconstruction.
    pub inserted: bool,
    /// Fractional bits of the x weights, 1..=14.
    pub weight_bits_x: u16,
    /// Domain length along x, m.
    pub length_x: f64,
    /// Domain length along z, m.
    pub length_z: f64,
    /// Still-water height, m.
    pub rest_level: f64,
    /// Metres per height quantum.
    pub height_quantum: f64,
    /// Seconds between stored frames.
    pub frame_dt: f64,
    /// σ in cells, Q16.16.
    pub sigma_q16: u32,
    /// Full x window in cells, Q16.16.
    pub window_x_q16: u32,
    /// Full z window in cells, Q16.16.
    pub window_z_q16: u32,
    /// Default speed A in frames per noise row, Q16.16.
    pub speed_q16: u32,
    /// Default fluctuation F, Q2.14.
    pub fluctuation_q14: u16,
    /// Default frame policy.
    pub policy: FramePolicy,
    /// Noise filter (metadata).
    pub noise_filter: NoiseFilter,
    /// White-noise seed (metadata).
    pub noise_seed: u64,
    /// β (metadata).
    pub noise_beta: f64,
    /// γ (metadata).
    pub noise_gamma: f64,
    /// Cut-off c (metadata).
    pub noise_cutoff: f64,
    /// The flow this blob animates and its parameters.
    pub scene: Scene,
}

/// Byte offsets of every section, derived from the header's counts with checked arithmetic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Start of the noise tables.
    pub noise: u64,
    /// Noise tables (one per ripple direction, otherwise one), `T · K` entries each.
    pub noise_tables: u16,
    /// Start of the whirlpool's per-cell map (equal to `profiles` for other scenes).
    pub map: u64,
    /// Start of the profiles.
    pub profiles: u64,
    /// Bytes per frame profile (`4 N`: one column record per column).
    pub profile_len: u64,
    /// Start of the splash index.
    pub splash_index: u64,
    /// Start of the splash records.
    pub splashes: u64,
    /// Start of the CRC.
    pub crc: u64,
    /// Whole blob.
    pub total: u64,
}

impl Layout {
    /// Section offsets for the given counts; `CountsOverflow` names the count that overflows.
    pub fn of(fields: &HeaderFields) -> Result<Layout, BlobError> {
        let HeaderFields { columns, rows, slices, noise_rows, frames, splash_total, .. } = *fields;
        let overflow = |field| BlobError::CountsOverflow { field };
        let scene_block = if fields.scene == Scene::Surge { 0 } else { SCENE_BLOCK_LEN as u64 };
        let noise = HEADER_LEN as u64 + scene_block;
        let noise_tables = fields.scene.noise_tables();
        let noise_len = 2 * noise_rows as u64 * slices as u64 * noise_tables as u64;
        let map = noise + noise_len;
        let map_len = match fields.scene {
            Scene::Whirlpool { .. } => 8 * columns as u64 * rows as u64,
            _ => 0,
        };
        let profiles = map + map_len;
        let profile_len = COLUMN_RECORD_LEN * columns as u64;
        let profiles_len = profile_len.checked_mul(frames as u64).ok_or(overflow("frames"))?;
        let splash_index = profiles.checked_add(profiles_len).ok_or(overflow("frames"))?;
        let index_len = 4 * (frames as u64 + 1);
        let splashes = splash_index + index_len;
        let splashes_len = SPLASH_RECORD_LEN * splash_total as u64;
        let crc = splashes + splashes_len;
        let total = crc + CRC_LEN;
        if total > u32::MAX as u64 {
            return Err(overflow(if splashes_len > profiles_len { "splash_total" } else { "frames" }));
        }
        Ok(Layout { noise, noise_tables, map, profiles, profile_len, splash_index, splashes, crc, total })
    }
}

fn out_of_range(field: &'static str, found: Found, allowed: &'static str) -> BlobError {
    BlobError::OutOfRange { field, found, allowed }
}

fn check_int(
    field: &'static str,
    value: u64,
    min: u64,
    max: u64,
    allowed: &'static str,
) -> Result<(), BlobError> {
    if value < min || value > max {
        return Err(out_of_range(field, Found::Int(value as i64), allowed));
    }
    Ok(())
}

/// `value` in `(0, max]`; `allowed` says so with the unit.
fn check_positive_up_to(
    field: &'static str,
    value: f64,
    max: f64,
    allowed: &'static str,
) -> Result<(), BlobError> {
    // Written so that NaN fails too.
    if !(value > 0.0 && value <= max) {
        return Err(out_of_range(field, Found::Float(value), allowed));
    }
    Ok(())
}

impl HeaderFields {
    /// Checks every range that does not need the rest of the blob.
    pub fn validate(&self) -> Result<(), BlobError> {
        check_int("columns", self.columns as u64, 1, MAX_COLUMNS as u64, COLUMNS_RANGE)?;
        check_int("rows", self.rows as u64, 1, MAX_ROWS as u64, ROWS_RANGE)?;
        check_int("slices", self.slices as u64, 1, MAX_SLICES as u64, SLICES_RANGE)?;
        check_int("noise_rows", self.noise_rows as u64, 1, MAX_NOISE_ROWS as u64, NOISE_ROWS_RANGE)?;
        check_int("frames", self.frames as u64, 1, MAX_FRAMES as u64, FRAMES_RANGE)?;
        check_int("weight_bits_x", self.weight_bits_x as u64, 1, MAX_WEIGHT_BITS as u64, WEIGHT_BITS_RANGE)?;
        // Physical plausibility (`limits::MAX_LENGTH_M` and its neighbours): every product a
        // host forms from these stays finite.
        check_positive_up_to("length_x", self.length_x, MAX_LENGTH_M, LENGTH_RANGE)?;
        check_positive_up_to("length_z", self.length_z, MAX_LENGTH_M, LENGTH_RANGE)?;
        // `is_finite` first: NaN compares false with everything.
        if !self.rest_level.is_finite() || self.rest_level.abs() > MAX_LEVEL_M {
            return Err(out_of_range("rest_level", Found::Float(self.rest_level), LEVEL_RANGE));
        }
        check_positive_up_to(
            "height_quantum",
            self.height_quantum,
            MAX_HEIGHT_QUANTUM_M,
            HEIGHT_QUANTUM_RANGE,
        )?;
        check_positive_up_to("frame_dt", self.frame_dt, MAX_FRAME_DT_S, FRAME_DT_RANGE)?;
        check_int("sigma", self.sigma_q16 as u64, 1, u32::MAX as u64, "> 0 cells (Q16.16)")?;
        let (min_window_q16, max_window_q16) = (Q16_ONE as u64, MAX_WINDOW_CELLS as u64 * Q16_ONE as u64);
        check_int("window_x", self.window_x_q16 as u64, min_window_q16, max_window_q16, WINDOW_Q16_RANGE)?;
        check_int("window_z", self.window_z_q16 as u64, min_window_q16, max_window_q16, WINDOW_Q16_RANGE)?;
        check_int("speed", self.speed_q16 as u64, 1, u32::MAX as u64, "> 0 frames per noise row (Q16.16)")?;
        check_int("fluctuation", self.fluctuation_q14 as u64, 0, Q14_ONE as u64, "0..=1 (Q2.14: 0..=16384)")?;
        for (field, v) in [
            ("noise_beta", self.noise_beta),
            ("noise_gamma", self.noise_gamma),
            ("noise_cutoff", self.noise_cutoff),
        ] {
            if !v.is_finite() {
                return Err(out_of_range(field, Found::Float(v), "finite"));
            }
        }
        self.scene.validate(self.length_x, self.length_z)?;
        Layout::of(self).map(|_| ())
    }

    /// The layout of a blob with these counts.
    pub fn layout(&self) -> Result<Layout, BlobError> {
        Layout::of(self)
    }

    /// The format version a blob with these fields is written as ([`FORMAT_VERSION`] for
    /// every scene).
    pub fn version(&self) -> u16 {
        FORMAT_VERSION
    }

    /// The stored header for these fields (`total_len` from the layout).
    pub(crate) fn encode(&self) -> Result<Header, BlobError> {
        self.validate()?;
        let layout = self.layout()?;
        Ok(Header {
            magic: MAGIC,
            version: self.version().into(),
            header_len: HEADER_LEN.into(),
            total_len: (layout.total as u32).into(),
            columns: self.columns.into(),
            rows: self.rows.into(),
            slices: self.slices.into(),
            noise_rows: self.noise_rows.into(),
            frames: self.frames.into(),
            splash_total: self.splash_total.into(),
            flags: (self.inserted as u16).into(),
            weight_bits_x: self.weight_bits_x.into(),
            length_x: self.length_x.into(),
            length_z: self.length_z.into(),
            rest_level: self.rest_level.into(),
            height_quantum: self.height_quantum.into(),
            frame_dt: self.frame_dt.into(),
            sigma: self.sigma_q16.into(),
            window_x: self.window_x_q16.into(),
            window_z: self.window_z_q16.into(),
            speed: self.speed_q16.into(),
            fluctuation: self.fluctuation_q14.into(),
            policy: self.policy.code().into(),
            noise_filter: match self.noise_filter {
                NoiseFilter::None => 0,
                NoiseFilter::LowPass => 1,
                NoiseFilter::HighPass => 2,
            }
            .into(),
            scene_kind: self.scene.code().into(),
            noise_seed: self.noise_seed.into(),
            noise_beta: self.noise_beta.into(),
            noise_gamma: self.noise_gamma.into(),
            noise_cutoff: self.noise_cutoff.into(),
        })
    }
}

impl Header {
    /// Decodes the stored header into plain fields, checking the enums, flags and reserved bits.
    ///
    /// `scene` is the scene the block after the header describes, or [`Scene::Surge`] (no
    /// block) when `scene_kind` is 0.
    pub(crate) fn fields(&self, scene: Scene) -> Result<HeaderFields, BlobError> {
        let flags = self.flags.get();
        if flags & !1 != 0 {
            return Err(out_of_range("flags", Found::Int(flags as i64), "bit 0 only"));
        }
        if self.scene_kind.get() != scene.code() {
            let allowed = "0 (surge, no scene block), 1 (ripple) or 2 (whirlpool)";
            return Err(out_of_range("scene_kind", Found::Int(self.scene_kind.get() as i64), allowed));
        }
        let Some(policy) = FramePolicy::from_code(self.policy.get()) else {
            let found = Found::Int(self.policy.get() as i64);
            return Err(out_of_range("policy", found, "0 (clamp) or 1 (wrap)"));
        };
        let noise_filter = match self.noise_filter.get() {
            0 => NoiseFilter::None,
            1 => NoiseFilter::LowPass,
            2 => NoiseFilter::HighPass,
            v => return Err(out_of_range("noise_filter", Found::Int(v as i64), "0, 1 or 2")),
        };
        let fields = HeaderFields {
            columns: self.columns.get(),
            rows: self.rows.get(),
            slices: self.slices.get(),
            noise_rows: self.noise_rows.get(),
            frames: self.frames.get(),
            splash_total: self.splash_total.get(),
            inserted: flags & 1 == 1,
            weight_bits_x: self.weight_bits_x.get(),
            length_x: self.length_x.get(),
            length_z: self.length_z.get(),
            rest_level: self.rest_level.get(),
            height_quantum: self.height_quantum.get(),
            frame_dt: self.frame_dt.get(),
            sigma_q16: self.sigma.get(),
            window_x_q16: self.window_x.get(),
            window_z_q16: self.window_z.get(),
            speed_q16: self.speed.get(),
            fluctuation_q14: self.fluctuation.get(),
            policy,
            noise_filter,
            noise_seed: self.noise_seed.get(),
            noise_beta: self.noise_beta.get(),
            noise_gamma: self.noise_gamma.get(),
            noise_cutoff: self.noise_cutoff.get(),
            scene,
        };
        fields.validate()?;
        Ok(fields)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::string::ToString;

    use super::*;

    #[test]
    fn every_name_parses_back_to_its_variant_and_nothing_else_parses() {
        for policy in FramePolicy::ALL {
            assert_eq!(policy.name().parse(), Ok(policy));
        }
        for filter in NoiseFilter::ALL {
            assert_eq!(filter.name().parse(), Ok(filter));
        }
        let err = "LPF".parse::<NoiseFilter>().unwrap_err();
        assert_eq!(err.to_string(), "not a noise filter: expected one of lpf, hpf, none");
        assert!("".parse::<FramePolicy>().is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_uses_the_same_names() {
        use serde::Deserialize;
        use serde::de::IntoDeserializer;
        use serde::de::value::{Error, StrDeserializer};
        for policy in FramePolicy::ALL {
            let name: StrDeserializer<'_, Error> = policy.name().into_deserializer();
            assert_eq!(FramePolicy::deserialize(name).ok(), Some(policy));
        }
        for filter in NoiseFilter::ALL {
            let name: StrDeserializer<'_, Error> = filter.name().into_deserializer();
            assert_eq!(NoiseFilter::deserialize(name).ok(), Some(filter));
        }
    }
}

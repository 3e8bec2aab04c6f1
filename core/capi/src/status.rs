//! Status codes, what went wrong in words, and the one error type the handles record.
//!
//! Every function of the API returns a [`WavesliceStatus`]. A handle also records its last
//! failure whole ([`Failure`]: the core's own error value, or the API's check that refused a
//! pointer or a length), so that `waveslice_*_last_error_message` writes the core's message
//! text with the values it found; [`waveslice_error_message`] gives a fixed text per code.

use core::ffi::c_char;
use core::fmt;

use waveslice_core::disturbance::{LayerError, MotionError, SourceError, TickError};
use waveslice_core::{BlobError, QueryError, RowOutOfRange, SettingsError, SplashError};

/// What a call did: `WAVESLICE_STATUS_OK` (0) or why it failed.
///
/// The codes are stable: new ones are added, none is renumbered. A code the core adds in a
/// later release that this build does not name maps to the `…_INVALID` code of its group.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WavesliceStatus {
    /// Success.
    Ok = 0,
    /// A pointer argument that must not be NULL was NULL.
    NullPointer = 1,
    /// A caller's buffer holds fewer entries than the call writes or reads.
    BufferTooShort = 2,
    /// A pointer is not aligned for its type.
    Misaligned = 3,
    /// The storage size passed to an open call is not the size of the handle's storage
    /// type in this library's header (the header and the library were built for other sizes).
    StorageSize = 4,
    /// The handle's storage was not opened (or was opened as another kind of handle, or its
    /// open call failed).
    NotOpen = 5,
    /// Two buffers of one call overlap (an output buffer and the handle's storage or the blob).
    Overlap = 6,
    /// The blob ends before the structure it must hold.
    BlobTruncated = 10,
    /// The blob's length disagrees with its header's `total_len`.
    BlobLengthMismatch = 11,
    /// The bytes are not a waveslice blob (no `WSLB` magic).
    BlobBadMagic = 12,
    /// A blob format version this library does not read.
    BlobUnsupportedVersion = 13,
    /// The blob's counts make it larger than addressable.
    BlobCountsOverflow = 14,
    /// A blob header field is out of range.
    BlobOutOfRange = 15,
    /// The blob's CRC-32 does not match its content.
    BlobChecksumMismatch = 16,
    /// A noise table entry exceeds |N| <= 1.
    BlobNoiseOutOfRange = 17,
    /// A profile column record is out of range.
    BlobProfileOutOfRange = 18,
    /// A splash index goes backwards or past the splash total.
    BlobBadSplashIndex = 19,
    /// The blob was refused for a reason this build has no code for.
    BlobInvalid = 20,
    /// The blob's columns, rows or slices are not the handle's sizes.
    SizeMismatch = 30,
    /// A setting (F, A, the policy) is out of range.
    SettingOutOfRange = 31,
    /// F times max|N| exceeds 1 (constraint 6).
    FluctuationTooLarge = 32,
    /// The z window needs a larger kernel than the core holds.
    KernelTooLarge = 33,
    /// The blob animates another scene than the handle's.
    SceneMismatch = 34,
    /// The blob needs more ripple directions or ring rows than the handle holds.
    CapacityTooSmall = 35,
    /// The settings were refused for a reason this build has no code for.
    SettingsInvalid = 36,
    /// A mesh row past the mesh.
    RowOutOfRange = 40,
    /// A query point outside the mesh.
    OutsideMesh = 41,
    /// An artificial splash store of capacity 0.
    SplashZeroCapacity = 50,
    /// An artificial splash setting is out of range.
    SplashSettingOutOfRange = 51,
    /// The splash settings were refused for a reason this build has no code for.
    SplashInvalid = 52,
    /// The mesh is not a power-of-two multiple (1..=64) of the disturbance grid.
    DisturbanceGrid = 60,
    /// The scene's depth (rest_level), a length or the tick's duration is not positive.
    DisturbanceScale = 61,
    /// The disturbance layer's Courant number exceeds its bound 1, or rounds to 0.
    DisturbanceCourant = 62,
    /// The disturbance layer's damping is out of range.
    DisturbanceDamping = 63,
    /// A disturbance source's centre is outside the mesh.
    SourceOutsideMesh = 64,
    /// A disturbance source's radius is out of range.
    SourceRadius = 65,
    /// A disturbance source's strength is out of range.
    SourceStrength = 66,
    /// A moving source's velocity exceeds one grid cell per tick.
    SourceVelocity = 67,
    /// A moving-source slot past the layer's slots.
    SourceSlot = 68,
    /// A velocity asked for at tick 0 (it differences against the tick before).
    FirstTick = 69,
    /// A footprint half-size out of range.
    FootprintOutOfRange = 70,
    /// A tick whose τ is past the clock's range.
    TickOutOfRange = 71,
    /// The disturbance layer refused an input for a reason this build has no code for.
    DisturbanceInvalid = 72,
}

/// Every code, in declaration order (for the message lookup and the tests).
pub(crate) const ALL_STATUSES: [WavesliceStatus; 43] = {
    use WavesliceStatus::*;
    [
        Ok,
        NullPointer,
        BufferTooShort,
        Misaligned,
        StorageSize,
        NotOpen,
        Overlap,
        BlobTruncated,
        BlobLengthMismatch,
        BlobBadMagic,
        BlobUnsupportedVersion,
        BlobCountsOverflow,
        BlobOutOfRange,
        BlobChecksumMismatch,
        BlobNoiseOutOfRange,
        BlobProfileOutOfRange,
        BlobBadSplashIndex,
        BlobInvalid,
        SizeMismatch,
        SettingOutOfRange,
        FluctuationTooLarge,
        KernelTooLarge,
        SceneMismatch,
        CapacityTooSmall,
        SettingsInvalid,
        RowOutOfRange,
        OutsideMesh,
        SplashZeroCapacity,
        SplashSettingOutOfRange,
        SplashInvalid,
        DisturbanceGrid,
        DisturbanceScale,
        DisturbanceCourant,
        DisturbanceDamping,
        SourceOutsideMesh,
        SourceRadius,
        SourceStrength,
        SourceVelocity,
        SourceSlot,
        FirstTick,
        FootprintOutOfRange,
        TickOutOfRange,
        DisturbanceInvalid,
    ]
};

impl WavesliceStatus {
    /// The fixed text of this code (NUL-terminated, static).
    pub const fn message(self) -> &'static core::ffi::CStr {
        use WavesliceStatus::*;
        match self {
            Ok => c"success",
            NullPointer => c"a pointer argument that must not be NULL is NULL",
            BufferTooShort => c"a buffer holds fewer entries than the call needs",
            Misaligned => c"a pointer is not aligned for its type",
            StorageSize => {
                c"the storage size is not the size of the handle's storage type in this library's \
                header (header and library built for other sizes)"
            }
            NotOpen => c"the handle's storage was not opened as this kind of handle, or its open call failed",
            Overlap => c"two buffers of the call overlap",
            BlobTruncated => c"blob truncated",
            BlobLengthMismatch => c"blob length disagrees with the header's total_len",
            BlobBadMagic => c"not a waveslice blob (magic is not \"WSLB\")",
            BlobUnsupportedVersion => {
                c"blob format version not supported (re-bake the scene with this build)"
            }
            BlobCountsOverflow => c"a header count makes the blob larger than addressable",
            BlobOutOfRange => c"a blob header field is out of range",
            BlobChecksumMismatch => c"blob CRC-32 mismatch (corrupted blob)",
            BlobNoiseOutOfRange => c"a noise table entry exceeds |N| <= 1",
            BlobProfileOutOfRange => c"a profile column record is out of range",
            BlobBadSplashIndex => c"a frame's splash index decreases or passes splash_total",
            BlobInvalid => c"the blob is invalid",
            SizeMismatch => c"the blob's columns, rows or slices are not the sizes the handle was built for",
            SettingOutOfRange => c"a setting is out of range",
            FluctuationTooLarge => c"fluctuation F times max|N| violates constraint (6) F*|N| <= 1",
            KernelTooLarge => c"the z window needs a larger kernel than the animator holds",
            SceneMismatch => c"the blob animates another scene than this handle's",
            CapacityTooSmall => c"the blob needs more ripple directions or ring rows than the handle holds",
            SettingsInvalid => c"the settings are invalid",
            RowOutOfRange => c"mesh row does not exist",
            OutsideMesh => c"point is outside the mesh",
            SplashZeroCapacity => c"an artificial splash store of capacity 0 cannot hold any particle",
            SplashSettingOutOfRange => c"a splash setting is out of range",
            SplashInvalid => c"the splash settings are invalid",
            DisturbanceGrid => c"the mesh is not a power-of-two multiple (1..=64) of the disturbance grid",
            DisturbanceScale => c"the scene's depth (rest_level), a length or the tick's duration is not positive",
            DisturbanceCourant => {
                c"the disturbance layer's Courant number exceeds its bound 1 (or rounds to 0): change the tick"
            }
            DisturbanceDamping => c"the disturbance layer's damping is out of range (0..=4096, Q0.16 per tick)",
            SourceOutsideMesh => c"a disturbance source's centre is outside the mesh",
            SourceRadius => c"a disturbance source's radius is out of range",
            SourceStrength => c"a disturbance source's strength is out of range",
            SourceVelocity => c"a moving source's velocity exceeds one grid cell per tick",
            SourceSlot => c"a moving-source slot past the layer's slots",
            FirstTick => c"a velocity at tick 0 (it differences against the tick before)",
            FootprintOutOfRange => c"a footprint half-size is out of range",
            TickOutOfRange => c"a tick is past the clock's range",
            DisturbanceInvalid => c"the disturbance layer refused the input",
        }
    }
}

/// The fixed text of status `code`, NUL-terminated and static (never NULL; a code this
/// library does not know gives a text saying so). The failure a handle recorded, with the
/// values it found, is in `waveslice_*_last_error_message`.
#[unsafe(no_mangle)]
pub extern "C" fn waveslice_error_message(code: i32) -> *const c_char {
    let known = ALL_STATUSES.iter().find(|s| **s as i32 == code);
    known.map_or(c"unknown waveslice status code", |s| s.message()).as_ptr()
}

/// A check of the API itself failed: a pointer or a length the caller passed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ApiError {
    /// `argument` was NULL.
    NullPointer {
        /// The parameter's name in the header.
        argument: &'static str,
    },
    /// `argument` holds `got` entries, the call needs `needed`.
    BufferTooShort {
        /// The parameter's name in the header.
        argument: &'static str,
        /// Entries the call needs.
        needed: usize,
        /// Entries the caller said the buffer holds.
        got: usize,
    },
    /// `argument` is at an address that is not a multiple of `align`.
    Misaligned {
        /// The parameter's name in the header.
        argument: &'static str,
        /// The alignment its type needs.
        align: usize,
    },
    /// An open call's storage size is not the size of the storage type.
    StorageSize {
        /// `sizeof` the storage type in this library's header.
        needed: usize,
        /// The size passed.
        got: usize,
    },
    /// The storage was not opened as this kind of handle.
    NotOpen {
        /// The kind: `"surge"`, `"ripple"`, `"whirlpool"` or `"splashes"`.
        kind: &'static str,
    },
    /// Two buffers of a call overlap.
    Overlap {
        /// One parameter's name.
        first: &'static str,
        /// The other's.
        second: &'static str,
    },
}

impl fmt::Display for ApiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ApiError::NullPointer { argument } => write!(f, "argument {argument} is NULL"),
            ApiError::BufferTooShort { argument, needed, got } => {
                write!(f, "argument {argument} holds {got} entries, the call needs at least {needed}")
            }
            ApiError::Misaligned { argument, align } => {
                write!(f, "argument {argument} is not aligned to {align} bytes")
            }
            ApiError::StorageSize { needed, got } => write!(
                f,
                "storage_size is {got} bytes, this library's storage type is {needed} (build the C code \
                 against the header of the library it links)"
            ),
            ApiError::NotOpen { kind } => write!(
                f,
                "the storage was not opened as a {kind} handle (open it with waveslice_{kind}_open, which \
                 must have returned WAVESLICE_STATUS_OK)"
            ),
            ApiError::Overlap { first, second } => write!(f, "arguments {first} and {second} overlap"),
        }
    }
}

/// Why a call failed, whole: the core's error value, or the API's own check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The API refused a pointer or a length.
    Api(ApiError),
    /// The core refused the blob.
    Blob(BlobError),
    /// The core refused the settings or the sizes.
    Settings(SettingsError),
    /// A row past the mesh.
    Row(RowOutOfRange),
    /// A point outside the mesh.
    Query(QueryError),
    /// The core refused the splash settings.
    Splash(SplashError),
    /// The core refused to build a disturbance layer.
    Layer(LayerError),
    /// The core refused a disturbance source.
    Source(SourceError),
    /// A motion query failed (other than a point outside the mesh).
    Motion(MotionError),
    /// A tick past the clock's range.
    Tick(TickError),
}

impl Failure {
    /// The status code of this failure.
    pub fn status(&self) -> WavesliceStatus {
        use WavesliceStatus as S;
        match *self {
            Failure::Api(e) => match e {
                ApiError::NullPointer { .. } => S::NullPointer,
                ApiError::BufferTooShort { .. } => S::BufferTooShort,
                ApiError::Misaligned { .. } => S::Misaligned,
                ApiError::StorageSize { .. } => S::StorageSize,
                ApiError::NotOpen { .. } => S::NotOpen,
                ApiError::Overlap { .. } => S::Overlap,
            },
            Failure::Blob(e) => match e {
                BlobError::Truncated { .. } => S::BlobTruncated,
                BlobError::LengthMismatch { .. } => S::BlobLengthMismatch,
                BlobError::BadMagic { .. } => S::BlobBadMagic,
                BlobError::UnsupportedVersion { .. } => S::BlobUnsupportedVersion,
                BlobError::CountsOverflow { .. } => S::BlobCountsOverflow,
                BlobError::OutOfRange { .. } => S::BlobOutOfRange,
                BlobError::ChecksumMismatch { .. } => S::BlobChecksumMismatch,
                BlobError::NoiseOutOfRange { .. } => S::BlobNoiseOutOfRange,
                BlobError::ProfileOutOfRange { .. } => S::BlobProfileOutOfRange,
                BlobError::BadSplashIndex { .. } => S::BlobBadSplashIndex,
                _ => S::BlobInvalid,
            },
            Failure::Settings(e) => match e {
                SettingsError::SizeMismatch { .. } => S::SizeMismatch,
                SettingsError::OutOfRange { .. } => S::SettingOutOfRange,
                SettingsError::FluctuationTooLarge { .. } => S::FluctuationTooLarge,
                SettingsError::KernelTooLarge { .. } => S::KernelTooLarge,
                SettingsError::SceneMismatch { .. } => S::SceneMismatch,
                SettingsError::CapacityTooSmall { .. } => S::CapacityTooSmall,
                _ => S::SettingsInvalid,
            },
            Failure::Row(_) => S::RowOutOfRange,
            Failure::Query(_) => S::OutsideMesh,
            Failure::Splash(e) => match e {
                SplashError::ZeroCapacity => S::SplashZeroCapacity,
                SplashError::OutOfRange { .. } => S::SplashSettingOutOfRange,
                _ => S::SplashInvalid,
            },
            Failure::Layer(e) => match e {
                LayerError::GridRatio { .. } => S::DisturbanceGrid,
                LayerError::Depth { .. } | LayerError::Scale { .. } => S::DisturbanceScale,
                LayerError::Courant { .. } | LayerError::CourantRoundsToZero { .. } => S::DisturbanceCourant,
                LayerError::Damping { .. } => S::DisturbanceDamping,
            },
            Failure::Source(e) => match e {
                SourceError::OutsideMesh { .. } => S::SourceOutsideMesh,
                SourceError::Radius { .. } => S::SourceRadius,
                SourceError::Strength { .. } => S::SourceStrength,
                SourceError::Velocity { .. } => S::SourceVelocity,
                SourceError::Slot { .. } => S::SourceSlot,
            },
            Failure::Motion(e) => match e {
                MotionError::Query(_) => S::OutsideMesh,
                MotionError::FirstTick => S::FirstTick,
                MotionError::Footprint { .. } => S::FootprintOutOfRange,
                MotionError::Tick(_) => S::TickOutOfRange,
            },
            Failure::Tick(_) => S::TickOutOfRange,
        }
    }
}

impl fmt::Display for Failure {
    /// The core's message for the core's errors, the API's for its own checks.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Api(e) => e.fmt(f),
            Failure::Blob(e) => e.fmt(f),
            Failure::Settings(e) => e.fmt(f),
            Failure::Row(e) => e.fmt(f),
            Failure::Query(e) => e.fmt(f),
            Failure::Splash(e) => e.fmt(f),
            Failure::Layer(e) => e.fmt(f),
            Failure::Source(e) => e.fmt(f),
            Failure::Motion(e) => e.fmt(f),
            Failure::Tick(e) => e.fmt(f),
        }
    }
}

impl From<ApiError> for Failure {
    fn from(e: ApiError) -> Failure {
        Failure::Api(e)
    }
}
impl From<BlobError> for Failure {
    fn from(e: BlobError) -> Failure {
        Failure::Blob(e)
    }
}
impl From<SettingsError> for Failure {
    fn from(e: SettingsError) -> Failure {
        Failure::Settings(e)
    }
}
impl From<RowOutOfRange> for Failure {
    fn from(e: RowOutOfRange) -> Failure {
        Failure::Row(e)
    }
}
impl From<QueryError> for Failure {
    fn from(e: QueryError) -> Failure {
        Failure::Query(e)
    }
}
impl From<LayerError> for Failure {
    fn from(e: LayerError) -> Failure {
        Failure::Layer(e)
    }
}
impl From<SourceError> for Failure {
    fn from(e: SourceError) -> Failure {
        Failure::Source(e)
    }
}
impl From<TickError> for Failure {
    fn from(e: TickError) -> Failure {
        Failure::Tick(e)
    }
}
impl From<SplashError> for Failure {
    fn from(e: SplashError) -> Failure {
        Failure::Splash(e)
    }
}

/// A [`fmt::Write`] into a caller's byte buffer that keeps the text NUL-terminated, cuts it
/// at a character boundary when the buffer is full, and counts the bytes the whole text needs.
#[derive(Debug)]
pub(crate) struct TextBuffer<'b> {
    buf: &'b mut [u8],
    /// Bytes written (without the NUL).
    written: usize,
    /// Bytes the whole text needs (without the NUL).
    pub(crate) needed: usize,
}

impl<'b> TextBuffer<'b> {
    /// A writer into `buf` (which may be empty: then it only counts).
    pub(crate) fn new(buf: &'b mut [u8]) -> TextBuffer<'b> {
        if let Some(first) = buf.first_mut() {
            *first = 0;
        }
        TextBuffer { buf, written: 0, needed: 0 }
    }
}

impl fmt::Write for TextBuffer<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.needed = self.needed.saturating_add(s.len());
        // Room for the text, less the NUL; a full buffer keeps only whole characters.
        let room = self.buf.len().saturating_sub(1).saturating_sub(self.written);
        let mut take = s.len().min(room);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        let bytes = s.as_bytes().get(..take).unwrap_or(&[]);
        if let Some(dst) = self.buf.get_mut(self.written..self.written + take) {
            dst.copy_from_slice(bytes);
            self.written += take;
        }
        if let Some(nul) = self.buf.get_mut(self.written) {
            *nul = 0;
        }
        Ok(())
    }
}

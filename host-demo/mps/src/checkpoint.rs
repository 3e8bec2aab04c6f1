//! The checkpoint file of a run: the whole simulation state and the frames so far, so that a
//! resumed run gives the same frames as an uninterrupted one.
//!
//! Layout (integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `WSMPSCKP` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 32 | SHA-256 of the scene text (a checkpoint resumes only its own scene) |
//! | 8 | payload length `n` |
//! | `n` | payload: step count, counters, inflow state, particles, frames, fluid counts |
//! | 4 | CRC-32 (ISO-HDLC) of everything before it |
//!
//! One list of fields per record drives both the writer and the reader (the `fields!` macro
//! below), so the two cannot drift apart; the CRC covers the header too, so a flipped bit
//! anywhere is refused instead of resuming into a different state. Version 1, written before
//! the format had a version or a CRC, started with the magic `WSMPSCK1` and is refused by
//! name. Files are written to a temporary file and renamed over the old one, so a run killed
//! while writing leaves the previous checkpoint or the new one, never half of one.

use std::borrow::Cow;
use std::fmt;
use std::path::Path;

use waveslice_frames::SurfaceFrame;

use super::boundaries::InflowState;
use super::counters::Counters;
use super::io_error::IoError;
use super::particles::{Kind, Particles};

/// First bytes of a checkpoint file.
pub const MAGIC: [u8; 8] = *b"WSMPSCKP";

/// The format version this build writes and reads.
pub const FORMAT_VERSION: u32 = 2;

/// Magic of format version 1 (no version field, no CRC).
const VERSION_1_MAGIC: [u8; 8] = *b"WSMPSCK1";

/// Magic, version, scene digest and payload length.
const HEADER_LEN: usize = 8 + 4 + 32 + 8;

const CRC_LEN: usize = 4;

const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// Why a checkpoint could not be written or resumed from.
#[derive(Debug, Clone, PartialEq)]
pub enum CheckpointError {
    /// Reading, writing or renaming the file failed.
    Io(IoError),
    /// The file does not start with [`MAGIC`].
    NotACheckpoint,
    /// A format version this build does not read.
    UnsupportedVersion {
        /// The version in the file.
        found: u32,
    },
    /// The file ends before the header does.
    ShorterThanHeader {
        /// Bytes in the file.
        length: usize,
    },
    /// The file is not as long as its header says (truncated, or the length is corrupt).
    LengthMismatch {
        /// Bytes in the file.
        length: usize,
        /// Bytes the header announces.
        expected: u64,
    },
    /// The CRC does not match the contents: the file is corrupt.
    CrcMismatch {
        /// The CRC stored in the file.
        stored: u32,
        /// The CRC of the contents.
        computed: u32,
    },
    /// The checkpoint was written by a run of a different scene text.
    OtherScene,
    /// The payload passed the CRC but does not decode (a writer of the same version that
    /// disagrees with this reader).
    Malformed,
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckpointError::Io(e) => write!(f, "{e}"),
            CheckpointError::NotACheckpoint => write!(f, "not a waveslice MPS checkpoint"),
            CheckpointError::UnsupportedVersion { found } => {
                write!(f, "checkpoint format version {found}, this build reads version {FORMAT_VERSION}")
            }
            CheckpointError::ShorterThanHeader { length } => write!(
                f,
                "truncated: {length} bytes, fewer than the {} of an empty checkpoint",
                HEADER_LEN + CRC_LEN
            ),
            CheckpointError::LengthMismatch { length, expected } => {
                if (*length as u64) < *expected {
                    write!(f, "truncated: {length} of the {expected} bytes its header announces")
                } else {
                    write!(f, "corrupt: {length} bytes where its header announces {expected}")
                }
            }
            CheckpointError::CrcMismatch { stored, computed } => write!(
                f,
                "corrupt: CRC-32 {computed:08x} of the contents does not match the stored {stored:08x}"
            ),
            CheckpointError::OtherScene => write!(
                f,
                "it was written by a bake of a different scene text (the scene file changed since that \
                 bake was interrupted)"
            ),
            CheckpointError::Malformed => {
                write!(f, "the contents pass the CRC but do not decode (written by an incompatible build)")
            }
        }
    }
}

impl std::error::Error for CheckpointError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CheckpointError::Io(e) => Some(e),
            _ => None,
        }
    }
}

impl From<std::io::Error> for CheckpointError {
    fn from(e: std::io::Error) -> Self {
        CheckpointError::Io(e.into())
    }
}

/// Everything a run keeps besides the simulation state: the frames so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Record {
    /// Frames at steps 0, stride, 2·stride, …
    pub(crate) frames: Vec<SurfaceFrame>,
    /// Fluid particles at each stored frame.
    pub(crate) fluid_counts: Vec<u64>,
}

/// What a checkpoint holds. The particles and the record are borrowed when writing and
/// owned when read back.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct State<'a> {
    /// Steps finished.
    pub(crate) steps_done: u64,
    /// Running totals.
    pub(crate) counters: Counters,
    /// Inflow state of a ripple scene.
    pub(crate) inflow: InflowState,
    /// All particles, in their current order.
    pub(crate) particles: Cow<'a, Particles>,
    /// The frames so far.
    pub(crate) record: Cow<'a, Record>,
}

/// A part of the payload that can write itself and read itself back.
trait Field: Sized {
    fn put(&self, out: &mut Vec<u8>);
    /// None when the input ends early or holds a value that is not a `Self`.
    fn get(input: &mut Input<'_>) -> Option<Self>;
}

/// The unread rest of a payload.
struct Input<'a> {
    bytes: &'a [u8],
}

impl Input<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.bytes.split_first_chunk::<N>()?;
        self.bytes = rest;
        Some(*head)
    }
}

impl Field for u64 {
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        input.take().map(u64::from_le_bytes)
    }
}

impl Field for f64 {
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        input.take().map(f64::from_le_bytes)
    }
}

impl Field for Kind {
    fn put(&self, out: &mut Vec<u8>) {
        out.push(self.to_byte());
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        Kind::from_byte(input.take::<1>()?[0])
    }
}

impl<const N: usize> Field for [f64; N] {
    fn put(&self, out: &mut Vec<u8>) {
        self.iter().for_each(|v| v.put(out));
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        let mut array = [0.0; N];
        for v in &mut array {
            *v = f64::get(input)?;
        }
        Some(array)
    }
}

/// A length, then the elements.
impl<T: Field> Field for Vec<T> {
    fn put(&self, out: &mut Vec<u8>) {
        (self.len() as u64).put(out);
        self.iter().for_each(|v| v.put(out));
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        let n = usize::try_from(u64::get(input)?).ok()?;
        // Every element takes at least a byte: refuse a length the input cannot hold before
        // allocating for it.
        if n > input.bytes.len() {
            return None;
        }
        (0..n).map(|_| T::get(input)).collect()
    }
}

impl<T: Field + Clone> Field for Cow<'_, T> {
    fn put(&self, out: &mut Vec<u8>) {
        self.as_ref().put(out);
    }
    fn get(input: &mut Input<'_>) -> Option<Self> {
        T::get(input).map(Cow::Owned)
    }
}

/// Implements [`Field`] for a struct from one list of its fields: `put` writes them and
/// `get` reads them in the order listed (a struct expression evaluates its fields in the
/// order written). The struct expression must name every field, so a field added to the
/// struct but not to the list does not compile. The optional `where` predicate refuses a
/// decoded value whose parts disagree.
macro_rules! fields {
    ($ty:ty { $($field:ident),+ $(,)? } $(where $consistent:expr)?) => {
        impl Field for $ty {
            fn put(&self, out: &mut Vec<u8>) {
                $( self.$field.put(out); )+
            }
            fn get(input: &mut Input<'_>) -> Option<Self> {
                let value = Self { $( $field: Field::get(input)?, )+ };
                $( if !($consistent)(&value) { return None; } )?
                Some(value)
            }
        }
    };
}

fields!(Counters { collisions, escapes, ppe_iterations, max_courant, substeps });
fields!(InflowState { rear_x, reservoir, removed, added });
fields!(Particles { kind, position, velocity, pressure } where |p: &Particles| {
    let n = p.kind.len();
    p.position.len() == n && p.velocity.len() == n && p.pressure.len() == n
});
fields!(SurfaceFrame { surface, splash });
fields!(Record { frames, fluid_counts } where |r: &Record| r.frames.len() == r.fluid_counts.len());
fields!(State<'_> { steps_done, counters, inflow, particles, record });

/// The bytes of a checkpoint of `state` for the scene with SHA-256 `scene_digest`.
pub(crate) fn encode(scene_digest: &[u8; 32], state: &State<'_>) -> Vec<u8> {
    let mut payload = Vec::new();
    state.put(&mut payload);
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len() + CRC_LEN);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(scene_digest);
    (payload.len() as u64).put(&mut out);
    out.extend_from_slice(&payload);
    let crc = CRC32.checksum(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Reads back what [`encode`] wrote, refusing anything else.
pub(crate) fn decode(bytes: &[u8], scene_digest: &[u8; 32]) -> Result<State<'static>, CheckpointError> {
    let magic = &bytes[..bytes.len().min(MAGIC.len())];
    if magic == VERSION_1_MAGIC {
        return Err(CheckpointError::UnsupportedVersion { found: 1 });
    }
    if !MAGIC.starts_with(magic) {
        return Err(CheckpointError::NotACheckpoint);
    }
    if bytes.len() < HEADER_LEN + CRC_LEN {
        return Err(CheckpointError::ShorterThanHeader { length: bytes.len() });
    }
    let mut header = Input { bytes: &bytes[MAGIC.len()..HEADER_LEN] };
    let version = u32::from_le_bytes(header.take().ok_or(CheckpointError::Malformed)?);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::UnsupportedVersion { found: version });
    }
    let digest: [u8; 32] = header.take().ok_or(CheckpointError::Malformed)?;
    let payload_len = u64::get(&mut header).ok_or(CheckpointError::Malformed)?;
    let expected = payload_len.saturating_add((HEADER_LEN + CRC_LEN) as u64);
    if bytes.len() as u64 != expected {
        return Err(CheckpointError::LengthMismatch { length: bytes.len(), expected });
    }
    let (contents, crc) = bytes.split_at(bytes.len() - CRC_LEN);
    let stored = u32::from_le_bytes(crc.try_into().map_err(|_| CheckpointError::Malformed)?);
    let computed = CRC32.checksum(contents);
    if stored != computed {
        return Err(CheckpointError::CrcMismatch { stored, computed });
    }
    if digest != *scene_digest {
        return Err(CheckpointError::OtherScene);
    }
    let mut payload = Input { bytes: &contents[HEADER_LEN..] };
    let state = State::get(&mut payload).ok_or(CheckpointError::Malformed)?;
    if payload.bytes.is_empty() { Ok(state) } else { Err(CheckpointError::Malformed) }
}

/// Writes the checkpoint atomically, under a random temporary name that a planted link cannot
/// redirect ([`waveslice_files::write_atomically`]), synced, then renamed over `path`.
///
/// # Errors
/// [`CheckpointError::Io`].
pub(crate) fn write(path: &Path, scene_digest: &[u8; 32], state: &State<'_>) -> Result<(), CheckpointError> {
    waveslice_files::write_atomically(path, &encode(scene_digest, state))?;
    Ok(())
}

impl CheckpointError {
    /// Whether no run can resume from the file: only deleting it lets the bake start over (an
    /// I/O error may pass).
    pub fn needs_deleting(&self) -> bool {
        !matches!(self, CheckpointError::Io(_))
    }
}

/// The SHA-256 of the scene text the checkpoint at `path` was written for, from its header
/// alone (a bake that will not resume need not read its whole state).
///
/// # Errors
/// [`CheckpointError`] for a file that is not a readable checkpoint of this format version.
pub fn scene_digest(path: &Path) -> Result<[u8; 32], CheckpointError> {
    use std::io::Read;
    let limit = waveslice_files::Limit { bytes: u64::MAX, what: "checkpoint" };
    let mut header = Vec::with_capacity(HEADER_LEN);
    waveslice_files::open_regular(path, &limit)?.take(HEADER_LEN as u64).read_to_end(&mut header)?;
    if header.get(..MAGIC.len()) == Some(&VERSION_1_MAGIC[..]) {
        return Err(CheckpointError::UnsupportedVersion { found: 1 });
    }
    if header.len() < HEADER_LEN {
        return Err(CheckpointError::ShorterThanHeader { length: header.len() });
    }
    if header[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint);
    }
    let version = u32::from_le_bytes(header[8..12].try_into().map_err(|_| CheckpointError::Malformed)?);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::UnsupportedVersion { found: version });
    }
    header[12..44].try_into().map_err(|_| CheckpointError::Malformed)
}

/// Reads the checkpoint at `path` for the scene with SHA-256 `scene_digest`.
///
/// # Errors
/// Whatever [`decode`] refuses, or [`CheckpointError::Io`].
pub(crate) fn read(path: &Path, scene_digest: &[u8; 32]) -> Result<State<'static>, CheckpointError> {
    // A regular file, not a link to a device; its size is its bake's state, so no cap here.
    let limit = waveslice_files::Limit { bytes: u64::MAX, what: "checkpoint" };
    decode(&waveslice_files::read_regular(path, &limit)?, scene_digest)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DIGEST: [u8; 32] = [7; 32];

    /// A few particles of different kinds and two frames: small enough to flip every bit.
    fn state() -> State<'static> {
        let mut particles = Particles::default();
        particles.push(Kind::Water, [0.125, -0.5], [1.5, -2.25]);
        particles.push(Kind::PistonDummy, [-3.0, 0.0], [0.0, 0.0]);
        particles.push(Kind::Outflow, [1e-300, 7.0], [-0.0, 3.0]);
        particles.pressure[0] = 981.5;
        let record = Record {
            frames: vec![
                SurfaceFrame { surface: vec![[0.1, 0.2]], splash: vec![] },
                SurfaceFrame { surface: vec![], splash: vec![[1.0, 2.0, 3.0, 4.0]] },
            ],
            fluid_counts: vec![2, 1],
        };
        State {
            steps_done: 137,
            counters: Counters {
                collisions: 3,
                escapes: 1,
                ppe_iterations: 4096,
                max_courant: 0.1875,
                substeps: 2,
            },
            inflow: InflowState { rear_x: 0.015, reservoir: 4, removed: 9, added: 5 },
            particles: Cow::Owned(particles),
            record: Cow::Owned(record),
        }
    }

    /// Recomputes the CRC after an edit, so that the check behind it is reached.
    fn reseal(bytes: &mut [u8]) {
        let end = bytes.len() - CRC_LEN;
        let crc = CRC32.checksum(&bytes[..end]);
        bytes[end..].copy_from_slice(&crc.to_le_bytes());
    }

    #[test]
    fn round_trip_is_identical() {
        let original = state();
        let bytes = encode(&DIGEST, &original);
        let decoded = decode(&bytes, &DIGEST).expect("decodes");
        assert_eq!(decoded, original);
        // Bit for bit, signed zero included.
        assert!(decoded.particles.velocity[2][0].is_sign_negative());
        assert_eq!(encode(&DIGEST, &decoded), bytes);
    }

    #[test]
    fn round_trip_through_a_file_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("run.ckpt");
        write(&path, &DIGEST, &state()).expect("writes");
        write(&path, &DIGEST, &state()).expect("overwrites");
        assert_eq!(read(&path, &DIGEST).expect("reads"), state());
        assert!(!dir.path().join("run.ckpt.tmp").exists());
        let missing = read(&dir.path().join("absent"), &DIGEST).expect_err("no file");
        assert!(matches!(&missing, CheckpointError::Io(e) if e.get().kind() == std::io::ErrorKind::NotFound));
    }

    #[test]
    fn every_single_bit_flip_is_refused() {
        let bytes = encode(&DIGEST, &state());
        for at in 0..bytes.len() {
            for bit in 0..8 {
                let mut flipped = bytes.clone();
                flipped[at] ^= 1 << bit;
                let error = decode(&flipped, &DIGEST).expect_err("a flipped bit is refused");
                let expected_kind = match at {
                    0..8 => matches!(error, CheckpointError::NotACheckpoint),
                    8..12 => matches!(error, CheckpointError::UnsupportedVersion { .. }),
                    44..52 => matches!(error, CheckpointError::LengthMismatch { .. }),
                    _ => matches!(error, CheckpointError::CrcMismatch { .. }),
                };
                assert!(expected_kind, "byte {at} bit {bit}: {error:?}");
            }
        }
    }

    #[test]
    fn truncation_at_every_length_is_refused() {
        let bytes = encode(&DIGEST, &state());
        for length in 0..bytes.len() {
            let error = decode(&bytes[..length], &DIGEST).expect_err("a truncated file is refused");
            let truncated = if length < HEADER_LEN + CRC_LEN {
                matches!(error, CheckpointError::ShorterThanHeader { length: l } if l == length)
            } else {
                matches!(error, CheckpointError::LengthMismatch { length: l, .. } if l == length)
            };
            assert!(truncated, "length {length}: {error:?}");
            assert!(error.to_string().starts_with("truncated"), "{error}");
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(matches!(decode(&longer, &DIGEST), Err(CheckpointError::LengthMismatch { .. })));
    }

    #[test]
    fn other_versions_are_refused_by_number() {
        let mut bytes = encode(&DIGEST, &state());
        bytes[8..12].copy_from_slice(&3u32.to_le_bytes());
        reseal(&mut bytes);
        let error = decode(&bytes, &DIGEST).expect_err("version 3");
        assert_eq!(error, CheckpointError::UnsupportedVersion { found: 3 });
        assert!(error.to_string().contains("version 3"), "{error}");

        // Version 1 had its own magic and nothing after it that this reader understands.
        let mut version_1 = VERSION_1_MAGIC.to_vec();
        version_1.extend_from_slice(&DIGEST);
        version_1.extend_from_slice(&137u64.to_le_bytes());
        let error = decode(&version_1, &DIGEST).expect_err("version 1");
        assert_eq!(error, CheckpointError::UnsupportedVersion { found: 1 });
        assert!(error.to_string().contains("version 1"), "{error}");
    }

    #[test]
    fn other_scenes_and_other_files_are_refused() {
        let bytes = encode(&DIGEST, &state());
        assert_eq!(decode(&bytes, &[8; 32]), Err(CheckpointError::OtherScene));
        assert_eq!(decode(b"[simulation]\nspacing = 0.01\n", &DIGEST), Err(CheckpointError::NotACheckpoint));
    }

    #[test]
    fn a_sealed_payload_that_does_not_decode_is_malformed() {
        let mut bytes = encode(&DIGEST, &state());
        // The first kind byte: after the step count, 5 counters, 4 inflow fields and the
        // particle count.
        let first_kind = HEADER_LEN + 8 * (1 + 5 + 4 + 1);
        assert_eq!(bytes[first_kind], Kind::Water.to_byte());
        bytes[first_kind] = 0xff;
        reseal(&mut bytes);
        assert_eq!(decode(&bytes, &DIGEST), Err(CheckpointError::Malformed));
    }
}

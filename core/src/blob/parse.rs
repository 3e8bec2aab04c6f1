//! The checked, zero-copy view over blob bytes.

use zerocopy::little_endian::{I16, I32, U32};
use zerocopy::{FromBytes, Immutable, KnownLayout, Unaligned};

use super::header::{FORMAT_VERSION, HEADER_LEN, Header, HeaderFields, Layout, MAGIC, SPLASH_RECORD_LEN};
use super::scene::{OUTSIDE_ANNULUS, SCENE_BLOCK_LEN, Scene, SceneBlock};
use crate::error::{BlobError, Found};
use crate::fixed_point::Q14_ONE;
use crate::invariant::held;
use crate::limits::{MAX_COLUMN_WEIGHT, MAX_HEIGHT_QUANTA};

/// CRC-32/ISO-HDLC (the zlib/PNG CRC), byte-table variant: 1 KiB of flash, about 8× faster
/// than the bitwise variant, which matters for a multi-megabyte blob on a Cortex-M4.
pub(crate) const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// CRC-32/ISO-HDLC of `bytes`, as stored in a blob's last four bytes over everything before.
pub fn crc32(bytes: &[u8]) -> u32 {
    CRC32.checksum(bytes)
}

/// A checked view over blob bytes (see the module docs for the contract).
///
/// ```
/// # use waveslice_core::blob::{Blob, BlobWriter, HeaderFields, FramePolicy, NoiseFilter, Scene, blob_len};
/// # let fields = HeaderFields { columns: 2, rows: 2, slices: 1, noise_rows: 1, frames: 1,
/// #     splash_total: 0, inserted: true, weight_bits_x: 12, length_x: 1.0, length_z: 1.0,
/// #     rest_level: 0.0, height_quantum: 1e-3, frame_dt: 0.01, sigma_q16: 2 << 16,
/// #     window_x_q16: 3 << 16, window_z_q16: 2 << 16, speed_q16: 1 << 16, fluctuation_q14: 0,
/// #     policy: FramePolicy::Clamp, noise_filter: NoiseFilter::None, noise_seed: 0,
/// #     noise_beta: 2.0, noise_gamma: 2.0, noise_cutoff: 128.0, scene: Scene::Surge };
/// # let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
/// # let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
/// # w.set_noise(&[0]).unwrap();
/// # w.push_frame(&[4096, 4096], &[0, 0], &[]).unwrap();
/// # w.finish().unwrap();
/// let blob = Blob::new_checked(&bytes[..])?;
/// assert_eq!(blob.fields().columns, 2);
/// assert!(blob.profile(1).is_none()); // only frame 0 exists
/// # Ok::<(), waveslice_core::BlobError>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Blob<T: AsRef<[u8]>> {
    bytes: T,
    fields: HeaderFields,
    layout: Layout,
}

/// One profile column as stored (format version 3), a little-endian `u32`: the low half is
/// the column's mean height `h = round(Num / Den)` in quanta (`i16`; 0 where `Den = 0`), the
/// high half its x-weight sum `Den` (`u16`, at most [`MAX_COLUMN_WEIGHT`]). One 32-bit load
/// gives the animator both halves, and each multiplies as a signed 16-bit half.
#[derive(Debug, Clone, Copy, PartialEq, Eq, FromBytes, KnownLayout, Immutable, Unaligned)]
#[repr(transparent)]
pub struct ColumnRecord(U32);

impl ColumnRecord {
    /// The record of a column with mean height `height` (quanta) and weight sum `den`.
    pub const fn new(height: i16, den: u16) -> ColumnRecord {
        ColumnRecord(U32::new(((den as u32) << 16) | height as u16 as u32))
    }
    /// The record as one word: `Den · 2^16 + (h as u16)`.
    #[inline(always)]
    pub const fn word(self) -> u32 {
        self.0.get()
    }
    /// The mean height `h` in quanta from the rest level.
    pub const fn height(self) -> i16 {
        self.0.get() as u16 as i16
    }
    /// The x-weight sum `Den`.
    pub const fn den(self) -> u16 {
        (self.0.get() >> 16) as u16
    }
}

/// One frame's profile: a column record per mesh column.
#[derive(Debug, Clone, Copy)]
pub struct FrameProfile<'a> {
    /// Column n's record.
    pub columns: &'a [ColumnRecord],
}

impl FrameProfile<'_> {
    /// `Den[n]`, or `None` past the last column.
    pub fn den(&self, n: usize) -> Option<u16> {
        self.columns.get(n).map(|c| c.den())
    }
    /// Column n's mean height in quanta, or `None` past the last column.
    pub fn height(&self, n: usize) -> Option<i16> {
        self.columns.get(n).map(|c| c.height())
    }
}

/// A splash particle as stored: quanta of the blob's `height_quantum`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplashParticle {
    /// x from the domain start, quanta.
    pub x: i32,
    /// y from the rest level, quanta.
    pub y: i32,
    /// Velocity along x, quanta per second.
    pub vx: i32,
    /// Velocity along y, quanta per second.
    pub vy: i32,
}

/// The bytes [`check_header`] needs at most: the header and a scene block.
pub const HEADER_READ_LEN: u16 = HEADER_LEN + SCENE_BLOCK_LEN;

/// Checks a blob's header alone against the length of the whole blob: magic, version, every
/// header range and the section sizes. A reader can call it on the first [`HEADER_READ_LEN`]
/// bytes of a file (or all of a shorter file) before reading the rest, so that a file that is
/// not a blob, or whose length disagrees with its header, is refused without reading it whole.
///
/// # Errors
/// The first problem found, as [`Blob::new_checked`] would report it.
pub fn check_header(header_bytes: &[u8], blob_len: u64) -> Result<HeaderFields, BlobError> {
    check_header_of(header_bytes, blob_len).map(|(fields, _)| fields)
}

/// [`check_header`] with the layout, for [`Blob::new_checked`].
fn check_header_of(header_bytes: &[u8], got: u64) -> Result<(HeaderFields, Layout), BlobError> {
    let header = header_bytes
        .get(..HEADER_LEN as usize)
        .and_then(|h| Header::read_from_bytes(h).ok())
        .ok_or(BlobError::Truncated { section: "header", needed: HEADER_LEN as u64, got })?;
    if header.magic != MAGIC {
        return Err(BlobError::BadMagic { found: header.magic });
    }
    let scene = match header.version.get() {
        FORMAT_VERSION if header.scene_kind.get() == 0 => Scene::Surge,
        FORMAT_VERSION => header_bytes
            .get(HEADER_LEN as usize..HEADER_READ_LEN as usize)
            .and_then(|b| SceneBlock::read_from_bytes(b).ok())
            .ok_or(BlobError::Truncated { section: "scene block", needed: HEADER_READ_LEN as u64, got })?
            .decode(header.scene_kind.get())?,
        found => return Err(BlobError::UnsupportedVersion { found, supported: FORMAT_VERSION }),
    };
    if header.header_len.get() != HEADER_LEN {
        return Err(BlobError::OutOfRange {
            field: "header_len",
            found: Found::Int(header.header_len.get() as i64),
            allowed: "128",
        });
    }
    let fields = header.fields(scene)?;
    let layout = fields.layout()?;
    let sections = [
        ("noise table", layout.map),
        ("whirlpool map", layout.profiles),
        ("frame profiles", layout.splash_index),
        ("splash index", layout.splashes),
        ("splash particles", layout.crc),
        ("CRC", layout.total),
    ];
    for (section, end) in sections {
        if got < end {
            return Err(BlobError::Truncated { section, needed: end, got });
        }
    }
    if header.total_len.get() as u64 != got || layout.total != got {
        return Err(BlobError::LengthMismatch { header_says: header.total_len.get() as u64, got });
    }
    Ok((fields, layout))
}

impl<'a> Blob<&'a [u8]> {
    /// Every frame's column records, frame f at index f, for a player whose `N` is the blob's
    /// columns (empty otherwise): one slice for the per-frame path, so that a line's records
    /// are one bounds check away, and borrowed from the blob's bytes rather than from the view.
    pub(crate) fn all_frame_records<const N: usize>(&self) -> &'a [[ColumnRecord; N]] {
        if self.fields.columns as usize != N {
            return &[];
        }
        let len = (self.fields.frames as usize).saturating_mul(size_of::<[ColumnRecord; N]>());
        let bytes = self.bytes.get(self.layout.profiles as usize..).and_then(|b| b.get(..len));
        <[[ColumnRecord; N]]>::ref_from_bytes(held(
            bytes,
            &[],
            "a checked layout's sections lie within the blob",
        ))
        .unwrap_or(&[])
    }
}

impl<'a> Blob<&'a [u8]> {
    /// [`whirlpool_map`](Blob::whirlpool_map) as `(c, κ)` pairs borrowed from the blob's
    /// bytes rather than from the view, for a player to keep.
    pub(crate) fn whirlpool_cells(&self) -> &'a [[U32; 2]] {
        let len = (self.layout.profiles - self.layout.map) as usize;
        let bytes = self.bytes.get(self.layout.map as usize..).and_then(|b| b.get(..len));
        let entries =
            <[U32]>::ref_from_bytes(held(bytes, &[], "a checked layout's sections lie within the blob"));
        entries.map(|e| e.as_chunks::<2>().0).unwrap_or(&[])
    }
}

impl<T: AsRef<[u8]>> Blob<T> {
    /// Validates `bytes` as a blob: length, magic, version, every header range, the section
    /// sizes, the CRC-32, the noise magnitudes and the splash index.
    pub fn new_checked(bytes: T) -> Result<Self, BlobError> {
        let data = bytes.as_ref();
        let got = data.len() as u64;
        let (fields, layout) = check_header_of(data, got)?;
        let crc_at = layout.crc as usize;
        let (content, stored) = data.split_at(crc_at);
        let stored = U32::read_from_bytes(stored).map(|v| v.get()).unwrap_or(0);
        let computed = CRC32.checksum(content);
        if stored != computed {
            return Err(BlobError::ChecksumMismatch { stored, computed });
        }
        let blob = Blob { bytes, fields, layout };
        blob.check_noise()?;
        blob.check_map()?;
        blob.check_profiles()?;
        blob.check_splash_index()?;
        Ok(blob)
    }

    fn check_noise(&self) -> Result<(), BlobError> {
        let slices = self.fields.slices as usize;
        let rows = self.fields.noise_rows as usize;
        for (index, v) in self.all_noise_values().iter().enumerate() {
            let index = index % (rows * slices);
            let v = v.get();
            if v.unsigned_abs() as i32 > Q14_ONE {
                return Err(BlobError::NoiseOutOfRange {
                    row: (index / slices) as u16,
                    slice: (index % slices) as u16,
                    found: v,
                });
            }
        }
        Ok(())
    }

    /// Every whirlpool map entry is a point of the parameter plane (column coordinate at most
    /// `N − 1`, slice coordinate below `K`) or marks a cell outside the annulus.
    fn check_map(&self) -> Result<(), BlobError> {
        let (n, k) = (self.fields.columns as u32, self.fields.slices as u32);
        let (max_x, max_kappa) = ((n - 1) << 16, k << 16);
        let (entries, _) = self.whirlpool_map().as_chunks::<2>();
        for (cell, [x, kappa]) in entries.iter().enumerate() {
            let (x, kappa) = (x.get(), kappa.get());
            let outside = x == OUTSIDE_ANNULUS && kappa == OUTSIDE_ANNULUS;
            if !outside && (x > max_x || kappa >= max_kappa) {
                return Err(BlobError::OutOfRange {
                    field: "whirlpool map",
                    found: Found::Int(cell as i64),
                    allowed: "column coordinates <= N - 1 and slice coordinates < K (Q16.16), or both u32::MAX",
                });
            }
        }
        Ok(())
    }

    /// Every column record must hold `Den <= MAX_COLUMN_WEIGHT` and a mean height in
    /// `[-32767, 32767]`, 0 where `Den = 0`. This bounds every sum the animator forms
    /// (`w_z · Den < 2^30`, `|Σ w_z · Den · h| < 2^15 · Σ w_z · Den`), whatever bytes a blob holds.
    fn check_profiles(&self) -> Result<(), BlobError> {
        for frame in 0..self.fields.frames {
            let Some(p) = self.profile(frame) else { continue };
            for (n, c) in p.columns.iter().enumerate() {
                let (den, height) = (c.den() as u32, c.height() as i32);
                if den > MAX_COLUMN_WEIGHT || height.abs() > MAX_HEIGHT_QUANTA || (den == 0 && height != 0) {
                    return Err(BlobError::ProfileOutOfRange { frame, column: n as u16 });
                }
            }
        }
        Ok(())
    }

    fn check_splash_index(&self) -> Result<(), BlobError> {
        let index = self.splash_index();
        let total = self.fields.splash_total;
        let mut last = 0u32;
        for (frame, entry) in index.iter().enumerate() {
            let v = entry.get();
            let first_is_zero = frame != 0 || v == 0;
            if v < last || v > total || !first_is_zero {
                return Err(BlobError::BadSplashIndex { frame: frame as u32 });
            }
            last = v;
        }
        if last != total {
            return Err(BlobError::BadSplashIndex { frame: self.fields.frames });
        }
        Ok(())
    }

    /// Bytes `start .. start + len`: within the blob for every section of its layout, which
    /// `check_header` verified (the sections end where the blob does).
    fn section(&self, start: u64, len: u64) -> &[u8] {
        let data = self.bytes.as_ref();
        let section = data.get(start as usize..(start + len) as usize);
        held(section, &[], "a checked layout's sections lie within the blob")
    }

    /// [`section`](Self::section) in native arithmetic, for the per-frame reads: the offsets of
    /// a checked blob's sections fit `usize` (the bytes exist), so this is exact and needs no
    /// 64-bit steps on the Cortex-M4.
    #[inline(always)]
    fn native_section(&self, start: usize, len: usize) -> &[u8] {
        let bytes = self.bytes.as_ref().get(start..start.wrapping_add(len));
        held(bytes, &[], "a checked layout's sections lie within the blob")
    }

    /// The header fields (validated).
    pub fn fields(&self) -> &HeaderFields {
        &self.fields
    }

    /// The section offsets.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The whole blob.
    pub fn as_bytes(&self) -> &[u8] {
        self.bytes.as_ref()
    }

    /// The stored CRC-32.
    pub fn crc(&self) -> u32 {
        U32::read_from_bytes(self.section(self.layout.crc, 4)).map(|v| v.get()).unwrap_or(0)
    }

    /// The (first) noise table, `T · K` entries in Q1.14, row-major.
    pub fn noise_values(&self) -> &[I16] {
        self.noise_table(0).unwrap_or(&[])
    }

    /// Noise table `d` (ripple direction d; only table 0 exists for other scenes), or `None`.
    pub fn noise_table(&self, d: u16) -> Option<&[I16]> {
        if d >= self.layout.noise_tables {
            return None;
        }
        // Within the checked blob, so the offsets fit `usize` (2 · T · K < 2^31).
        let len = 2 * self.fields.noise_rows as usize * self.fields.slices as usize;
        let start = (self.layout.noise as usize).wrapping_add((d as usize).wrapping_mul(len));
        <[I16]>::ref_from_bytes(self.native_section(start, len)).ok()
    }

    fn all_noise_values(&self) -> &[I16] {
        let len = self.layout.map - self.layout.noise;
        <[I16]>::ref_from_bytes(self.section(self.layout.noise, len)).unwrap_or(&[])
    }

    /// The whirlpool's per-cell map, two entries per output cell (row-major `M × N`): the
    /// parameter-plane column and slice coordinates in Q16.16, or [`OUTSIDE_ANNULUS`] twice.
    /// Empty for other scenes.
    pub fn whirlpool_map(&self) -> &[U32] {
        let len = self.layout.profiles - self.layout.map;
        <[U32]>::ref_from_bytes(self.section(self.layout.map, len)).unwrap_or(&[])
    }

    /// The scene this blob animates.
    pub fn scene(&self) -> &Scene {
        &self.fields.scene
    }

    /// Noise entry `N(row, slice)` in Q1.14, or `None` out of range.
    pub fn noise(&self, row: u16, slice: u16) -> Option<i16> {
        if row >= self.fields.noise_rows || slice >= self.fields.slices {
            return None;
        }
        let index = row as usize * self.fields.slices as usize + slice as usize;
        self.noise_values().get(index).map(|v| v.get())
    }

    /// The profile of `frame`, or `None` if there is no such frame.
    pub fn profile(&self, frame: u32) -> Option<FrameProfile<'_>> {
        if frame >= self.fields.frames {
            return None;
        }
        let start = self.layout.profiles + frame as u64 * self.layout.profile_len;
        let columns = <[ColumnRecord]>::ref_from_bytes(self.section(start, self.layout.profile_len)).ok()?;
        Some(FrameProfile { columns })
    }

    /// Frame `frame`'s column records as a fixed-size array (the animators' inner loops index
    /// it without checks), or `None` past the last frame or when the blob's columns are not `N`.
    pub fn frame_columns<const N: usize>(&self, frame: u32) -> Option<&[ColumnRecord; N]> {
        if self.fields.columns as usize != N {
            return None;
        }
        self.frame_records(frame)
    }

    /// [`frame_columns`](Self::frame_columns) for a player that checked `columns == N` once, when
    /// it was built (debug builds check it again): the records, or `None` past the last frame.
    /// With another `N` the bytes are some other stretch of the profiles, or `None`: never a
    /// panic.
    pub(crate) fn frame_records<const N: usize>(&self, frame: u32) -> Option<&[ColumnRecord; N]> {
        debug_assert!(
            self.fields.columns as usize == N,
            "invariant broken: the player's N is the blob's columns"
        );
        if frame >= self.fields.frames {
            return None;
        }
        // Bytes `profiles + frame · 4N ..` + 4N (the profile length, as `columns == N`).
        let len = size_of::<[ColumnRecord; N]>();
        let start = (self.layout.profiles as usize).wrapping_add((frame as usize).wrapping_mul(len));
        <[ColumnRecord; N]>::ref_from_bytes(self.native_section(start, len)).ok()
    }

    fn splash_index(&self) -> &[U32] {
        let len = self.layout.splashes - self.layout.splash_index;
        <[U32]>::ref_from_bytes(self.section(self.layout.splash_index, len)).unwrap_or(&[])
    }

    /// The index range `first..end` of `frame`'s splash records (empty if there is no such
    /// frame; the index was checked monotone and bounded at parse).
    fn splash_range(&self, frame: u32) -> (u32, u32) {
        if frame >= self.fields.frames {
            return (0, 0);
        }
        let index = self.splash_index();
        let first = index.get(frame as usize).map_or(0, |v| v.get());
        let end = index.get(frame as usize + 1).map_or(first, |v| v.get());
        (first, end.max(first))
    }

    /// The splash particles of `frame` (empty iterator if there is no such frame).
    pub fn splashes(&self, frame: u32) -> impl Iterator<Item = SplashParticle> + '_ {
        let (first, end) = self.splash_range(frame);
        let count = (end - first) as u64;
        let bytes =
            self.section(self.layout.splashes + first as u64 * SPLASH_RECORD_LEN, count * SPLASH_RECORD_LEN);
        let records = <[I32]>::ref_from_bytes(bytes).unwrap_or(&[]);
        let (records, _) = records.as_chunks::<4>();
        records.iter().map(|[x, y, vx, vy]| SplashParticle {
            x: x.get(),
            y: y.get(),
            vx: vx.get(),
            vy: vy.get(),
        })
    }

    /// Number of splash particles in `frame` (0 if there is no such frame).
    pub fn splash_count(&self, frame: u32) -> u32 {
        let (first, end) = self.splash_range(frame);
        end - first
    }
}

//! Writing a blob in place: header, noise, then frames in order, then the CRC.

use zerocopy::IntoBytes;

use super::header::{COLUMN_RECORD_LEN, HEADER_LEN, HeaderFields, Layout, SPLASH_RECORD_LEN};
use super::parse::{Blob, CRC32, ColumnRecord, SplashParticle};
use super::scene::{Scene, SceneBlock};
use crate::error::{BlobError, EmitError};
use crate::fixed_point::div_round_half_up;
use crate::limits::{MAX_COLUMN_WEIGHT, MAX_HEIGHT_QUANTA};

/// A column's record: its mean height `round(Num / Den)` (ties up) and `Den`, or `None` when
/// the format cannot hold it (`Den > MAX_COLUMN_WEIGHT`, or `|Num| > 32767 · Den`, which
/// includes any `Num != 0` without weight).
pub(crate) fn column_record(den: u16, num: i32) -> Option<ColumnRecord> {
    if den as u32 > MAX_COLUMN_WEIGHT || (num as i64).abs() > MAX_HEIGHT_QUANTA as i64 * den as i64 {
        return None;
    }
    let height = if den == 0 { 0 } else { div_round_half_up(num as i64, den as u32) };
    // |Num| <= 32767 · Den bounds the rounded mean to the same range.
    Some(ColumnRecord::new(height as i16, den))
}

/// Bytes a blob with these header fields occupies (the buffer [`BlobWriter::new`] needs).
pub fn blob_len(fields: &HeaderFields) -> Result<usize, EmitError> {
    fields.validate().map_err(EmitError::Header)?;
    let layout = fields.layout().map_err(EmitError::Header)?;
    Ok(layout.total as usize)
}

/// Writes a blob into a caller-provided buffer of exactly [`blob_len`] bytes.
///
/// Order: [`new`](Self::new) (header and scene block), [`set_noise`](Self::set_noise) (or
/// [`set_noise_table`](Self::set_noise_table) per ripple direction), the whirlpool's
/// [`set_whirlpool_map`](Self::set_whirlpool_map), one
/// [`push_frame`](Self::push_frame) per declared frame, [`finish`](Self::finish) (CRC, then
/// the same checks as [`Blob::new_checked`]). Nothing allocates, so a `no_std` device could
/// write blobs too.
#[derive(Debug)]
pub struct BlobWriter<'b> {
    buf: &'b mut [u8],
    fields: HeaderFields,
    layout: Layout,
    frames_pushed: u32,
    splashes_pushed: u32,
}

fn put(buf: &mut [u8], at: u64, bytes: &[u8]) {
    // Offsets come from a validated Layout and `buf.len() == layout.total`, so this range
    // always exists; `get_mut` keeps the writer panic-free regardless.
    if let Some(dst) = buf.get_mut(at as usize..at as usize + bytes.len()) {
        dst.copy_from_slice(bytes);
    }
}

impl<'b> BlobWriter<'b> {
    /// Validates `fields` and writes the header into `buf`.
    pub fn new(buf: &'b mut [u8], fields: &HeaderFields) -> Result<Self, EmitError> {
        let header = fields.encode().map_err(EmitError::Header)?;
        let layout = fields.layout().map_err(EmitError::Header)?;
        if buf.len() as u64 != layout.total {
            return Err(EmitError::BufferSize { needed: layout.total, got: buf.len() as u64 });
        }
        buf.fill(0);
        put(buf, 0, header.as_bytes());
        if fields.scene != Scene::Surge {
            put(buf, HEADER_LEN as u64, SceneBlock::encode(&fields.scene).as_bytes());
        }
        put(buf, layout.splash_index, &0u32.to_le_bytes());
        Ok(BlobWriter { buf, fields: *fields, layout, frames_pushed: 0, splashes_pushed: 0 })
    }

    /// Writes the (first) noise table: `T · K` values in Q1.14, row-major.
    pub fn set_noise(&mut self, noise_q14: &[i16]) -> Result<(), EmitError> {
        self.set_noise_table(0, noise_q14)
    }

    /// Writes noise table `d` (ripple direction d; other scenes have table 0 only).
    pub fn set_noise_table(&mut self, d: u16, noise_q14: &[i16]) -> Result<(), EmitError> {
        if d >= self.layout.noise_tables {
            return Err(EmitError::TooMany {
                what: "noise tables",
                declared: self.layout.noise_tables as u32,
            });
        }
        let expected = self.fields.noise_rows as u32 * self.fields.slices as u32;
        if noise_q14.len() as u64 != expected as u64 {
            return Err(EmitError::WrongLength {
                what: "noise table",
                expected,
                got: noise_q14.len() as u32,
            });
        }
        let start = self.layout.noise + 2 * d as u64 * expected as u64;
        for (i, v) in noise_q14.iter().enumerate() {
            put(self.buf, start + 2 * i as u64, &v.to_le_bytes());
        }
        Ok(())
    }

    /// Writes the whirlpool's per-cell map: per output cell (row-major `M × N`) the
    /// parameter-plane `[column, slice]` coordinates in Q16.16, or [`OUTSIDE_ANNULUS`](super::OUTSIDE_ANNULUS) twice
    /// (checked by [`finish`](Self::finish) like every other section).
    pub fn set_whirlpool_map(&mut self, map: &[[u32; 2]]) -> Result<(), EmitError> {
        let expected = ((self.layout.profiles - self.layout.map) / 8) as u32;
        if map.len() as u64 != expected as u64 || expected == 0 {
            return Err(EmitError::WrongLength { what: "whirlpool map", expected, got: map.len() as u32 });
        }
        for (i, [x, kappa]) in map.iter().enumerate() {
            put(self.buf, self.layout.map + 8 * i as u64, &x.to_le_bytes());
            put(self.buf, self.layout.map + 8 * i as u64 + 4, &kappa.to_le_bytes());
        }
        Ok(())
    }

    /// Appends the next frame: `den[N]`, `num[N]` (the profile of SPEC §3 in integers) and
    /// its splash particles.
    pub fn push_frame(
        &mut self,
        den: &[u16],
        num: &[i32],
        splashes: &[SplashParticle],
    ) -> Result<(), EmitError> {
        let n = self.fields.columns as u32;
        for (what, len) in [("profile den", den.len()), ("profile num", num.len())] {
            if len as u64 != n as u64 {
                return Err(EmitError::WrongLength { what, expected: n, got: len as u32 });
            }
        }
        if self.frames_pushed >= self.fields.frames {
            return Err(EmitError::TooMany { what: "frames", declared: self.fields.frames });
        }
        let after = self.splashes_pushed as u64 + splashes.len() as u64;
        if after > self.fields.splash_total as u64 {
            return Err(EmitError::TooMany { what: "splash particles", declared: self.fields.splash_total });
        }
        let base = self.layout.profiles + self.frames_pushed as u64 * self.layout.profile_len;
        for (i, (&d, &v)) in den.iter().zip(num).enumerate() {
            let record = column_record(d, v).ok_or(EmitError::ProfileColumn {
                frame: self.frames_pushed,
                column: i as u32,
                den: d,
            })?;
            put(self.buf, base + COLUMN_RECORD_LEN * i as u64, &record.word().to_le_bytes());
        }
        for (i, s) in splashes.iter().enumerate() {
            let at = self.layout.splashes + (self.splashes_pushed as u64 + i as u64) * SPLASH_RECORD_LEN;
            for (k, v) in [s.x, s.y, s.vx, s.vy].into_iter().enumerate() {
                put(self.buf, at + 4 * k as u64, &v.to_le_bytes());
            }
        }
        self.frames_pushed += 1;
        self.splashes_pushed = after as u32;
        let index_at = self.layout.splash_index + 4 * self.frames_pushed as u64;
        put(self.buf, index_at, &self.splashes_pushed.to_le_bytes());
        Ok(())
    }

    /// Writes the CRC and returns the checked view of the finished blob.
    pub fn finish(self) -> Result<Blob<&'b [u8]>, EmitError> {
        if self.frames_pushed != self.fields.frames {
            return Err(EmitError::Incomplete {
                what: "frames",
                declared: self.fields.frames,
                pushed: self.frames_pushed,
            });
        }
        if self.splashes_pushed != self.fields.splash_total {
            return Err(EmitError::Incomplete {
                what: "splash particles",
                declared: self.fields.splash_total,
                pushed: self.splashes_pushed,
            });
        }
        let crc_at = self.layout.crc as usize;
        let crc = CRC32.checksum(self.buf.get(..crc_at).unwrap_or(&[]));
        put(self.buf, self.layout.crc, &crc.to_le_bytes());
        let bytes: &'b [u8] = self.buf;
        Blob::new_checked(bytes).map_err(|e: BlobError| EmitError::Header(e))
    }
}

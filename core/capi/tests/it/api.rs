//! Safe wrappers over the exported functions for the tests (storage on the heap, the
//! fixtures as the blobs), and blobs to feed them.

use std::mem::size_of;
use std::ptr::{null, null_mut};

use waveslice_capi::*;
use waveslice_core::blob::{BlobWriter, blob_len};
use waveslice_goldens::support::tiny_surge_fields;

pub const TINY: &[u8] = include_bytes!("../../../../tests/fixtures/tiny.wsb");
pub const TINY_RIPPLE: &[u8] = include_bytes!("../../../../tests/fixtures/tiny-ripple.wsb");
pub const TINY_WHIRLPOOL: &[u8] = include_bytes!("../../../../tests/fixtures/tiny-whirlpool.wsb");

pub const N: usize = WAVESLICE_SURGE_COLUMNS;
pub const M: usize = WAVESLICE_SURGE_ROWS;

/// A surge handle on the heap (the blob must outlive it: the fixtures are `'static`).
pub struct SurgeHandle(pub Box<WavesliceSurge>);

impl SurgeHandle {
    /// Opens `blob` with its default settings, or the status.
    pub fn open(blob: &'static [u8]) -> Result<SurgeHandle, WavesliceStatus> {
        let mut storage = Box::new(WavesliceSurge::zeroed());
        // SAFETY: the storage is a whole `WavesliceSurge`; the blob is 'static.
        let status = unsafe {
            waveslice_surge_open(
                &mut *storage,
                size_of::<WavesliceSurge>(),
                blob.as_ptr(),
                blob.len(),
                null(),
            )
        };
        if status == WavesliceStatus::Ok { Ok(SurgeHandle(storage)) } else { Err(status) }
    }

    pub fn ptr(&mut self) -> *mut WavesliceSurge {
        &mut *self.0
    }

    pub fn set_clock(&mut self, tau_q16: u32) {
        // SAFETY: an open handle.
        assert_eq!(unsafe { waveslice_surge_set_clock(self.ptr(), tau_q16) }, WavesliceStatus::Ok);
    }

    pub fn fill(&mut self) -> Vec<i16> {
        let mut field = vec![0i16; N * M];
        // SAFETY: an open handle and a field of N · M heights.
        let status = unsafe { waveslice_surge_fill(self.ptr(), field.as_mut_ptr(), field.len(), null_mut()) };
        assert_eq!(status, WavesliceStatus::Ok);
        field
    }

    pub fn height_at(&mut self, x_q16: i32, z_q16: i32) -> Result<i16, WavesliceStatus> {
        let mut h = 0i16;
        // SAFETY: an open handle and one height.
        match unsafe { waveslice_surge_height_at(self.ptr(), x_q16, z_q16, &mut h) } {
            WavesliceStatus::Ok => Ok(h),
            status => Err(status),
        }
    }

    /// The handle's last failure message.
    pub fn message(&mut self) -> String {
        let storage = self.ptr();
        // SAFETY: a whole storage struct; the closure writes at most `len` bytes.
        unsafe { message(|buf, len| waveslice_surge_last_error_message(storage, buf, len)) }
    }
}

/// A message written by a `*_last_error_message` function (`write(buf, len)`), checking that
/// its returned length is the text's and that the text is NUL-terminated.
///
/// # Safety
/// `write` writes at most `len` bytes to `buf`.
pub unsafe fn message(write: impl Fn(*mut std::ffi::c_char, usize) -> usize) -> String {
    let mut buf = vec![0x55u8; 512];
    let needed = write(buf.as_mut_ptr().cast(), buf.len());
    let text = std::ffi::CStr::from_bytes_until_nul(&buf).expect("the message is NUL-terminated");
    let text = text.to_str().expect("the message is UTF-8").to_owned();
    assert_eq!(text.len(), needed, "the returned length is the message's");
    text
}

/// A valid surge blob of `columns × rows` cells and `slices` slices (one flat frame), for
/// handles of other sizes than the blob's.
pub fn surge_blob(columns: u16, rows: u16, slices: u16) -> &'static [u8] {
    let fields = tiny_surge_fields(columns, rows, slices);
    let mut bytes = vec![0u8; blob_len(&fields).unwrap()];
    let mut w = BlobWriter::new(&mut bytes, &fields).unwrap();
    w.set_noise(&vec![0; slices as usize]).unwrap();
    w.push_frame(&vec![4096; columns as usize], &vec![4096 * 7; columns as usize], &[]).unwrap();
    w.finish().unwrap();
    Box::leak(bytes.into_boxed_slice())
}

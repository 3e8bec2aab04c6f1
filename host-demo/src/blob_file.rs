//! Reading a blob file the commands take: header first, then the rest, checked.

use std::path::Path;

use anyhow::{Context, Result};
use waveslice_core::Blob;
use waveslice_core::blob::{HEADER_READ_LEN, check_header};

/// Reads a blob file: its header first (the first [`HEADER_READ_LEN`] bytes: a ripple or
/// whirlpool blob's scene block follows the 128-byte header), checked against the file's length, and
/// only then the rest, so that a large file that is not a blob is refused without being read
/// whole.
pub(crate) fn read_blob(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let context = || format!("cannot read blob {}", path.display());
    // A regular file (not a link to a device or a FIFO), no longer than a blob's u32 total_len.
    let limit = waveslice_files::Limit { bytes: u64::from(u32::MAX), what: "blob" };
    let mut file = waveslice_files::open_regular(path, &limit).with_context(context)?;
    let length = file.len().with_context(context)?;
    let mut header = Vec::with_capacity(usize::from(HEADER_READ_LEN));
    file.by_ref().take(u64::from(HEADER_READ_LEN)).read_to_end(&mut header).with_context(context)?;
    check_header(&header, length).with_context(|| format!("{} is not a valid blob", path.display()))?;
    let mut bytes = header;
    bytes.try_reserve_exact(usize::try_from(length)?.saturating_sub(bytes.len())).with_context(context)?;
    file.read_to_end(&mut bytes).with_context(context)?;
    Ok(bytes)
}

/// The checked view of a blob read from `path` (parsed once; errors name the file).
pub(crate) fn parse_blob<'a>(path: &Path, bytes: &'a [u8]) -> Result<Blob<&'a [u8]>> {
    Blob::new_checked(bytes).with_context(|| format!("{} is not a valid blob", path.display()))
}

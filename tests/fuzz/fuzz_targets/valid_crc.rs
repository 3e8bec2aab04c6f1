//! Shared by the blob fuzz targets (included with `#[path]`: the fuzz crate has no library).

use waveslice_core::blob::crc32;

/// `data` with its last four bytes replaced by the CRC-32 of the rest (as a blob stores it),
/// so that mutations reach the checks behind the checksum.
pub fn with_valid_crc(data: &[u8]) -> Vec<u8> {
    let mut bytes = data.to_vec();
    if let Some(at) = bytes.len().checked_sub(4) {
        let crc = crc32(&bytes[..at]);
        bytes[at..].copy_from_slice(&crc.to_le_bytes());
    }
    bytes
}

//! Files the host crates read and write, made safe against what a path can turn out to be.
//!
//! **Outputs** ([`write_atomically`], [`AtomicFile`]) are written to a new file under a random
//! name in the target's directory, created exclusively (`O_CREAT | O_EXCL`, the `tempfile`
//! crate), so a symbolic link planted at any name there is never followed; the file is
//! synced and then renamed over the target. A rename replaces a link *at* the target rather
//! than writing through it, and a reader sees the old file or the new one, never half of one.
//! The file gets the mode a plain `File::create` would (0666 less the umask), not the
//! temporary file's 0600.
//!
//! **Inputs** ([`open_regular`], [`read_regular`], [`read_regular_text`]) must be regular
//! files once links are followed, and no larger than a [`Limit`] the caller documents. A
//! device (`/dev/zero`), a FIFO, a socket or a directory is refused by name before a byte is
//! read, and the reader stops at the limit, so even a file that grows while it is read costs
//! at most the limit. Opening does not block on a FIFO (`O_NONBLOCK`), and the check is made
//! on the opened file, so a path swapped between a check and the open cannot slip through.
//!
//! Errors are [`std::io::Error`]s whose message names what was wrong and the limit, for the
//! callers' own error types to carry as their source: `InvalidInput` for a file that is not a
//! regular one, `FileTooLarge` for one over its limit.

use std::fs::{self, File};
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// An output file being written: a temporary file beside the target until [`commit`] renames
/// it into place. Dropped without a commit, the temporary file is removed and the target is
/// untouched.
///
/// [`commit`]: AtomicFile::commit
#[derive(Debug)]
pub struct AtomicFile {
    temp: NamedTempFile,
    target: PathBuf,
}

impl AtomicFile {
    /// Creates the temporary file for `target` in `target`'s directory (the current one for a
    /// bare name), named `.NAME.XXXXXX.tmp` with six random characters.
    ///
    /// # Errors
    /// The OS error when the directory cannot take a new file, or `target` has no file name.
    pub fn create(target: &Path) -> io::Result<AtomicFile> {
        let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let name = target
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the output path has no file name"))?;
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // As `File::create` would: the umask still applies.
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        let temp = builder.tempfile_in(dir)?;
        Ok(AtomicFile { temp, target: target.to_path_buf() })
    }

    /// The file that will be renamed into place.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// A buffered writer on the temporary file (a second handle on it: an encoder that owns its
    /// writer can take this one while `self` waits for [`commit`](Self::commit)). Flush it, or
    /// drop it, before the commit.
    ///
    /// # Errors
    /// The OS error when the handle cannot be duplicated.
    pub fn writer(&self) -> io::Result<BufWriter<File>> {
        Ok(BufWriter::new(self.temp.as_file().try_clone()?))
    }

    /// Syncs the temporary file and renames it over the target.
    ///
    /// # Errors
    /// The OS error; the temporary file is then removed and the target left as it was.
    pub fn commit(self) -> io::Result<()> {
        self.temp.as_file().sync_all()?;
        self.temp.persist(&self.target).map(|_| ()).map_err(|e| e.error)
    }
}

/// Writes `bytes` to `path` through an [`AtomicFile`].
///
/// # Errors
/// The OS error; `path` is then as it was.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let file = AtomicFile::create(path)?;
    let mut out = file.writer()?;
    out.write_all(bytes)?;
    out.flush()?;
    drop(out);
    file.commit()
}

/// Writes `path` through an [`AtomicFile`] with `write`, which gets a buffered writer.
///
/// # Errors
/// The OS error, or `write`'s; `path` is then as it was.
pub fn write_with<E: From<io::Error>>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), E> {
    let file = AtomicFile::create(path)?;
    let mut out = file.writer()?;
    write(&mut out)?;
    out.flush()?;
    drop(out);
    Ok(file.commit()?)
}

/// Checks that `dir` takes new files, with a probe under a random name (removed again), so a
/// link planted at a fixed probe name could not redirect the write.
///
/// # Errors
/// The OS error.
pub fn probe_writable(dir: &Path) -> io::Result<()> {
    tempfile::Builder::new().prefix(".waveslice-write-probe.").tempfile_in(dir).map(drop)
}

/// A new, empty directory in `dir` named `PREFIX` and six random characters, removed with
/// what it holds when dropped: scratch space no planted link can redirect.
///
/// # Errors
/// The OS error.
pub fn scratch_dir_in(dir: &Path, prefix: &str) -> io::Result<tempfile::TempDir> {
    tempfile::Builder::new().prefix(prefix).tempdir_in(dir)
}

/// The largest an input may be, and what it is called in the message that refuses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// Bytes.
    pub bytes: u64,
    /// What the file is, for the message: `"scene file"`, `"frame file"`, …
    pub what: &'static str,
}

impl Limit {
    fn too_large(&self, size: u64, grew: bool) -> io::Error {
        let size = if grew {
            format!("more than {} bytes (it grew while read)", self.bytes)
        } else {
            format!("{size} bytes")
        };
        io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!("{size}, over the {} limit of {}", self.what, bytes_in_words(self.bytes)),
        )
    }
}

/// `1048576` as "1 MiB (1048576 bytes)", `1000` as "1000 bytes".
fn bytes_in_words(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 30 && b.is_multiple_of(1 << 30) => format!("{} GiB ({b} bytes)", b >> 30),
        b if b >= 1 << 20 && b.is_multiple_of(1 << 20) => format!("{} MiB ({b} bytes)", b >> 20),
        b if b >= 1 << 10 && b.is_multiple_of(1 << 10) => format!("{} KiB ({b} bytes)", b >> 10),
        b => format!("{b} bytes"),
    }
}

/// What a file that is not a regular one is, for the message.
fn kind_of(file_type: fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() { "a directory" } else { "not a regular file" }
}

fn not_regular(file_type: fs::FileType) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("is {} (after following links), not a regular file", kind_of(file_type)),
    )
}

/// A regular input file, read through a cap at its [`Limit`]: reading past the limit is an
/// error (`FileTooLarge`), not a silent stop.
#[derive(Debug)]
pub struct BoundedFile {
    inner: io::Take<File>,
    limit: Limit,
    read: u64,
}

impl BoundedFile {
    /// The file's size when it was opened.
    ///
    /// # Errors
    /// The OS error.
    pub fn len(&self) -> io::Result<u64> {
        Ok(self.inner.get_ref().metadata()?.len())
    }

    /// Whether the file was empty when it was opened.
    ///
    /// # Errors
    /// The OS error.
    pub fn is_empty(&self) -> io::Result<bool> {
        Ok(self.len()? == 0)
    }
}

impl Read for BoundedFile {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        if self.read > self.limit.bytes {
            return Err(self.limit.too_large(self.read, true));
        }
        Ok(n)
    }
}

/// Opens `path` for reading if it is a regular file (links followed) of at most `limit`
/// bytes; see the module docs.
///
/// # Errors
/// `InvalidInput` for a directory, device, FIFO or socket; `FileTooLarge` over the limit; the
/// OS error otherwise.
pub fn open_regular(path: &Path, limit: &Limit) -> io::Result<BoundedFile> {
    // Refused by name before opening: opening a directory works on Unix and fails on Windows,
    // and the message should be the same.
    let before = fs::metadata(path)?;
    if !before.is_file() {
        return Err(not_regular(before.file_type()));
    }
    let file = open_nonblocking(path)?;
    // The file as opened, whatever the path names now.
    let opened = file.metadata()?;
    if !opened.is_file() {
        return Err(not_regular(opened.file_type()));
    }
    if opened.len() > limit.bytes {
        return Err(limit.too_large(opened.len(), false));
    }
    // One byte past the limit, so that growth shows as an error rather than a silent stop.
    Ok(BoundedFile { inner: file.take(limit.bytes.saturating_add(1)), limit: *limit, read: 0 })
}

#[cfg(unix)]
fn open_nonblocking(path: &Path) -> io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    // Non-blocking: a FIFO swapped in after the check opens at once (and is then refused)
    // instead of waiting for a writer; it changes nothing for a regular file.
    fs::OpenOptions::new().read(true).custom_flags(libc::O_NONBLOCK).open(path)
}

#[cfg(not(unix))]
fn open_nonblocking(path: &Path) -> io::Result<File> {
    File::open(path)
}

/// The bytes of the regular file `path`, at most `limit` of them ([`open_regular`]).
///
/// # Errors
/// As [`open_regular`], and the OS error of the read.
pub fn read_regular(path: &Path, limit: &Limit) -> io::Result<Vec<u8>> {
    let mut file = open_regular(path, limit)?;
    let mut bytes = Vec::new();
    // The size as opened, capped: a file that grows is caught by the bounded reader.
    bytes.try_reserve_exact(usize::try_from(file.len()?.min(limit.bytes)).unwrap_or(0))?;
    file.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// [`read_regular`] as UTF-8 text.
///
/// # Errors
/// As [`read_regular`], and `InvalidData` for text that is not UTF-8.
pub fn read_regular_text(path: &Path, limit: &Limit) -> io::Result<String> {
    String::from_utf8(read_regular(path, limit)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, format!("not UTF-8 text: {e}")))
}

//! Files that are written whole or not at all, and read with a size limit.
//!
//! Everything Patina writes (presets, sessions, baked maps) goes through
//! [`PendingFile`]: the bytes go to a temporary file beside the target,
//! which is renamed over it only when complete, so a failed or interrupted
//! write leaves the previous file intact. The finished file gets the mode any
//! new file of the user's would get (0666 less the umask, usually 0644), not
//! the owner-only mode of temporary files, so other accounts and programs
//! can read what was written.
//!
//! ```
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("notes.txt");
//! texcore::file::write_atomically(&path, b"hello")?;
//! assert_eq!(texcore::file::read_limited(&path, 1024)?, b"hello");
//! # Ok::<(), std::io::Error>(())
//! ```

use std::fs::File;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

/// The largest preset file read: far above any real preset, small enough
/// that a wrong path (a disk image, `/dev/zero`) fails at once.
pub const PRESET_SIZE_LIMIT: u64 = 4 << 20;

/// A file being written beside its target; [`PendingFile::commit`] renames
/// it into place, dropping it removes it.
pub struct PendingFile {
    tmp: tempfile::NamedTempFile,
    target: PathBuf,
}

impl PendingFile {
    /// Starts writing `target`: creates a temporary file in its folder.
    ///
    /// # Errors
    /// When the folder does not exist or cannot be written; the message
    /// names `target`.
    pub fn create(target: &Path) -> io::Result<Self> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".patina-").suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // The mode of any new file: the umask still applies.
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder.tempfile_in(dir).map_err(|e| with_path(target, e))?;
        Ok(Self { tmp, target: target.to_path_buf() })
    }

    /// The open temporary file.
    pub fn file(&mut self) -> &mut File {
        self.tmp.as_file_mut()
    }

    /// A second handle on the temporary file, for writers that must own
    /// theirs.
    ///
    /// # Errors
    /// When the file cannot be opened again.
    pub fn reopen(&self) -> io::Result<File> {
        self.tmp.reopen().map_err(|e| with_path(&self.target, e))
    }

    /// Where the temporary file is (for cleanup on interruption).
    #[must_use]
    pub fn temporary_path(&self) -> &Path {
        self.tmp.path()
    }

    /// Flushes the file to disk and renames it over the target.
    ///
    /// # Errors
    /// When flushing or renaming fails; the target is then untouched and the
    /// temporary file removed.
    pub fn commit(self) -> io::Result<()> {
        self.tmp.as_file().sync_all().map_err(|e| with_path(&self.target, e))?;
        let target = self.target;
        self.tmp.persist(&target).map_err(|e| with_path(&target, e.error))?;
        Ok(())
    }
}

/// Writes `bytes` to `path` atomically (see [`PendingFile`]).
///
/// # Errors
/// When the file cannot be written; the previous file is then intact.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut pending = PendingFile::create(path)?;
    pending.file().write_all(bytes).map_err(|e| with_path(path, e))?;
    pending.commit()
}

/// Reads the regular file at `path`, refusing anything larger than `limit`
/// bytes and anything that is not a regular file (a folder, a FIFO, a
/// device), so a wrong path fails at once instead of blocking or filling
/// memory.
///
/// # Errors
/// With the reason (and the path) when the file cannot be read, is not a
/// regular file or is too large.
pub fn read_limited(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    read_bytes(path, limit).map_err(|e| with_path(path, e))
}

/// [`read_limited`] with messages that do not repeat the path (for callers
/// that name the file themselves).
pub(crate) fn read_bytes(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "it is a folder" } else { "not a regular file" };
        return Err(io::Error::new(io::ErrorKind::InvalidInput, what));
    }
    if meta.len() > limit {
        return Err(too_large(limit));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(limit));
    }
    Ok(bytes)
}

/// [`read_limited`] as UTF-8 text.
///
/// # Errors
/// As [`read_limited`], and when the file is not UTF-8.
pub fn read_text_limited(path: &Path, limit: u64) -> io::Result<String> {
    String::from_utf8(read_limited(path, limit)?)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidData, format!("{}: not UTF-8 text", path.display())))
}

fn too_large(limit: u64) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, format!("larger than {limit} bytes"))
}

fn with_path(path: &Path, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_pending_file_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomically(&path, b"old").unwrap();
        let mut pending = PendingFile::create(&path).unwrap();
        pending.file().write_all(b"half").unwrap();
        drop(pending);
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    }

    #[cfg(unix)]
    #[test]
    fn written_files_get_the_usual_mode_not_the_temporary_one() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("shared.txt");
        write_atomically(&path, b"x").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        // What a plain new file gets under this process's umask.
        let plain = dir.path().join("plain.txt");
        std::fs::write(&plain, b"x").unwrap();
        let expected = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, expected, "mode {mode:o}, a new file gets {expected:o}");
        assert_ne!(mode, 0o600, "not the temporary file's owner-only mode");
    }

    #[test]
    fn reading_refuses_folders_devices_and_large_files() {
        let dir = tempfile::tempdir().unwrap();
        let err = read_limited(dir.path(), 10).unwrap_err().to_string();
        assert!(err.contains("folder"), "{err}");
        let big = dir.path().join("big");
        std::fs::write(&big, vec![b'x'; 11]).unwrap();
        assert!(read_limited(&big, 10).unwrap_err().to_string().contains("larger than 10 bytes"));
        assert_eq!(read_limited(&big, 11).unwrap().len(), 11);
        #[cfg(unix)]
        {
            let err = read_limited(Path::new("/dev/zero"), 10).unwrap_err().to_string();
            assert!(err.contains("not a regular file"), "{err}");
        }
        let missing = read_limited(&dir.path().join("missing"), 10).unwrap_err().to_string();
        assert!(missing.contains("missing"), "names the path: {missing}");
    }
}

//! Output files written whole or not at all: the content goes to `.NAME.partial` in the same
//! directory and is renamed to `NAME` once complete, so the final path never holds a
//! half-written file. The final path must be a regular file or not exist: a symbolic link or
//! a device there is an error, never followed (see `docs/reliability.md#output-paths`).

use std::{
    fmt,
    fs::{File, OpenOptions},
    io::Write,
    path::{Path, PathBuf},
};

/// Why an output file could not be written.
#[derive(Debug)]
pub enum OutputError {
    /// The output path is a symbolic link (links are not followed).
    Symlink {
        /// The output path.
        path: PathBuf,
    },
    /// The output path exists and is not a regular file (a directory, device, FIFO, ...).
    NotRegular {
        /// The output path.
        path: PathBuf,
    },
    /// The output path has no file name (e.g. ends in `..`).
    NoFileName {
        /// The output path.
        path: PathBuf,
    },
    /// The directory of the output path does not exist or is not a directory.
    NoDirectory {
        /// The output path.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
        /// Why it cannot hold the file (`NotFound`, `NotADirectory`, a permission error).
        source: std::io::Error,
    },
    /// Creating, writing, syncing or renaming the file.
    Io {
        /// The output path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::Symlink { path } => {
                write!(
                    f,
                    "output {} is a symbolic link (not followed): remove it or choose another path",
                    path.display()
                )
            }
            OutputError::NotRegular { path } => write!(f, "output {} exists and is not a regular file", path.display()),
            OutputError::NoFileName { path } => write!(f, "output {} has no file name", path.display()),
            OutputError::NoDirectory { path, dir, source } => {
                write!(f, "output {}: directory {}: {source}", path.display(), dir.display())
            }
            OutputError::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OutputError::Io { source, .. } | OutputError::NoDirectory { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Checks that `path` may be written: it does not exist, or is a regular file (not a link).
pub fn check_target(path: &Path) -> Result<(), OutputError> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(OutputError::Io { path: path.to_owned(), source }),
        Ok(m) if m.file_type().is_symlink() => Err(OutputError::Symlink { path: path.to_owned() }),
        Ok(m) if !m.is_file() => Err(OutputError::NotRegular { path: path.to_owned() }),
        Ok(_) => Ok(()),
    }
}

/// Checks that the directory of `path` exists and is a directory (the current directory for a
/// bare file name), so that an output can be refused before a long computation, not after.
pub fn check_directory(path: &Path) -> Result<(), OutputError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let refuse = |source| OutputError::NoDirectory { path: path.to_owned(), dir: dir.to_owned(), source };
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(refuse(std::io::Error::from(std::io::ErrorKind::NotADirectory))),
        Err(e) => Err(refuse(e)),
    }
}

/// The temporary name of `path` while it is written: `.NAME.partial` in the same directory.
pub fn partial_path(path: &Path) -> Result<PathBuf, OutputError> {
    let name = path.file_name().ok_or_else(|| OutputError::NoFileName { path: path.to_owned() })?;
    let mut partial = std::ffi::OsString::from(".");
    partial.push(name);
    partial.push(".partial");
    Ok(path.with_file_name(partial))
}

/// Creates the temporary file of `path` (replacing a stale one, never through a link) after
/// [`check_target`]. Returns the open file and its path.
pub fn create_partial(path: &Path) -> Result<(File, PathBuf), OutputError> {
    check_target(path)?;
    let partial = partial_path(path)?;
    let io = |source| OutputError::Io { path: path.to_owned(), source };
    match std::fs::remove_file(&partial) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(e)),
        _ => {}
    }
    let file = OpenOptions::new().write(true).create_new(true).open(&partial).map_err(io)?;
    Ok((file, partial))
}

/// Syncs `file` (the temporary file `partial` of `path`) and renames it to `path`.
pub fn commit(file: File, partial: &Path, path: &Path) -> Result<(), OutputError> {
    let io = |source| OutputError::Io { path: path.to_owned(), source };
    let result = file.sync_all().map_err(io).and_then(|()| check_target(path)).and_then(|()| {
        drop(file);
        std::fs::rename(partial, path).map_err(io)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(partial);
    }
    result
}

/// Writes `bytes` to `path` through its temporary file; on failure nothing is left at `path`
/// (an existing file there is kept) and the temporary file is removed.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let (mut file, partial) = create_partial(path)?;
    if let Err(source) = file.write_all(bytes) {
        drop(file);
        let _ = std::fs::remove_file(&partial);
        return Err(OutputError::Io { path: path.to_owned(), source });
    }
    commit(file, &partial, path)
}

//! Why loading a scene failed.

use std::fmt;
use std::io;
use std::path::PathBuf;

/// An error from loading a mesh: which input, and what went wrong.
///
/// `Display` names the file (or `<memory>` for an in-memory OBJ string); `source()` gives the
/// underlying I/O or OBJ-parser error.
#[derive(Debug)]
pub struct LoadError {
    /// The file being read, or `None` for an in-memory string.
    pub path: Option<PathBuf>,
    /// What went wrong.
    pub kind: LoadErrorKind,
}

/// What went wrong while loading a mesh.
#[derive(Debug)]
pub enum LoadErrorKind {
    /// The file could not be opened or read (including a corrupt gzip stream).
    Io(io::Error),
    /// The OBJ text could not be parsed.
    Obj(tobj::LoadError),
    /// The mesh has more vertices than a `u32` index can address.
    TooManyVertices(usize),
}

impl LoadError {
    /// An error about `path` (`None`: an in-memory string).
    pub fn new(path: Option<PathBuf>, kind: LoadErrorKind) -> Self {
        LoadError { path, kind }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(path) => write!(f, "{}: ", path.display())?,
            None => write!(f, "<memory>: ")?,
        }
        match &self.kind {
            LoadErrorKind::Io(e) => write!(f, "cannot read: {e}"),
            LoadErrorKind::Obj(e) => write!(f, "invalid OBJ: {e}"),
            LoadErrorKind::TooManyVertices(n) => {
                write!(f, "{n} vertices do not fit 32-bit indices")
            }
        }
    }
}

impl std::error::Error for LoadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            LoadErrorKind::Io(e) => Some(e),
            LoadErrorKind::Obj(e) => Some(e),
            LoadErrorKind::TooManyVertices(_) => None,
        }
    }
}

impl From<LoadError> for io::Error {
    /// Keeps the message (with the path); I/O errors keep their `io::ErrorKind`, others become
    /// `InvalidData`.
    fn from(e: LoadError) -> Self {
        let kind = match &e.kind {
            LoadErrorKind::Io(io) => io.kind(),
            _ => io::ErrorKind::InvalidData,
        };
        io::Error::new(kind, e)
    }
}

//! Reading an input file within the limits.

use super::FormatError;
use grid::Limits;
use std::path::Path;

/// The bytes of the file at `path` within [`Limits::max_file_bytes`].
pub fn read_limited(path: &Path, limits: &Limits) -> Result<Vec<u8>, FormatError> {
    limits.read_file(path).map_err(|e| match e {
        grid::ReadError::Limit(source) => FormatError::Limit {
            path: path.to_path_buf(),
            source,
        },
        grid::ReadError::Io(source) => FormatError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => FormatError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(other.to_string()),
        },
    })
}

//! Writing a file so that readers see the old contents or the new, never a partial file.

use crate::PerformError;
use std::path::Path;

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path` (atomic
/// on one file system, which the same directory guarantees).
///
/// # Errors
/// [`PerformError::Io`] if the temporary file cannot be written or renamed, or `path` names
/// no file.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PerformError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PerformError::Io { path, source }
    };
    let name = path.file_name().ok_or_else(|| {
        io(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path names no file",
        ))
    })?;
    let tmp = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        // Best effort: the rename's error is the one worth reporting.
        let _ = std::fs::remove_file(&tmp);
        io(path)(e)
    })
}

#[cfg(test)]
mod tests {
    use super::write_atomic;

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("perform-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("out.csv");
        write_atomic(&file, b"old").unwrap();
        write_atomic(&file, b"new").unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_directory_is_an_io_error_naming_the_temporary() {
        let file = std::env::temp_dir().join("perform-no-such-dir/sub/out.csv");
        let err = write_atomic(&file, b"x").unwrap_err();
        assert!(
            matches!(err, crate::PerformError::Io { ref path, .. } if path.ends_with(".out.csv.".to_string() + &std::process::id().to_string() + ".tmp"))
        );
    }
}

//! Writing outputs atomically: to a temporary name in the same folder, then
//! renamed, so that an interrupted or failed run never leaves a half-written file.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An output that could not be written; its message names the path.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The folder to write into cannot be created.
    #[error("{}: cannot create folder: {source}", .dir.display())]
    CreateFolder {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The path ends in no file name (`out/..`, `/`).
    #[error("{}: not a file name", .path.display())]
    NotAFileName {
        /// The path.
        path: PathBuf,
    },
    /// Writing, syncing or renaming the file failed.
    #[error("{}: cannot write: {source}", .path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Writes `path` atomically with the bytes `write` produces. The error names the path.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|source| WriteError::CreateFolder {
        dir: dir.clone(),
        source,
    })?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if name.is_empty() {
        return Err(WriteError::NotAFileName {
            path: path.to_path_buf(),
        });
    }
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let file = std::fs::File::create(&tmp)?;
        let mut buffered = std::io::BufWriter::new(file);
        write(&mut buffered)?;
        let file = buffered.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        WriteError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_neither_file_nor_temporary() {
        let dir = std::env::temp_dir().join(format!("solar-uav-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.csv");
        let r = write_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("interrupted"))
        });
        let e = r.unwrap_err();
        assert!(
            e.to_string()
                .starts_with(&format!("{}: cannot write: ", path.display())),
            "{e}"
        );
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_atomically(&path, |w| w.write_all(b"whole")).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "whole");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

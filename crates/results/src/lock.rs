//! The exclusive lock a run or a report holds on its output folder.

use crate::files::LOCK_FILE;

/// Why a folder's lock could not be taken.
#[derive(Debug)]
pub enum LockError {
    /// Another process holds it.
    Busy,
    /// Creating the folder or the lock file failed.
    Io(std::path::PathBuf, std::io::Error),
}

/// Creates `dir` and takes the exclusive lock of its [`LOCK_FILE`], held until the returned file
/// is dropped (or the process ends, however it ends); another holder is an error, not a wait.
///
/// A lock found taken is tried again for [`LOCK_RETRY`]: the lock belongs to the open file,
/// which a child process forked by another thread shares until it executes its program (the
/// descriptor is close-on-exec), so a folder just released by this process can look busy for
/// that moment. A run that really holds the folder holds it for far longer.
pub fn lock_folder(dir: &std::path::Path) -> Result<std::fs::File, LockError> {
    std::fs::create_dir_all(dir).map_err(|e| LockError::Io(dir.to_path_buf(), e))?;
    let path = dir.join(LOCK_FILE);
    // A lock file planted as a symbolic link (or anything but a regular file) is refused, not
    // followed: opening it would create or lock a file wherever it points.
    let not_regular = || {
        LockError::Io(
            path.clone(),
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the lock file is not a regular file (a symbolic link?); remove it",
            ),
        )
    };
    if let Ok(meta) = std::fs::symlink_metadata(&path) {
        if !meta.file_type().is_file() {
            return Err(not_regular());
        }
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| LockError::Io(path.clone(), e))?;
    // The file opened is the one the folder holds: a link planted between the check and the
    // open is caught here (it was followed, but nothing is written through it).
    {
        use std::os::unix::fs::MetadataExt;
        let opened = file
            .metadata()
            .map_err(|e| LockError::Io(path.clone(), e))?;
        match std::fs::symlink_metadata(&path) {
            Ok(m)
                if m.file_type().is_file()
                    && m.ino() == opened.ino()
                    && m.dev() == opened.dev() => {}
            _ => return Err(not_regular()),
        }
    }
    let deadline = std::time::Instant::now() + LOCK_RETRY;
    loop {
        match file.try_lock() {
            Ok(()) => return Ok(file),
            Err(std::fs::TryLockError::WouldBlock) if std::time::Instant::now() < deadline => {
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            Err(std::fs::TryLockError::WouldBlock) => return Err(LockError::Busy),
            Err(std::fs::TryLockError::Error(e)) => return Err(LockError::Io(path, e)),
        }
    }
}

/// How long [`lock_folder`] tries again a lock it finds taken before calling the folder busy.
pub const LOCK_RETRY: std::time::Duration = std::time::Duration::from_millis(250);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_file_planted_as_a_symbolic_link_is_refused_not_followed() {
        let dir = std::env::temp_dir().join(format!("cablebench-lock-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("target-file");
        std::os::unix::fs::symlink(&target, dir.join(LOCK_FILE)).unwrap();
        let e = lock_folder(&dir).unwrap_err();
        assert!(
            matches!(&e, LockError::Io(_, cause) if cause.to_string().contains("not a regular file")),
            "{e:?}"
        );
        assert!(!target.exists(), "the link was followed");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_locked_folder_refuses_a_second_lock_until_released() {
        let dir = std::env::temp_dir().join(format!("cablebench-lock-{}", std::process::id()));
        let first = lock_folder(&dir).unwrap();
        assert!(matches!(lock_folder(&dir), Err(LockError::Busy)));
        drop(first);
        assert!(lock_folder(&dir).is_ok());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

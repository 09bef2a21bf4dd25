//! Outputs written beside their destination and renamed into place when complete, and the
//! list of those being written, so that a run stopped by a signal can remove them.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};
use swingtwist_core::{Error, Result};

/// The outputs being written: each one's temporary file and destination.
static PARTIAL: Mutex<Vec<(PathBuf, PathBuf)>> = Mutex::new(Vec::new());

fn partial() -> MutexGuard<'static, Vec<(PathBuf, PathBuf)>> {
    // A panic while the list was held leaves it intact: take it as it is.
    PARTIAL.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn forget(list: &mut Vec<(PathBuf, PathBuf)>, tmp: &Path) {
    list.retain(|(p, _)| p != tmp);
}

/// Removes the temporary files of every output being written, and returns those outputs'
/// destinations (left as they were). For a process about to exit on a signal: the list stays
/// locked, so that no output begins or is renamed into place after this; a caller that went
/// on would block at its next output.
pub fn remove_partial_outputs() -> Vec<PathBuf> {
    let list = partial();
    let removed =
        list.iter().filter(|(tmp, _)| std::fs::remove_file(tmp).is_ok()).map(|(_, dest)| dest.clone()).collect();
    std::mem::forget(list);
    removed
}

/// An output file written beside its destination and renamed into place by `commit`;
/// dropped uncommitted, it leaves nothing behind.
pub(super) struct AtomicOutput {
    /// `None` once committed.
    tmp: Option<tempfile::NamedTempFile>,
    dest: PathBuf,
}

impl AtomicOutput {
    pub(super) fn create(dest: &Path) -> Result<Self> {
        let dir = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".swingtwist-").suffix(".partial");
        // A temporary file is private (0600); the output should get the usual mode (0666 less
        // the umask), as any file the user creates.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        if !dir.is_dir() {
            let what = if dir.exists() { "is not a directory" } else { "does not exist" };
            return Err(Error::Output {
                path: dest.to_path_buf(),
                message: format!("the directory {} {what}", dir.display()),
            });
        }
        let mut list = partial();
        // The OS's error alone: tempfile's adds the temporary file's name, which is no name of
        // the user's.
        // tempfile keeps the OS's error only in its message, before " at path ".
        let os_error = |e: std::io::Error| {
            let text = e.to_string();
            let message = text.split(" at path ").next().unwrap_or(&text).to_string();
            std::io::Error::new(e.kind(), message)
        };
        let tmp = builder.tempfile_in(dir).map_err(|e| Error::io(dest, os_error(e)))?;
        list.push((tmp.path().to_path_buf(), dest.to_path_buf()));
        Ok(AtomicOutput { tmp: Some(tmp), dest: dest.to_path_buf() })
    }

    fn tmp(&self) -> &tempfile::NamedTempFile {
        self.tmp.as_ref().expect("an output is written only before its commit")
    }

    pub(super) fn file(&self) -> Result<File> {
        self.tmp().as_file().try_clone().map_err(|e| self.error(e))
    }

    pub(super) fn error(&self, e: std::io::Error) -> Error {
        Error::io(&self.dest, e)
    }

    pub(super) fn commit(mut self) -> Result<()> {
        self.tmp().as_file().sync_all().map_err(|e| self.error(e))?;
        let tmp = self.tmp.take().expect("committed once");
        // Renamed with the list held: an interrupt either removes the file first or finds it
        // in place.
        let mut list = partial();
        forget(&mut list, tmp.path());
        tmp.persist(&self.dest).map_err(|e| Error::io(&self.dest, e.error))?;
        Ok(())
    }
}

impl Drop for AtomicOutput {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            let mut list = partial();
            forget(&mut list, tmp.path());
            drop(tmp);
        }
    }
}

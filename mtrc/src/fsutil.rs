//! File-system helpers. [`write_atomic`] is how every command writes an
//! output file: the bytes go to a temporary file in the same directory,
//! which is renamed over the target only once it is complete, so a failed
//! or interrupted command never leaves a partial or stale output behind.
//! A symbolic link is followed (the file it names is replaced, the link
//! stays), and an output that is not a regular file — `/dev/null`, a
//! terminal, a named pipe — is written to in place, as a shell
//! redirection would, instead of being replaced by a file (a pipe with no
//! reader waits for one, as with a redirection).
use std::io::Write;
use std::path::{Path, PathBuf};

/// Links followed at most before giving up (as the kernel's `ELOOP`).
const MAX_LINKS: usize = 40;

/// Writes `bytes` to `path` atomically (temporary file in the same
/// directory, flushed and synced, then renamed). On any failure the
/// temporary file is removed and `path` is untouched. `path` may be a
/// symbolic link (its target, which need not exist yet, is written) or an
/// existing file that is not a regular file nor a directory (written in
/// place: a device or a pipe cannot be replaced atomically, nor should it
/// be).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    // `metadata` follows links as opening the path would, the kernel's
    // own links (`/dev/stdout`) included.
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() && !m.is_dir() => {
            let mut f = std::fs::OpenOptions::new().write(true).open(path)?;
            f.write_all(bytes).and_then(|_| f.flush())
        }
        Ok(m) if m.is_file() => replace_file(&std::fs::canonicalize(path)?, bytes),
        // Not there yet (perhaps named by a dangling link), or a folder
        // (the rename then fails and says so).
        _ => replace_file(&follow_links(path)?, bytes),
    }
}

/// `path` with every symbolic link in its last component followed (a
/// relative link is taken from the link's folder), for a path that does
/// not exist yet; `path` itself when it is not a link.
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&at)?;
                at = match at.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("more than {MAX_LINKS} symbolic links to follow"),
    ))
}

/// [`write_atomic`] for a path that is not a link: a temporary file
/// renamed over it.
fn replace_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path.file_name().ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "output path has no file name",
        )
    })?;
    let mut n = 0u32;
    let (tmp, mut f) = loop {
        let mut name = std::ffi::OsString::from(".");
        name.push(file_name);
        name.push(format!(".tmp{}-{n}", std::process::id()));
        let tmp = dir.join(name);
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 100 => n += 1,
            Err(e) => return Err(e),
        }
    };
    let result = f.write_all(bytes).and_then(|_| f.sync_all()).and_then(|_| {
        drop(f);
        std::fs::rename(&tmp, path)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces_and_cleans_up() {
        let dir = std::env::temp_dir().join(format!("mtrc-fsutil-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.bin");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        // Renaming onto a directory fails: the temp file must not stay.
        let d = dir.join("adir");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("x"), b"x").unwrap();
        assert!(write_atomic(&d, b"three").is_err());
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 2, "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The folder's names, sorted (to see that no temporary file stayed).
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[cfg(unix)]
    #[test]
    fn a_link_is_followed_and_kept() {
        let dir = std::env::temp_dir().join(format!("mtrc-fsutil-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("real")).unwrap();
        std::fs::write(dir.join("real/out.mtr"), b"old").unwrap();
        // A relative link to a link, and a link whose target does not exist yet.
        std::os::unix::fs::symlink("real/out.mtr", dir.join("one")).unwrap();
        std::os::unix::fs::symlink("one", dir.join("two")).unwrap();
        std::os::unix::fs::symlink("real/new.mtr", dir.join("dangling")).unwrap();
        write_atomic(&dir.join("two"), b"new").unwrap();
        write_atomic(&dir.join("dangling"), b"made").unwrap();
        for link in ["one", "two", "dangling"] {
            let m = std::fs::symlink_metadata(dir.join(link)).unwrap();
            assert!(m.file_type().is_symlink(), "{link} is no longer a link");
        }
        assert_eq!(std::fs::read(dir.join("real/out.mtr")).unwrap(), b"new");
        assert_eq!(std::fs::read(dir.join("real/new.mtr")).unwrap(), b"made");
        assert_eq!(names(&dir.join("real")), ["new.mtr", "out.mtr"]);
        // A loop of links is an error, not a hang.
        std::os::unix::fs::symlink("b", dir.join("a")).unwrap();
        std::os::unix::fs::symlink("a", dir.join("b")).unwrap();
        assert!(write_atomic(&dir.join("a"), b"x").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_named_pipe_is_written_to_not_replaced() {
        let dir = std::env::temp_dir().join(format!("mtrc-fsutil-fifo-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo (coreutils) runs");
        assert!(made.success(), "mkfifo {}", fifo.display());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        // Before joining: were the pipe replaced, the reader would wait on
        // it for ever, and the test would hang instead of failing.
        use std::os::unix::fs::FileTypeExt;
        let m = std::fs::symlink_metadata(&fifo).unwrap();
        assert!(m.file_type().is_fifo(), "the pipe was replaced by a file");
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert_eq!(names(&dir), ["pipe"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

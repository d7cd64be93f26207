//! Output files that appear complete or not at all.
//!
//! An [`OutputFile`] is written under a hidden temporary name in the output directory
//! (`.NAME.partial`) and renamed to `NAME` only by [`OutputFile::commit`], after its contents are
//! flushed and synced. Dropped without a commit (an error midway, a panic), it removes its
//! temporary file. So an interrupted or failed run never leaves a truncated file under a name that
//! looks complete; renaming within one directory replaces an older file atomically.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written; see the module docs.
#[derive(Debug)]
pub struct OutputFile {
    writer: Option<BufWriter<File>>,
    partial: PathBuf,
    path: PathBuf,
}

impl OutputFile {
    /// Starts writing `dir/name` (under a temporary name until [`commit`](Self::commit)).
    pub fn create(dir: &Path, name: &str) -> io::Result<Self> {
        let partial = dir.join(format!(".{name}.partial"));
        let file = File::create(&partial)?;
        Ok(Self {
            writer: Some(BufWriter::new(file)),
            partial,
            path: dir.join(name),
        })
    }

    /// The final path of the file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the file to its final name.
    pub fn commit(mut self) -> io::Result<PathBuf> {
        if let Some(writer) = self.writer.take() {
            let file = writer
                .into_inner()
                .map_err(io::IntoInnerError::into_error)?;
            file.sync_all()?;
        }
        std::fs::rename(&self.partial, &self.path)?;
        Ok(std::mem::take(&mut self.path))
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.writer {
            Some(w) => w.write(buf),
            None => Err(io::Error::other("the output file is already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.writer {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            // Best effort: the temporary name is hidden and marked partial either way.
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

/// Writes `contents` to `dir/name` through an [`OutputFile`].
pub fn write_file(dir: &Path, name: &str, contents: &[u8]) -> io::Result<PathBuf> {
    let mut f = OutputFile::create(dir, name)?;
    f.write_all(contents)?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> crate::scratch::Scratch {
        let dir = crate::scratch::Scratch::new(&format!("output-{name}"));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn uncommitted_file_leaves_nothing() {
        let dir = scratch("uncommitted");
        {
            let mut f = OutputFile::create(&dir, "a.csv").unwrap();
            f.write_all(b"t,H\n0,1\n").unwrap();
        }
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    }

    #[test]
    fn committed_file_replaces_an_older_one() {
        let dir = scratch("committed");
        std::fs::write(dir.join("a.csv"), b"old").unwrap();
        let mut f = OutputFile::create(&dir, "a.csv").unwrap();
        f.write_all(b"new").unwrap();
        // Until the commit, the old file is what a reader sees.
        assert_eq!(std::fs::read(dir.join("a.csv")).unwrap(), b"old");
        f.commit().unwrap();
        assert_eq!(std::fs::read(dir.join("a.csv")).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    }
}

//! Raw byte captures (`.bin`, and `.fdr` text handed byte for byte to its decoder): no times.

use std::io::{ErrorKind, Read};
use std::path::{Path, PathBuf};

use super::{ByteSource, CHUNK_BYTES, Chunk, InputError};

/// Reads a file as raw bytes, [`CHUNK_BYTES`] at a time; every byte has time `None`.
pub struct RawReader<R> {
    inner: R,
    path: PathBuf,
    offset: u64,
    buf: Vec<u8>,
}

impl<R: Read> RawReader<R> {
    /// Wrap a reader; `path` is used in messages.
    pub fn new(inner: R, path: &Path) -> Self {
        RawReader {
            inner,
            path: path.to_owned(),
            offset: 0,
            buf: vec![0; CHUNK_BYTES],
        }
    }
}

impl<R: Read> ByteSource for RawReader<R> {
    fn read_chunk(&mut self, chunk: &mut Chunk) -> Result<bool, InputError> {
        loop {
            match self.inner.read(&mut self.buf) {
                Ok(0) => return Ok(false),
                Ok(n) => {
                    chunk.bytes.extend_from_slice(&self.buf[..n]);
                    chunk.times.resize(chunk.bytes.len(), None);
                    self.offset += n as u64;
                    return Ok(true);
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(error) => {
                    return Err(InputError::Io {
                        path: self.path.clone(),
                        error,
                    });
                }
            }
        }
    }

    fn file_bytes_read(&self) -> u64 {
        self.offset
    }

    fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_everything_without_times() {
        let data: Vec<u8> = (0..200_000u32).map(|i| (i % 251) as u8).collect();
        let mut r = RawReader::new(&data[..], Path::new("x.bin"));
        let mut chunk = Chunk::default();
        while r.read_chunk(&mut chunk).unwrap() {}
        assert_eq!(chunk.bytes, data);
        assert!(chunk.times.iter().all(Option::is_none));
        assert_eq!(r.file_bytes_read(), 200_000);
    }
}

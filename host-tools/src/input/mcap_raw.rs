//! Raw bytes recorded in an MCAP file by `wigbench ingest` (topic `/raw/<name>`, JSON
//! [`RawMessage`]s: receive time of the first byte and the bytes in base64), read back as a
//! capture so `replay` and `decode` can re-decode a live run.
//!
//! Streaming: the file is read through the mcap crate's sans-io [`LinearReader`] in
//! [`CHUNK_BYTES`] reads (the whole file is never loaded). Every byte of a message gets the
//! message's time. Which topic: `FILE.mcap@NAME` selects `/raw/NAME`; a bare `FILE.mcap`
//! takes the first `/raw/...` topic and is an error if a second one appears (name one). A
//! file that ends early (a killed recorder) is read up to its last complete record.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader};

use super::{ByteSource, CHUNK_BYTES, Chunk, InputError, Position};
use crate::recording::RawMessage;

/// Streaming reader of one `/raw/<name>` topic of an MCAP file.
pub struct McapRawReader<R> {
    inner: R,
    path: PathBuf,
    reader: LinearReader,
    wanted: Option<String>,
    chosen: Option<u16>,
    topics: HashMap<u16, String>,
    consumed: u64,
    messages: u64,
    done: bool,
}

impl<R: Read> McapRawReader<R> {
    /// Read topic `/raw/<name>` (`None`: the only raw topic) from `inner`.
    pub fn new(inner: R, path: &Path, name: Option<&str>) -> Self {
        McapRawReader {
            inner,
            path: path.to_owned(),
            reader: LinearReader::new(),
            wanted: name.map(|n| format!("/raw/{n}")),
            chosen: None,
            topics: HashMap::new(),
            consumed: 0,
            messages: 0,
            done: false,
        }
    }

    fn err(&self, message: String) -> InputError {
        InputError::content(&self.path, Position::Offset(self.consumed), message)
    }
}

impl<R: Read> ByteSource for McapRawReader<R> {
    fn read_chunk(&mut self, chunk: &mut Chunk) -> Result<bool, InputError> {
        if self.done {
            return Ok(false);
        }
        let start = chunk.len();
        while chunk.len() - start < CHUNK_BYTES {
            let Some(event) = self.reader.next_event() else {
                self.done = true;
                break;
            };
            let event = match event {
                Ok(e) => e,
                Err(mcap::McapError::UnexpectedEof) => {
                    // A recorder killed mid-write: keep everything up to here.
                    self.done = true;
                    break;
                }
                Err(e) => {
                    let e = e.to_string();
                    return Err(self.err(format!("bad MCAP data: {e}")));
                }
            };
            match event {
                LinearReadEvent::ReadRequest(need) => {
                    let buf = self.reader.insert(need.max(CHUNK_BYTES));
                    let n = loop {
                        match self.inner.read(buf) {
                            Ok(n) => break n,
                            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                            Err(error) => {
                                return Err(InputError::Io {
                                    path: self.path.clone(),
                                    error,
                                });
                            }
                        }
                    };
                    self.reader.notify_read(n);
                    self.consumed += n as u64;
                }
                LinearReadEvent::Record { opcode, data } => {
                    let record = match mcap::parse_record(opcode, data) {
                        Ok(r) => r,
                        Err(e) => {
                            let e = e.to_string();
                            return Err(self.err(format!("bad MCAP record: {e}")));
                        }
                    };
                    match record {
                        mcap::records::Record::Channel(c) if c.topic.starts_with("/raw/") => {
                            self.topics.insert(c.id, c.topic.clone());
                        }
                        mcap::records::Record::Message { header, data } => {
                            let Some(topic) = self.topics.get(&header.channel_id) else {
                                continue;
                            };
                            match (&self.wanted, self.chosen) {
                                (Some(w), _) if w != topic => continue,
                                (None, Some(id)) if id != header.channel_id => {
                                    let (a, b) = (
                                        self.topics.get(&id).cloned().unwrap_or_default(),
                                        topic.clone(),
                                    );
                                    return Err(self.err(format!(
                                        "several raw inputs ({a}, {b}): name one as FILE.mcap@NAME"
                                    )));
                                }
                                _ => self.chosen = Some(header.channel_id),
                            }
                            let parsed: Result<RawMessage, _> = serde_json::from_slice(&data);
                            let msg = parsed
                                .ok()
                                .and_then(|m| m.bytes().map(|b| (m.time_s, b)))
                                .filter(|(t, _)| t.is_finite());
                            let Some((time_s, bytes)) = msg else {
                                return Err(self.err(format!(
                                    "message {} on {topic}: expected {{\"time_s\": seconds, \"data\": base64}}",
                                    header.sequence
                                )));
                            };
                            self.messages += 1;
                            for b in bytes {
                                chunk.push(b, Some(time_s));
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
        if self.done && self.messages == 0 {
            let what = self.wanted.clone().unwrap_or_else(|| "/raw/...".to_owned());
            return Err(self.err(format!("no messages on {what}")));
        }
        Ok(!self.done)
    }

    fn file_bytes_read(&self) -> u64 {
        self.consumed
    }

    fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recording::Recorder;

    fn recording(truncate: usize) -> Vec<u8> {
        let mut out = std::io::Cursor::new(Vec::new());
        let mut rec = Recorder::new(&mut out, Path::new("b.mcap")).unwrap();
        // Two KISS frames of kiss-blheli32.hex.txt (lines 6-7), received 32 ms apart.
        rec.write_raw("esc0", 1.0, &[0x21, 0x04, 0xD9, 0x00, 0x0E])
            .unwrap();
        rec.write_raw("gps", 1.01, b"$GP").unwrap();
        rec.write_raw("esc0", 1.032, &[0x00, 0x1A, 0x01, 0x42, 0xBA])
            .unwrap();
        rec.finish().unwrap();
        let mut v = out.into_inner();
        v.truncate(v.len() - truncate);
        v
    }

    fn read(data: &[u8], name: Option<&str>) -> Result<Chunk, InputError> {
        let mut r = McapRawReader::new(data, Path::new("b.mcap"), name);
        let mut c = Chunk::default();
        while r.read_chunk(&mut c)? {}
        Ok(c)
    }

    #[test]
    fn reads_one_raw_topic_with_times() {
        let data = recording(0);
        let c = read(&data, Some("esc0")).unwrap();
        assert_eq!(
            c.bytes,
            vec![0x21, 0x04, 0xD9, 0x00, 0x0E, 0x00, 0x1A, 0x01, 0x42, 0xBA]
        );
        assert_eq!(c.times[4], Some(1.0));
        assert_eq!(c.times[5], Some(1.032));
        assert_eq!(read(&data, Some("gps")).unwrap().bytes, b"$GP".to_vec());
        let e = read(&data, None).unwrap_err().to_string();
        assert!(
            e.contains("several raw inputs (/raw/esc0, /raw/gps)"),
            "{e}"
        );
        let e = read(&data, Some("nope")).unwrap_err().to_string();
        assert!(e.starts_with("b.mcap: byte offset"), "{e}");
        assert!(e.contains("no messages on /raw/nope"), "{e}");
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        let e = read(b"not an mcap file at all", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("b.mcap: byte offset"), "{e}");
    }
}

//! Chunk files that can be checked on their own: each carries its
//! identity and a digest of its content.
//!
//! A chunk file is one header line and the chunk's content (CSV rows or
//! JSON lines):
//!
//! ```text
//! twotail-chunk {"run":"<64 hex>","index":3,"units":[1536,2048],"bytes":98304,"blake3":"<64 hex>"}
//! <content, `bytes` bytes>
//! ```
//!
//! `run` is the BLAKE3 digest of the run's manifest text (so of the format,
//! the version, the stage, the chunking and the whole job), `index` the
//! chunk's number, `units` its range of units of work, `bytes` and
//! `blake3` the length and the BLAKE3 digest of the content. Reading a
//! chunk back checks all five against what the run expects, so a chunk of
//! another run (or of the same job chunked otherwise), a chunk moved to
//! another index, a truncated chunk and an edited one are refused, even when
//! the manifest is gone; the job then checks the keys of its rows (ratio,
//! frequency, sample index) against the ones its units imply.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// The first word of a chunk file.
pub const MAGIC: &str = "twotail-chunk";

/// The BLAKE3 digest of `bytes`, as 64 hex digits.
pub fn digest(bytes: &[u8]) -> String {
    blake3::hash(bytes).to_hex().to_string()
}

/// What a chunk says of itself: the header line's JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Head {
    run: String,
    index: usize,
    units: [usize; 2],
    bytes: usize,
    blake3: String,
}

/// What a chunk must be: of the run `run` (its digest), number `index`,
/// holding the units `units`.
#[derive(Debug, Clone)]
pub struct Identity<'a> {
    /// The digest of the run's manifest text.
    pub run: &'a str,
    /// The chunk's number.
    pub index: usize,
    /// Its units of work.
    pub units: Range<usize>,
}

impl Identity<'_> {
    /// The header line (with its newline) of a chunk whose content is
    /// `content`.
    pub fn header(&self, content: &[u8]) -> Vec<u8> {
        let head = Head {
            run: self.run.to_string(),
            index: self.index,
            units: [self.units.start, self.units.end],
            bytes: content.len(),
            blake3: digest(content),
        };
        let mut line = format!("{MAGIC} ").into_bytes();
        line.extend(serde_json::to_vec(&head).expect("a chunk head serialises"));
        line.push(b'\n');
        line
    }

    /// The offset of the content in the chunk file `file`, after checking
    /// its header against this identity and its content against the
    /// header's length and digest (`name` labels the error, which says what
    /// is wrong).
    pub fn check(&self, name: &str, file: &[u8]) -> Result<usize> {
        let bad = |message: String| Error::InvalidInput {
            name: name.into(),
            message,
        };
        let end = file
            .iter()
            .position(|&b| b == b'\n')
            .filter(|&n| n <= 1024)
            .ok_or_else(|| bad("not a chunk of twotail (no header line)".into()))?;
        let line = std::str::from_utf8(&file[..end]).unwrap_or("");
        let head: Head = line
            .strip_prefix(MAGIC)
            .and_then(|j| serde_json::from_str(j.trim()).ok())
            .ok_or_else(|| bad("not a chunk of twotail (no valid header line)".into()))?;
        if head.run != self.run {
            return Err(bad(format!(
                "belongs to another run (run {}, this run is {}): a chunk of another robot, grid, model or chunking",
                short(&head.run),
                short(self.run)
            )));
        }
        if head.index != self.index || head.units != [self.units.start, self.units.end] {
            return Err(bad(format!(
                "is chunk {} (units {}..{}), found where chunk {} (units {}..{}) belongs",
                head.index,
                head.units[0],
                head.units[1],
                self.index,
                self.units.start,
                self.units.end
            )));
        }
        let content = &file[end + 1..];
        if content.len() != head.bytes {
            return Err(bad(format!(
                "holds {} bytes where its header says {}: truncated or appended to",
                content.len(),
                head.bytes
            )));
        }
        if digest(content) != head.blake3 {
            return Err(bad(
                "its content does not match its BLAKE3 digest: edited or damaged".into(),
            ));
        }
        Ok(end + 1)
    }
}

/// The first 12 hex digits of a digest, for messages.
fn short(d: &str) -> &str {
    &d[..d.len().min(12)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(index: usize, units: Range<usize>) -> Identity<'static> {
        Identity {
            run: "aa11",
            index,
            units,
        }
    }

    #[test]
    fn a_chunk_passes_its_own_check_and_fails_every_tamper() {
        let content = b"1.0,2.0\n3.0,4.0\n";
        let mut file = id(2, 4..6).header(content);
        file.extend_from_slice(content);
        let at = id(2, 4..6).check("c", &file).unwrap();
        assert_eq!(&file[at..], content);
        let err = |ident: Identity, f: &[u8]| ident.check("c", f).unwrap_err().to_string();
        let other = Identity {
            run: "bb22",
            ..id(2, 4..6)
        };
        assert!(err(other, &file).contains("another run"));
        assert!(err(id(3, 6..8), &file).contains("found where chunk 3"));
        assert!(err(id(2, 4..7), &file).contains("found where chunk 2 (units 4..7)"));
        let mut edited = file.clone();
        let last = edited.len() - 2;
        edited[last] = b'5';
        assert!(err(id(2, 4..6), &edited).contains("BLAKE3"));
        let mut appended = file.clone();
        appended.extend_from_slice(b"garbage\n");
        assert!(err(id(2, 4..6), &appended).contains("appended"));
        assert!(err(id(2, 4..6), &file[..file.len() - 3]).contains("truncated"));
        assert!(err(id(2, 4..6), content).contains("not a chunk"));
        assert!(err(id(2, 4..6), b"").contains("not a chunk"));
        // The digest is BLAKE3's (its published value for "abc").
        assert_eq!(
            digest(b"abc"),
            "6437b3ac38465133ffb63b75273a8db548c558465d79db03fd359c6cd5bd9d85"
        );
    }
}

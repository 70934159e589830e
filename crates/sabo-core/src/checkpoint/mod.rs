//! Checkpoints: everything that decides a world's future, as bytes, and
//! back (issue 9).
//!
//! A [`Checkpoint`] is a list of named sections. The core writes one,
//! `core` ([`world`]): every particle's components with its contact lists
//! in their order (spring history, warm starts, ages), every wall with its
//! motion, the clock, the run control, the diagnostics and the guards'
//! state. Plugins add their own sections through
//! [`crate::Simulation::add_checkpoint_part`] (each load kind its entities,
//! through serde: [`crate::loads::saved`]); the runner adds its own (output
//! schedules) with [`Checkpoint::insert`]. Restoring a checkpoint into a
//! world built from the same scenario makes it step bit for bit as the
//! world it was taken from.
//!
//! The file format ([`Checkpoint::to_bytes`]), version `FORMAT_VERSION`:
//!
//! | bytes | what |
//! | --- | --- |
//! | 8 | magic `SABOCKPT` |
//! | 4 | format version (u32, little-endian) |
//! | 8 | payload length in bytes (u64) |
//! | 4 | CRC-32 (IEEE) of the payload (u32) |
//! | n | payload: section count (u64), then per section its name and its bytes, each with a u64 length |
//!
//! A truncated file fails the length check, a changed byte the checksum:
//! [`Checkpoint::from_bytes`] says which.

pub mod codec;
pub mod world;

pub use codec::{Decoder, Encoder};

/// The checkpoint format version this build writes and reads. Version 2
/// (issue 8) stores each contact's compact record ([`crate::ContactState`]:
/// history, warm start, forces, report detail) instead of its whole
/// geometry; version 3 (issue 15) stores a back pressure's fixed top of
/// the loaded range (the storage sand's height) where version 2 had an
/// optional one (none: the fill's top, each step); version 4 (issue 17)
/// moves the boundary loads out of the core's section into one section
/// per load kind, written through serde ([`crate::loads::saved`]);
/// version 5 (issue 18) stores each particle's stable id beside its state,
/// which is kept in index order (the order of the last reordering,
/// [`crate::reorder`]). Files of other versions are refused.
pub(crate) const FORMAT_VERSION: u32 = 5;

/// The first bytes of every checkpoint.
pub(crate) const MAGIC: &[u8; 8] = b"SABOCKPT";

/// Magic, version, length and checksum.
const HEADER_LEN: usize = 8 + 4 + 8 + 4;

/// The name of the core's section.
pub const CORE_SECTION: &str = "core";

/// Why a checkpoint cannot be read or restored.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckpointError {
    /// The bytes do not start with `MAGIC`.
    NotACheckpoint,
    /// Written by another format version.
    Version {
        /// The version in the file.
        found: u32,
    },
    /// Fewer (or more) bytes than the header announces: a truncated file.
    Truncated {
        /// Bytes the header announces (header included).
        expected: u64,
        /// Bytes there are.
        found: u64,
    },
    /// The payload's CRC-32 differs from the stored one: corrupt bytes.
    Checksum {
        /// The stored checksum.
        stored: u32,
        /// The checksum of the bytes read.
        computed: u32,
    },
    /// The payload does not decode.
    Malformed(String),
    /// The checkpoint does not fit the world it is restored into.
    Mismatch(String),
}

impl std::fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotACheckpoint => write!(f, "not a sabo checkpoint (no `SABOCKPT` header)"),
            Self::Version { found } => write!(
                f,
                "checkpoint format version {found}; this sabo reads version {FORMAT_VERSION} only \
                 (a checkpoint from another sabo version cannot be resumed: start the run again)"
            ),
            Self::Truncated { expected, found } => {
                write!(
                    f,
                    "truncated: the header announces {expected} bytes, the file has {found}"
                )
            }
            Self::Checksum { stored, computed } => write!(
                f,
                "corrupt: checksum {computed:08x} of the contents differs from the stored {stored:08x}"
            ),
            Self::Malformed(s) => write!(f, "malformed: {s}"),
            Self::Mismatch(s) => write!(f, "does not fit this world: {s}"),
        }
    }
}

impl std::error::Error for CheckpointError {}

/// A checkpoint: named sections of bytes, in insertion order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Checkpoint {
    sections: Vec<(String, Vec<u8>)>,
}

impl Checkpoint {
    /// An empty checkpoint.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds (or replaces) the section `name`.
    pub fn insert(&mut self, name: &str, bytes: Vec<u8>) {
        match self.sections.iter_mut().find(|(n, _)| n == name) {
            Some((_, b)) => *b = bytes,
            None => self.sections.push((name.to_string(), bytes)),
        }
    }

    /// The section `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        self.sections.iter().find(|(n, _)| n == name).map(|(_, b)| b.as_slice())
    }

    /// The section names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.sections.iter().map(|(n, _)| n.as_str())
    }

    /// The file bytes: header, then payload (see the module docs).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut payload = Encoder::new();
        payload.len(self.sections.len());
        for (name, bytes) in &self.sections {
            payload.str(name);
            payload.bytes(bytes);
        }
        let payload = payload.into_bytes();
        let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// Reads a checkpoint, checking magic, version, length and checksum
    /// before decoding anything.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, CheckpointError> {
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(CheckpointError::NotACheckpoint);
        }
        let mut header = Decoder::new(&bytes[MAGIC.len()..], "checkpoint header");
        let truncated = |_| CheckpointError::Truncated {
            expected: HEADER_LEN as u64,
            found: bytes.len() as u64,
        };
        let version = header.u32().map_err(truncated)?;
        if version != FORMAT_VERSION {
            return Err(CheckpointError::Version { found: version });
        }
        let length = header.u64().map_err(truncated)?;
        let stored = header.u32().map_err(truncated)?;
        let expected = (HEADER_LEN as u64).saturating_add(length);
        if bytes.len() as u64 != expected {
            return Err(CheckpointError::Truncated {
                expected,
                found: bytes.len() as u64,
            });
        }
        let payload = &bytes[HEADER_LEN..];
        let computed = crc32fast::hash(payload);
        if computed != stored {
            return Err(CheckpointError::Checksum { stored, computed });
        }
        let mut d = Decoder::new(payload, "checkpoint payload");
        // A section is at least its two lengths.
        let count = d.len(16)?;
        let mut sections = Vec::with_capacity(count);
        for _ in 0..count {
            let name = d.str()?;
            let data = d.bytes()?.to_vec();
            sections.push((name, data));
        }
        if !d.is_done() {
            return Err(d.error("bytes after the last section"));
        }
        Ok(Self { sections })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        let mut c = Checkpoint::new();
        c.insert("core", vec![1, 2, 3, 4, 5]);
        c.insert("runner", b"{\"x\": 1}".to_vec());
        c
    }

    #[test]
    fn round_trip_keeps_sections_in_order() {
        let c = sample();
        let back = Checkpoint::from_bytes(&c.to_bytes()).unwrap();
        assert_eq!(back, c);
        assert_eq!(back.names().collect::<Vec<_>>(), ["core", "runner"]);
    }

    /// Every truncation and every single-bit flip is detected: the length
    /// check catches the first, CRC-32 every error burst up to 32 bits.
    #[test]
    fn every_truncation_and_bit_flip_is_caught() {
        let bytes = sample().to_bytes();
        for n in 0..bytes.len() {
            assert!(Checkpoint::from_bytes(&bytes[..n]).is_err(), "truncated to {n}");
        }
        for k in 0..bytes.len() {
            for bit in 0..8 {
                let mut b = bytes.clone();
                b[k] ^= 1 << bit;
                assert!(Checkpoint::from_bytes(&b).is_err(), "byte {k} bit {bit}");
            }
        }
    }

    #[test]
    fn errors_say_what_is_wrong() {
        let bytes = sample().to_bytes();
        let mut flipped = bytes.clone();
        *flipped.last_mut().unwrap() ^= 0xff;
        assert!(matches!(
            Checkpoint::from_bytes(&flipped),
            Err(CheckpointError::Checksum { .. })
        ));
        assert!(matches!(
            Checkpoint::from_bytes(&bytes[..bytes.len() - 1]),
            Err(CheckpointError::Truncated { .. })
        ));
        let mut version = bytes.clone();
        version[8] = 99;
        assert_eq!(
            Checkpoint::from_bytes(&version),
            Err(CheckpointError::Version { found: 99 })
        );
        assert_eq!(Checkpoint::from_bytes(b"hello"), Err(CheckpointError::NotACheckpoint));
        // Version 1 (contacts with their whole geometry, before issue 8's
        // compact record), version 2 (a back pressure's top optional,
        // before issue 15 fixed it) and version 3 (the loads in the core's
        // section, before issue 17's section per load kind) and version 4
        // (no particle ids, before issue 18's reordering) are refused with
        // both versions named.
        for v in [1u32, 2, 3, 4] {
            let mut old = bytes.clone();
            old[8..12].copy_from_slice(&v.to_le_bytes());
            let err = Checkpoint::from_bytes(&old).unwrap_err();
            assert_eq!(err, CheckpointError::Version { found: v });
            let text = err.to_string();
            assert!(
                text.contains(&format!("version {v};")) && text.contains("reads version 5"),
                "{text}"
            );
        }
    }
}

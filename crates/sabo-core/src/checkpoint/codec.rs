//! The byte codec of checkpoints: little-endian fixed-width numbers, `f64`
//! as its raw bits (so a value comes back bit for bit, NaN payloads and
//! signed zeros included), lengths before lists and strings.

use glam::DVec2;

use super::CheckpointError;

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    /// An empty buffer.
    pub fn new() -> Self {
        Self::default()
    }

    /// The bytes written.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }

    /// One byte.
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }

    /// A `u32`, little-endian.
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A `u64`, little-endian.
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A length or count (as `u64`).
    pub fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }

    /// A bool as one byte.
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }

    /// An `f64` as its bits.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// A vector, x then y.
    pub fn vec2(&mut self, v: DVec2) {
        self.f64(v.x);
        self.f64(v.y);
    }

    /// An optional `f64`: a presence byte, then the value.
    pub(crate) fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        if let Some(v) = v {
            self.f64(v);
        }
    }

    /// Bytes with their length.
    pub fn bytes(&mut self, b: &[u8]) {
        self.len(b.len());
        self.bytes.extend_from_slice(b);
    }

    /// A string (UTF-8) with its length.
    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
}

/// Reads values back in the order an [`Encoder`] wrote them; every read
/// checks that the bytes are there.
#[derive(Debug)]
pub struct Decoder<'a> {
    bytes: &'a [u8],
    at: usize,
    what: &'static str,
}

impl<'a> Decoder<'a> {
    /// A reader of `bytes`; `what` names them in errors.
    pub fn new(bytes: &'a [u8], what: &'static str) -> Self {
        Self { bytes, at: 0, what }
    }

    /// An error at the current place.
    pub fn error(&self, msg: impl std::fmt::Display) -> CheckpointError {
        CheckpointError::Malformed(format!("{} at byte {}: {msg}", self.what, self.at))
    }

    /// True when every byte has been read.
    pub(crate) fn is_done(&self) -> bool {
        self.at == self.bytes.len()
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| self.error(format!("{n} more bytes expected, {} left", self.bytes.len() - self.at)))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], CheckpointError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    /// One byte.
    pub fn u8(&mut self) -> Result<u8, CheckpointError> {
        Ok(self.take(1)?[0])
    }

    /// A `u32`.
    pub fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    /// A `u64`.
    pub fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    /// A length or count, checked against the bytes left (each element
    /// takes at least `min_size` bytes), so a corrupt length cannot ask for
    /// a huge allocation.
    pub fn len(&mut self, min_size: usize) -> Result<usize, CheckpointError> {
        let n = self.u64()?;
        let left = (self.bytes.len() - self.at) as u64;
        if n.saturating_mul(min_size.max(1) as u64) > left {
            return Err(self.error(format!("a length of {n} does not fit in the {left} bytes left")));
        }
        Ok(n as usize)
    }

    /// A bool (one byte, 0 or 1).
    pub fn bool(&mut self) -> Result<bool, CheckpointError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(self.error(format!("a bool must be 0 or 1, found {b}"))),
        }
    }

    /// An `f64` from its bits.
    pub fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// A vector.
    pub fn vec2(&mut self) -> Result<DVec2, CheckpointError> {
        Ok(DVec2::new(self.f64()?, self.f64()?))
    }

    /// An optional `f64`.
    pub(crate) fn opt_f64(&mut self) -> Result<Option<f64>, CheckpointError> {
        Ok(if self.bool()? { Some(self.f64()?) } else { None })
    }

    /// Bytes with their length.
    pub fn bytes(&mut self) -> Result<&'a [u8], CheckpointError> {
        let n = self.len(1)?;
        self.take(n)
    }

    /// A string.
    pub fn str(&mut self) -> Result<String, CheckpointError> {
        let b = self.bytes()?;
        String::from_utf8(b.to_vec()).map_err(|e| self.error(format!("not UTF-8: {e}")))
    }
}

//! OMG CDR (XCDR version 1, "plain" CDR), the encoding ROS 2 puts on the wire for every message: primitives
//! at their natural alignment counted from the start of the payload (after the 4-byte encapsulation header,
//! which the transport writes and strips), a `string` as a `u32` length that counts the closing NUL, the
//! bytes and the NUL, a sequence (`T[]`) as a `u32` count then its elements, a fixed array (`T[N]`) as its
//! elements alone. The writer encodes little-endian (what every ROS 2 middleware sends); the reader takes
//! both byte orders. Reading never panics: a short, oversized or non-UTF-8 field is a [`CdrError`].

use std::fmt;

/// Why a payload could not be decoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CdrError {
    /// Byte offset in the payload where decoding stopped.
    pub at: usize,
    /// What was wrong there.
    pub what: &'static str,
}

impl fmt::Display for CdrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at byte {}", self.what, self.at)
    }
}

impl std::error::Error for CdrError {}

/// Builds a little-endian CDR payload.
#[derive(Clone, Debug, Default)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl CdrWriter {
    /// An empty payload.
    pub fn new() -> Self {
        Self::default()
    }

    /// The encoded bytes.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    fn align(&mut self, n: usize) {
        while self.buf.len() % n != 0 {
            self.buf.push(0);
        }
    }

    /// An `int8` (or `uint8`, `bool` as 0/1).
    pub fn i8(&mut self, v: i8) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float32`.
    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A sequence's (or string's) length.
    pub fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    /// A `string` (UTF-8, NUL-terminated, the length counts the NUL).
    pub fn string(&mut self, s: &str) {
        self.len(s.len() + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A `float32[]`.
    pub fn f32_seq(&mut self, v: &[f32]) {
        self.len(v.len());
        for &x in v {
            self.f32(x);
        }
    }

    /// An `int8[]`.
    pub fn i8_seq(&mut self, v: &[i8]) {
        self.len(v.len());
        self.buf.extend(v.iter().map(|&x| x.to_le_bytes()[0]));
    }

    /// A `float64[N]` (fixed array: no count).
    pub fn f64_array(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }
}

/// Reads a CDR payload of either byte order.
#[derive(Clone, Debug)]
pub struct CdrReader<'a> {
    buf: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl<'a> CdrReader<'a> {
    /// A reader of `buf` (the payload after the encapsulation header) in the given byte order.
    pub fn new(buf: &'a [u8], big_endian: bool) -> Self {
        Self {
            buf,
            pos: 0,
            big_endian,
        }
    }

    fn fail<T>(&self, what: &'static str) -> Result<T, CdrError> {
        Err(CdrError { at: self.pos, what })
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], CdrError> {
        let pad = (N - self.pos % N) % N;
        let start = self.pos + pad;
        match self.buf.get(start..start + N) {
            Some(bytes) => {
                self.pos = start + N;
                let mut out = [0u8; N];
                out.copy_from_slice(bytes);
                if self.big_endian {
                    out.reverse();
                }
                Ok(out)
            }
            None => self.fail("the message ends inside a field"),
        }
    }

    /// An `int8`.
    pub fn i8(&mut self) -> Result<i8, CdrError> {
        self.take::<1>().map(i8::from_le_bytes)
    }

    /// A `uint32`.
    pub fn u32(&mut self) -> Result<u32, CdrError> {
        self.take::<4>().map(u32::from_le_bytes)
    }

    /// An `int32`.
    pub fn i32(&mut self) -> Result<i32, CdrError> {
        self.take::<4>().map(i32::from_le_bytes)
    }

    /// A `float32`.
    pub fn f32(&mut self) -> Result<f32, CdrError> {
        self.take::<4>().map(f32::from_le_bytes)
    }

    /// A `float64`.
    pub fn f64(&mut self) -> Result<f64, CdrError> {
        self.take::<8>().map(f64::from_le_bytes)
    }

    /// A sequence count whose `elem`-byte elements must fit in what is left (so that a corrupt count
    /// cannot make the reader allocate more than the message holds).
    pub fn len(&mut self, elem: usize) -> Result<usize, CdrError> {
        let n = self.u32()? as usize;
        let left = self.buf.len().saturating_sub(self.pos);
        if n.saturating_mul(elem.max(1)) > left {
            return self.fail("a sequence is longer than the message");
        }
        Ok(n)
    }

    /// A `string`.
    pub fn string(&mut self) -> Result<String, CdrError> {
        let n = self.len(1)?;
        if n == 0 {
            return self.fail("a string has no terminating NUL");
        }
        let bytes = &self.buf[self.pos..self.pos + n];
        if bytes[n - 1] != 0 {
            return self.fail("a string has no terminating NUL");
        }
        let s = std::str::from_utf8(&bytes[..n - 1]).map_err(|_| CdrError {
            at: self.pos,
            what: "a string is not UTF-8",
        })?;
        self.pos += n;
        Ok(s.to_owned())
    }

    /// A `float32[]`.
    pub fn f32_seq(&mut self) -> Result<Vec<f32>, CdrError> {
        let n = self.len(4)?;
        (0..n).map(|_| self.f32()).collect()
    }

    /// An `int8[]`.
    pub fn i8_seq(&mut self) -> Result<Vec<i8>, CdrError> {
        let n = self.len(1)?;
        let out = self.buf[self.pos..self.pos + n].iter().map(|&b| b as i8).collect();
        self.pos += n;
        Ok(out)
    }

    /// A `float64[N]`.
    pub fn f64_array<const N: usize>(&mut self) -> Result<[f64; N], CdrError> {
        let mut out = [0.0; N];
        for x in &mut out {
            *x = self.f64()?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_counts_from_the_payload_start_and_both_byte_orders_read() {
        let mut w = CdrWriter::new();
        w.i8(-3);
        w.f64(1.5);
        w.string("ab");
        w.f32(2.0);
        let bytes = w.into_bytes();
        // 1 byte, 7 pad, 8 of f64, 4 length + "ab\0", 1 pad, 4 of f32.
        assert_eq!(bytes.len(), 1 + 7 + 8 + 4 + 3 + 1 + 4);
        let mut r = CdrReader::new(&bytes, false);
        assert_eq!(r.i8(), Ok(-3));
        assert_eq!(r.f64(), Ok(1.5));
        assert_eq!(r.string().as_deref(), Ok("ab"));
        assert_eq!(r.f32(), Ok(2.0));
        let be = [0u8, 0, 0, 7];
        assert_eq!(CdrReader::new(&be, true).u32(), Ok(7));
    }

    #[test]
    fn corrupt_input_is_an_error_not_a_panic() {
        let huge = [0xffu8, 0xff, 0xff, 0x7f, 1, 2];
        assert!(CdrReader::new(&huge, false).f32_seq().is_err());
        assert!(CdrReader::new(&huge, false).string().is_err());
        let no_nul = [2u8, 0, 0, 0, b'a', b'b'];
        assert!(CdrReader::new(&no_nul, false).string().is_err());
        let bad_utf8 = [2u8, 0, 0, 0, 0xff, 0];
        assert!(CdrReader::new(&bad_utf8, false).string().is_err());
        assert!(CdrReader::new(&[1, 2], false).f64().is_err());
        assert!(CdrReader::new(&[0, 0, 0, 0], false).string().is_err());
    }
}

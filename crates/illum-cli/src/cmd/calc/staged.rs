//! The writer `calc --json FILE` serialises the document into: a fixed staging buffer whose
//! short writes (serde_json writes each separator and each formatted number on its own, a
//! million of them for a 1000 × 1000 grid) are copied by fixed-size moves instead of a
//! `memcpy` call each, passed on in chunks of [`STAGE`] bytes. The bytes are exactly those
//! written to it, in order.

use std::io::{self, Write};

/// Bytes staged before they are passed on: at least the capacity of the file's `BufWriter`
/// (1 MiB, `output::write_file_with`), which then passes each chunk straight through.
const STAGE: usize = 2 << 20;

/// Longest write copied by fixed-size moves; longer ones are copied by `copy_from_slice`.
const SHORT: usize = 32;

/// A staging buffer in front of `inner` (see the module documentation). Call
/// [`Write::flush`] at the end: dropping it does not pass the staged bytes on.
pub(crate) struct Staged<'a, W: Write> {
    /// The staging buffer, [`STAGE`] bytes plus room for one short write.
    buf: Box<[u8]>,
    /// Bytes of `buf` in use.
    len: usize,
    inner: &'a mut W,
}

impl<'a, W: Write> Staged<'a, W> {
    /// An empty staging buffer in front of `inner`.
    pub(crate) fn new(inner: &'a mut W) -> Staged<'a, W> {
        Staged {
            buf: vec![0; STAGE + SHORT].into_boxed_slice(),
            len: 0,
            inner,
        }
    }

    /// Passes the staged bytes on.
    #[inline(never)]
    fn drain(&mut self) -> io::Result<()> {
        self.inner.write_all(&self.buf[..self.len])?;
        self.len = 0;
        Ok(())
    }
}

impl<W: Write> Write for Staged<'_, W> {
    #[inline]
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        self.write_all(b).map(|()| b.len())
    }

    // Always inlined: serde_json calls it twice per number.
    #[inline(always)]
    fn write_all(&mut self, b: &[u8]) -> io::Result<()> {
        if self.len + b.len() > STAGE {
            self.drain()?;
        }
        if b.len() > SHORT {
            if b.len() >= STAGE {
                return self.inner.write_all(b);
            }
            self.buf[self.len..self.len + b.len()].copy_from_slice(b);
        } else {
            copy_short(&mut self.buf[self.len..self.len + b.len()], b);
        }
        self.len += b.len();
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.drain()?;
        self.inner.flush()
    }
}

/// Copies `src` (at most [`SHORT`] bytes) into `dst` (the same length) by two fixed-size
/// moves that overlap where the length is not their sum, as a `memcpy` does inside, but
/// inlined.
#[inline(always)]
fn copy_short(dst: &mut [u8], src: &[u8]) {
    let n = src.len();
    if n >= 16 {
        dst[..16].copy_from_slice(&src[..16]);
        dst[n - 16..].copy_from_slice(&src[n - 16..]);
    } else if n >= 8 {
        dst[..8].copy_from_slice(&src[..8]);
        dst[n - 8..].copy_from_slice(&src[n - 8..]);
    } else if n >= 4 {
        dst[..4].copy_from_slice(&src[..4]);
        dst[n - 4..].copy_from_slice(&src[n - 4..]);
    } else if n > 0 {
        dst[0] = src[0];
        dst[n / 2] = src[n / 2];
        dst[n - 1] = src[n - 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes of every length from 0 to 3 × SHORT, and one longer than the stage, come out
    /// unchanged and in order, across several drains.
    #[test]
    fn passes_every_byte_on_in_order() {
        let mut expected = Vec::new();
        let mut out = Vec::new();
        {
            let mut w = Staged::new(&mut out);
            let mut k = 0u32;
            while expected.len() < 3 * STAGE {
                let n = (k as usize * 7) % (3 * SHORT + 1);
                let piece: Vec<u8> = (0..n).map(|i| (k as usize * 31 + i) as u8).collect();
                w.write_all(&piece).unwrap();
                expected.extend_from_slice(&piece);
                k += 1;
            }
            let long: Vec<u8> = (0..STAGE + 5).map(|i| (i % 251) as u8).collect();
            w.write_all(&long).unwrap();
            expected.extend_from_slice(&long);
            w.write_all(b",").unwrap();
            expected.push(b',');
            w.flush().unwrap();
        }
        assert_eq!(out.len(), expected.len());
        assert!(out == expected);
    }
}

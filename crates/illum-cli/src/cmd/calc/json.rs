//! `illum calc --json FILE`: the results document with the grids' values formatted on the
//! worker threads. The bytes are exactly `serde_json::to_writer(&results)`'s: the document
//! is serialised by serde_json with every grid's `values` left empty (a small text), and
//! each grid's values, formatted by serde_json in contiguous pieces side by side, are put
//! into its empty array. A fine grid's values are most of the document (1000 × 1000 points:
//! 18 MB), and formatting them is then most of the time spent writing it.

use illum::calc::Results;
use rayon::prelude::*;
use std::io::{self, Write};

/// The key of a grid's values with an empty array, as serde_json writes it. In serde_json's
/// output this text can only be a key `values` with the value `[]`: a `"` inside a string
/// is written `\"`, so the opening quote opens a string, and the string `values` followed by
/// `:` is a key.
const EMPTY_VALUES: &[u8] = br#""values":[]"#;

/// Values per formatted piece: about 1.2 MB of text, more than the file writer's 1 MB
/// buffer, so a piece goes to the file without being copied into it; a 1000 × 1000 grid
/// makes 16 pieces for the threads to share.
const PIECE: usize = 1 << 16;

/// The document's bytes, in order: written one after the other they are
/// `serde_json::to_vec(results)`. `results`' values are taken out while the rest is
/// serialised and put back before returning.
pub(crate) fn document(results: &mut Results) -> serde_json::Result<Vec<Vec<u8>>> {
    let values: Vec<Vec<f64>> = results
        .grids
        .iter_mut()
        .map(|g| std::mem::take(&mut g.values))
        .collect();
    let skeleton = serde_json::to_vec(&*results);
    for (g, v) in results.grids.iter_mut().zip(values) {
        g.values = v;
    }
    let skeleton = skeleton?;
    let marks = empty_values_at(&skeleton);
    if marks.len() != results.grids.len() {
        // Not expected; the plain serialisation stays correct.
        return Ok(vec![serde_json::to_vec(&*results)?]);
    }
    let mut parts = Vec::with_capacity(3 * marks.len() + 1);
    let mut from = 0;
    for (&at, g) in marks.iter().zip(&results.grids) {
        // Up to and including the `[`; the `]` and what follows come with the next part.
        let open = at + EMPTY_VALUES.len() - 1;
        parts.push(skeleton[from..open].to_vec());
        parts.extend(formatted(&g.values)?);
        from = open;
    }
    parts.push(skeleton[from..].to_vec());
    Ok(parts)
}

/// Writes [`document`]'s parts to `w`.
pub(crate) fn write_parts(w: &mut impl Write, parts: &[Vec<u8>]) -> io::Result<()> {
    parts.iter().try_for_each(|p| w.write_all(p))
}

/// Where `EMPTY_VALUES` starts in `text`, in order.
fn empty_values_at(text: &[u8]) -> Vec<usize> {
    text.windows(EMPTY_VALUES.len())
        .enumerate()
        .filter(|(_, w)| *w == EMPTY_VALUES)
        .map(|(i, _)| i)
        .collect()
}

/// `values` as serde_json writes the inside of their array (`a,b,c`), in pieces of
/// [`PIECE`] values formatted in parallel, with the separating commas.
fn formatted(values: &[f64]) -> serde_json::Result<Vec<Vec<u8>>> {
    let pieces: Vec<Vec<u8>> = values
        .par_chunks(PIECE)
        .enumerate()
        .map(|(k, chunk)| {
            // `[a,b]` for the piece; its `[` becomes the comma after the previous piece.
            let mut text = Text::with_room(25 * chunk.len() + 2);
            serde_json::to_writer(&mut text, chunk)?;
            let mut text = text.into_bytes();
            text.pop();
            if k == 0 {
                text.remove(0);
            } else {
                text[0] = b',';
            }
            Ok(text)
        })
        .collect::<serde_json::Result<_>>()?;
    Ok(pieces)
}

/// A growing text for serde_json to write into, the short writes (a number, a comma)
/// copied by fixed-size moves instead of a `memcpy` call each: the bytes live in a buffer
/// kept larger than the text by at least [`Text::SLACK`].
struct Text {
    buf: Vec<u8>,
    len: usize,
}

impl Text {
    /// Room kept after the text, bytes: a write of up to this many is two fixed moves.
    const SLACK: usize = 32;

    fn with_room(bytes: usize) -> Text {
        Text {
            buf: vec![0; bytes + Self::SLACK],
            len: 0,
        }
    }

    fn into_bytes(mut self) -> Vec<u8> {
        self.buf.truncate(self.len);
        self.buf
    }

    #[inline(always)]
    fn put(&mut self, b: &[u8]) {
        let (n, at) = (b.len(), self.len);
        if self.buf.len() < at + n + Self::SLACK {
            self.buf.resize(2 * (at + n) + Self::SLACK, 0);
        }
        let dst = &mut self.buf[at..];
        // Two overlapping moves of a fixed size cover any length in [size, 2 × size].
        match n {
            16..=32 => {
                dst[..16].copy_from_slice(&b[..16]);
                dst[n - 16..n].copy_from_slice(&b[n - 16..]);
            }
            8..=15 => {
                dst[..8].copy_from_slice(&b[..8]);
                dst[n - 8..n].copy_from_slice(&b[n - 8..]);
            }
            _ => dst[..n].copy_from_slice(b),
        }
        self.len = at + n;
    }
}

impl Write for Text {
    #[inline(always)]
    fn write(&mut self, b: &[u8]) -> io::Result<usize> {
        self.put(b);
        Ok(b.len())
    }

    #[inline(always)]
    fn write_all(&mut self, b: &[u8]) -> io::Result<()> {
        self.put(b);
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illum::calc::{GridResults, Results};

    fn joined(results: &mut Results) -> Vec<u8> {
        document(results).unwrap().concat()
    }

    /// A document of three grids (one empty, one of several pieces with awkward numbers, one
    /// named like the marker) and points: the same bytes as serde_json's.
    #[test]
    fn the_document_is_serde_jsons_bytes() {
        let text = r#"{"schema":1,"scene":"s","quantity":"illuminance","unit":"lx",
            "grids":[],"points":[]}"#;
        let mut r: Results = serde_json::from_str(text).unwrap();
        let grid = |name: &str, values: Vec<f64>| {
            let g = format!(
                r#"{{"name":{},"points":[1,1],"values":[],"min":0.0,"max":0.0,
                "mean":0.0,"u0":0.0,"ud":0.0}}"#,
                serde_json::to_string(name).unwrap()
            );
            let mut g: GridResults = serde_json::from_str(&g).unwrap();
            g.values = values;
            g
        };
        let many: Vec<f64> = (0..3 * PIECE + 7)
            .map(|i| (i as f64 * 0.731).sin() * 10f64.powi((i % 41) as i32 - 20))
            .collect();
        r.grids.push(grid("empty", vec![]));
        r.grids.push(grid(r#""values":[]"#, many));
        r.grids.push(grid("one", vec![1.0 / 3.0]));
        let expected = serde_json::to_vec(&r).unwrap();
        assert_eq!(joined(&mut r), expected);
        // The values are back in place.
        assert_eq!(serde_json::to_vec(&r).unwrap(), expected);
        assert_eq!(r.grids[1].values.len(), 3 * PIECE + 7);
    }

    /// Writes of every length from 0 to 40 bytes, past the first room, keep every byte.
    #[test]
    fn text_keeps_writes_of_any_length() {
        let mut t = Text::with_room(5);
        let mut expected = Vec::new();
        for n in 0..=40u8 {
            let piece: Vec<u8> = (0..n).map(|i| b'a' + (i + n) % 26).collect();
            t.write_all(&piece).unwrap();
            expected.extend_from_slice(&piece);
        }
        assert_eq!(t.into_bytes(), expected);
    }
}

//! `illum calc --json FILE`: the results document with the grids' values formatted on the
//! worker threads while the text before them is written. The bytes are exactly
//! `serde_json::to_writer(&results)`'s: the document is serialised by serde_json with every
//! grid's `values` left empty (a small text), and each grid's values, formatted as
//! serde_json formats numbers (its float formatter, zmij, called directly) in contiguous
//! pieces side by side, are written into its empty array. A fine grid's values are most of
//! the document (1000 × 1000 points: 18 MB), and formatting them is then most of the time
//! spent writing it. The pieces are formatted a batch at a time into two sets of buffers
//! used in turn (one batch written while the next is formatted), so the text never lies in
//! memory whole: the same 1.6 MB of buffers are reused, not 18 MB of fresh pages (each a
//! page fault) written once.

use illum::calc::Results;
use rayon::prelude::*;
use std::io::{self, BufWriter, Write};

/// The key of a grid's values with an empty array, as serde_json writes it. In serde_json's
/// output this text can only be a key `values` with the value `[]`: a `"` inside a string
/// is written `\"`, so the opening quote opens a string, and the string `values` followed by
/// `:` is a key.
const EMPTY_VALUES: &[u8] = br#""values":[]"#;

/// Values per formatted piece: about 150 kB of text, so that a batch of pieces and the
/// batch being written stay in the processor's caches.
const PIECE: usize = 1 << 13;

/// Pieces formatted together (in parallel) while the previous batch is written.
const BATCH: usize = 4;

/// The results document ready to be written: serde_json's text of the results with every
/// grid's values left out, and where each grid's values go.
pub(crate) struct Document {
    /// The text, with `"values":[]` per grid (or the whole document when `marks` is empty).
    skeleton: Vec<u8>,
    /// Per grid, in order, the offset of the `]` of its empty values in `skeleton`; empty
    /// when the skeleton is the whole document.
    marks: Vec<usize>,
}

/// The document of `results`. Their values are taken out while the rest is serialised and
/// put back before returning.
pub(crate) fn document(results: &mut Results) -> serde_json::Result<Document> {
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
    let marks: Vec<usize> = empty_values_at(&skeleton)
        .into_iter()
        .map(|at| at + EMPTY_VALUES.len() - 1)
        .collect();
    if marks.len() != results.grids.len() {
        // Not expected; the plain serialisation stays correct.
        return Ok(Document {
            skeleton: serde_json::to_vec(&*results)?,
            marks: Vec::new(),
        });
    }
    Ok(Document { skeleton, marks })
}

impl Document {
    /// Writes the document to `w`: `serde_json::to_writer(results)`'s bytes, for the
    /// `results` this document was made of. The values' text goes to `w`'s inner writer
    /// directly (after flushing `w`), not through its buffer.
    pub(crate) fn write<W: Write + Send>(
        &self,
        results: &Results,
        w: &mut BufWriter<W>,
    ) -> io::Result<()> {
        let mut from = 0;
        if !self.marks.is_empty() {
            let mut buffers = [Batch::default(), Batch::default()];
            for (&at, g) in self.marks.iter().zip(&results.grids) {
                w.write_all(&self.skeleton[from..at])?;
                w.flush()?;
                write_values(&g.values, w.get_mut(), &mut buffers)?;
                from = at;
            }
        }
        w.write_all(&self.skeleton[from..])
    }
}

/// Where `EMPTY_VALUES` starts in `text`, in order.
fn empty_values_at(text: &[u8]) -> Vec<usize> {
    text.windows(EMPTY_VALUES.len())
        .enumerate()
        .filter(|(_, w)| *w == EMPTY_VALUES)
        .map(|(i, _)| i)
        .collect()
}

/// Writes `values` to `out` as serde_json writes the inside of their array (`a,b,c`): in
/// batches of [`BATCH`] pieces of [`PIECE`] values, each batch formatted in parallel into
/// one of `buffers` while the previous one, in the other, is written.
fn write_values<W: Write + Send>(
    values: &[f64],
    out: &mut W,
    buffers: &mut [Batch; 2],
) -> io::Result<()> {
    let [ready, next] = buffers;
    let mut batches = values.chunks(BATCH * PIECE);
    let Some(first) = batches.next() else {
        return Ok(());
    };
    ready.format(first, true);
    for chunk in batches {
        let (written, ()) = rayon::join(|| ready.write_to(&mut *out), || next.format(chunk, false));
        written?;
        std::mem::swap(ready, next);
    }
    ready.write_to(out)
}

/// The text of up to [`BATCH`] consecutive pieces of values.
#[derive(Default)]
struct Batch {
    /// Per piece, `,a,b,c` (`a,b,c` for the very first piece of the values). Buffers are
    /// kept from batch to batch.
    pieces: Vec<Text>,
    /// The pieces in use.
    used: usize,
}

impl Batch {
    /// Formats `values` (at most [`BATCH`] × [`PIECE`] of them) in parallel, one piece per
    /// task; `first`: they begin the array (no comma before them).
    fn format(&mut self, values: &[f64], first: bool) {
        let count = values.len().div_ceil(PIECE);
        while self.pieces.len() < count {
            self.pieces.push(Text::with_room(25 * PIECE + 1));
        }
        self.used = count;
        self.pieces[..count]
            .par_iter_mut()
            .zip(values.par_chunks(PIECE))
            .enumerate()
            .for_each(|(k, (text, chunk))| {
                text.len = 0;
                let mut number = zmij::Buffer::new();
                if !first || k > 0 {
                    text.put(b",");
                }
                for (i, &v) in chunk.iter().enumerate() {
                    if i > 0 {
                        text.put_byte(b',');
                    }
                    text.put(json_number(&mut number, v));
                }
            });
    }

    /// Writes the pieces in use to `out`.
    fn write_to(&self, out: &mut impl Write) -> io::Result<()> {
        for text in &self.pieces[..self.used] {
            out.write_all(&text.buf[..text.len])?;
        }
        Ok(())
    }
}

/// `v` as serde_json writes an `f64`: `null` when not finite, else zmij's shortest text
/// that reads back as `v` (serde_json's `CompactFormatter::write_f64`; the tests compare
/// with serde_json's own bytes, so a serde_json that formats otherwise fails them).
#[inline(always)]
fn json_number(buffer: &mut zmij::Buffer, v: f64) -> &[u8] {
    if v.is_finite() {
        buffer.format_finite(v).as_bytes()
    } else {
        b"null"
    }
}

/// A growing text, the short writes (a number, a comma) copied by fixed-size moves instead
/// of a `memcpy` call each: the bytes live in a buffer kept larger than the text by at least
/// [`Text::SLACK`].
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

    /// Appends one byte (the room kept after the text holds it).
    #[inline(always)]
    fn put_byte(&mut self, b: u8) {
        self.buf[self.len] = b;
        self.len += 1;
        if self.buf.len() < self.len + Self::SLACK {
            self.buf.resize(2 * self.len + Self::SLACK, 0);
        }
    }

    /// Appends `b`.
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

#[cfg(test)]
mod tests {
    use super::*;
    use illum::calc::{GridResults, Results};

    /// The document written through a `BufWriter` of `capacity` bytes.
    fn joined(results: &mut Results, capacity: usize) -> Vec<u8> {
        let doc = document(results).unwrap();
        let mut w = BufWriter::with_capacity(capacity, Vec::new());
        doc.write(results, &mut w).unwrap();
        w.into_inner().unwrap()
    }

    /// A document of four grids (one empty, one of several batches of pieces with awkward
    /// numbers, one named like the marker, one of a single value) and points: the same bytes
    /// as serde_json's, through a buffer smaller or larger than a piece.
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
        // Two whole batches, then one of a whole piece and a short one.
        let mut many: Vec<f64> = (0..(2 * BATCH + 1) * PIECE + 7)
            .map(|i| (i as f64 * 0.731).sin() * 10f64.powi((i % 41) as i32 - 20))
            .collect();
        // Signed zero, the least subnormal, the extremes, and what serde_json writes `null`
        // (not in a results document, but written alike), each the first value of a piece.
        let special = [
            -0.0,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for (k, v) in special.into_iter().enumerate() {
            many[k * PIECE] = v;
        }
        r.grids.push(grid("empty", vec![]));
        r.grids.push(grid(r#""values":[]"#, many));
        r.grids.push(grid("one", vec![1.0 / 3.0]));
        r.grids
            .push(grid("exactly a batch", vec![0.5; BATCH * PIECE]));
        let expected = serde_json::to_vec(&r).unwrap();
        assert_eq!(joined(&mut r, 16), expected);
        assert_eq!(joined(&mut r, 1 << 20), expected);
        // The values are back in place.
        assert_eq!(serde_json::to_vec(&r).unwrap(), expected);
        assert_eq!(r.grids[1].values.len(), (2 * BATCH + 1) * PIECE + 7);
    }

    /// Names that hold the marker's text, quotes, backslashes and a newline, in grids and in
    /// the scene's name: the marks are the grids' own (one per grid, none taken from a
    /// name), and the document is serde_json's bytes.
    #[test]
    fn names_that_look_like_the_marker_are_not_taken_for_it() {
        let text = r#"{"schema":1,"scene":"s \"values\":[] \\","quantity":"illuminance",
            "unit":"lx","grids":[],"points":[]}"#;
        let mut r: Results = serde_json::from_str(text).unwrap();
        let names = [
            r#""values":[]"#,
            r#"\""#,
            "a\\nb\n\"values\":[]\n",
            r#"x","values":[],"y":""#,
            "\\",
        ];
        for (k, name) in names.iter().enumerate() {
            let g = format!(
                r#"{{"name":{},"points":[1,1],"values":[],"min":0.0,"max":0.0,
                "mean":0.0,"u0":0.0,"ud":0.0}}"#,
                serde_json::to_string(name).unwrap()
            );
            let mut g: GridResults = serde_json::from_str(&g).unwrap();
            g.values = vec![k as f64 + 0.25; k + 1];
            r.grids.push(g);
        }
        let doc = document(&mut r).unwrap();
        assert_eq!(doc.marks.len(), names.len(), "the skeleton's marks");
        let expected = serde_json::to_vec(&r).unwrap();
        assert_eq!(joined(&mut r, 7), expected);
        let back: Results = serde_json::from_slice(&expected).unwrap();
        let got: Vec<&str> = back.grids.iter().map(|g| g.name.as_str()).collect();
        assert_eq!(got, names);
    }

    /// Writes of every length from 0 to 40 bytes, each followed by single bytes, past the
    /// first room, keep every byte.
    #[test]
    fn text_keeps_writes_of_any_length() {
        let mut t = Text::with_room(5);
        let mut expected = Vec::new();
        for n in 0..=40u8 {
            let piece: Vec<u8> = (0..n).map(|i| b'a' + (i + n) % 26).collect();
            t.put(&piece);
            expected.extend_from_slice(&piece);
            for b in (b'0'..=b'9').take(usize::from(n % 3)) {
                t.put_byte(b);
                expected.push(b);
            }
        }
        assert_eq!(&t.buf[..t.len], expected);
    }
}

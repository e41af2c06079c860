//! File input shared by every reader: one error type that names the file, line and field
//! ([`FileError`]), one size-limited reader that refuses what is not a regular file
//! ([`read_bytes`], [`read_text`], [`read_utf8`]), one text decoder that names what it found
//! ([`decode`]), and [`printable`], which makes text taken from a file safe to print.
//!
//! The limit is on the bytes actually read, not on what the file's metadata claims (devices
//! and FIFOs report a length of 0); a path that is not a regular file (a device, a FIFO, a
//! socket, a directory — also through a symbolic link) is refused before it is opened, so
//! reading never hangs on a FIFO nor grows without bound on `/dev/zero`.
//!
//! Text: UTF-8 (with or without a byte-order mark) is read as is, other bytes as Latin-1
//! (which older photometric files use) or refused ([`read_utf8`], for formats that are UTF-8 by
//! definition); UTF-16 is refused with a message that names it; lines that end in CR alone
//! (classic Mac OS) are read as lines.
//!
//! ```
//! use illum::io::{read_text, FileError};
//! let e: FileError = read_text("/dev/zero".as_ref(), 1024, "scene").unwrap_err();
//! assert!(e.message.contains("not a regular file"));
//! ```

use std::borrow::Cow;
use std::fmt::Write as _;
use std::io::Read;
use std::path::{Path, PathBuf};

/// A problem in an input file: which file, where, and what is wrong.
///
/// Its message is printable: control characters and terminal escape sequences in any of the
/// fields are shown escaped ([`printable`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", file_error_text(path, *line, field, message))]
pub struct FileError {
    /// The file, as given (or resolved against the file that named it).
    pub path: PathBuf,
    /// 1-based line; 0 for the file as a whole.
    pub line: usize,
    /// The field, key or statement ("file" for the file as a whole).
    pub field: String,
    /// What is wrong and what is expected.
    pub message: String,
}

impl FileError {
    /// An error about the file as a whole (line 0, field "file").
    pub fn whole(path: &Path, message: impl Into<String>) -> FileError {
        FileError::at(path, 0, "file", message)
    }

    /// An error at a line and field.
    pub fn at(
        path: &Path,
        line: usize,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> FileError {
        FileError {
            path: path.to_path_buf(),
            line,
            field: field.into(),
            message: message.into(),
        }
    }
}

/// `path:line: field: message`, printable; an error about the whole file (line 0, field
/// "file") is `path: message` (it read `weather: file: is a directory`).
fn file_error_text(path: &Path, line: usize, field: &str, message: &str) -> String {
    let mut t = printable(&path.display().to_string()).into_owned();
    if line > 0 {
        let _ = write!(t, ":{line}");
    }
    if line > 0 || field != "file" {
        let _ = write!(t, ": {}", printable(field));
    }
    let _ = write!(t, ": {}", printable(message));
    t
}

/// Why bytes are not text a reader can use.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EncodingError {
    /// UTF-16 text (a byte-order mark, or NUL bytes between the characters).
    #[error("the file is UTF-16 ({0}) encoded: save it as UTF-8 (or ASCII) text and try again")]
    Utf16(&'static str),
    /// Bytes that are not UTF-8, in a format that must be UTF-8.
    #[error("line {line}: byte 0x{byte:02X} is not UTF-8: save the file as UTF-8 text")]
    NotUtf8 {
        /// 1-based line of the first such byte.
        line: usize,
        /// The byte.
        byte: u8,
    },
}

/// Text decoded from a file's bytes, and what decoding had to do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Text {
    /// The text: byte-order mark removed; lines that ended in CR alone end in LF.
    pub text: String,
    /// The bytes were not UTF-8 and were read as Latin-1 (ISO 8859-1).
    pub latin1: bool,
    /// Every line ended in CR alone (classic Mac OS); they were read as lines.
    pub cr_only: bool,
}

/// "a" or "an" before `what` as it is read aloud: "an OBJ", "an EPW weather", "a PNG", "a
/// scene" (an acronym by its letters' names, a word by its first letter).
fn article(what: &str) -> &'static str {
    let word = what.split_whitespace().next().unwrap_or("");
    let first = word.chars().next().unwrap_or('x');
    let acronym = word.chars().count() > 1 && word.chars().all(|c| c.is_ascii_uppercase());
    let vowel = if acronym {
        "AEFHILMNORSX"
    } else {
        "aeiouAEIOU"
    };
    if vowel.contains(first) {
        "an"
    } else {
        "a"
    }
}

/// Reads at most `limit` bytes of the regular file `path`; `what` names the kind of file in
/// messages ("scene", "OBJ", "photometric", …). A longer file, a file that is not regular or
/// one that cannot be read is an error.
pub fn read_bytes(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, FileError> {
    let fail = |m: String| FileError::whole(path, m);
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "not a regular file ({}): {} {what} file must be an ordinary file",
            file_type_name(&meta),
            article(what)
        )));
    }
    let too_long = || {
        fail(format!(
            "more than {limit} bytes: {what} files are limited to {limit} bytes"
        ))
    };
    // A regular file's length is known: refuse a long one without reading it.
    if meta.len() > limit {
        return Err(too_long());
    }
    let f = std::fs::File::open(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    // The file opened is the one checked (not a device swapped in since).
    if !f.metadata().is_ok_and(|m| m.is_file()) {
        return Err(fail(format!(
            "not a regular file: {} {what} file must be an ordinary file",
            article(what)
        )));
    }
    let mut bytes = Vec::new();
    f.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(too_long());
    }
    Ok(bytes)
}

/// [`read_bytes`], decoded as text by [`decode`] (Latin-1 when not UTF-8; UTF-16 refused).
pub fn read_text(path: &Path, limit: u64, what: &str) -> Result<String, FileError> {
    let bytes = read_bytes(path, limit, what)?;
    decode(&bytes)
        .map(|t| t.text)
        .map_err(|e| FileError::whole(path, e.to_string()))
}

/// [`read_bytes`], decoded as UTF-8 text by [`decode_utf8`], for formats that are UTF-8 by
/// definition (TOML, JSON): other bytes are an error naming the line.
pub fn read_utf8(path: &Path, limit: u64, what: &str) -> Result<String, FileError> {
    let bytes = read_bytes(path, limit, what)?;
    decode_utf8(&bytes).map(|t| t.text).map_err(|e| match e {
        EncodingError::NotUtf8 { line, .. } => FileError::at(path, line, "encoding", e.to_string()),
        EncodingError::Utf16(_) => FileError::whole(path, e.to_string()),
    })
}

/// Decodes file bytes: UTF-8 (a byte-order mark removed), else Latin-1; UTF-16 is an error.
/// Lines that end in CR alone are turned into LF lines.
///
/// ```
/// let t = illum::io::decode(b"caf\xE9\r1\r").unwrap();
/// assert_eq!(t.text, "café\n1\n");
/// assert!(t.latin1 && t.cr_only);
/// assert!(illum::io::decode(b"I\0E\0S\0N\0A\0").is_err());
/// ```
pub fn decode(bytes: &[u8]) -> Result<Text, EncodingError> {
    let body = strip_bom(bytes)?;
    let (text, latin1) = match std::str::from_utf8(body) {
        Ok(s) => (s.to_string(), false),
        Err(_) => (body.iter().map(|&b| b as char).collect(), true),
    };
    Ok(line_ends(text, latin1))
}

/// Decodes file bytes as UTF-8 only (a byte-order mark removed; CR-only lines turned into LF
/// lines); anything else is an error naming the line of the first byte that is not UTF-8.
pub fn decode_utf8(bytes: &[u8]) -> Result<Text, EncodingError> {
    let body = strip_bom(bytes)?;
    match std::str::from_utf8(body) {
        Ok(s) => Ok(line_ends(s.to_string(), false)),
        Err(e) => {
            let head = &body[..e.valid_up_to()];
            let breaks = if head.contains(&b'\n') { b'\n' } else { b'\r' };
            Err(EncodingError::NotUtf8 {
                line: head.iter().filter(|&&b| b == breaks).count() + 1,
                byte: body[e.valid_up_to()],
            })
        }
    }
}

fn strip_bom(bytes: &[u8]) -> Result<&[u8], EncodingError> {
    if bytes.starts_with(&[0xFF, 0xFE]) {
        return Err(EncodingError::Utf16("little-endian"));
    }
    if bytes.starts_with(&[0xFE, 0xFF]) {
        return Err(EncodingError::Utf16("big-endian"));
    }
    let head = &bytes[..bytes.len().min(512)];
    let nul = |parity: usize| {
        head.iter()
            .enumerate()
            .filter(|(i, b)| i % 2 == parity && **b == 0)
            .count()
    };
    let (odd, even) = (nul(1), nul(0));
    if head.len() >= 4 && (odd + even) * 4 >= head.len() {
        return Err(EncodingError::Utf16(if odd >= even {
            "little-endian"
        } else {
            "big-endian"
        }));
    }
    Ok(bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes))
}

fn line_ends(text: String, latin1: bool) -> Text {
    let cr_only = is_cr_only(&text);
    let text = if cr_only {
        text.replace('\r', "\n")
    } else {
        text
    };
    Text {
        text,
        latin1,
        cr_only,
    }
}

fn is_cr_only(text: &str) -> bool {
    text.contains('\r') && !text.contains('\n')
}

/// `text` with lines that end in CR alone (classic Mac OS, no LF anywhere) turned into LF
/// lines, as [`decode`] does; borrowed when there is nothing to change. For readers that
/// take text rather than bytes.
///
/// ```
/// assert_eq!(illum::io::unify_line_ends("a\rb\r"), "a\nb\n");
/// assert_eq!(illum::io::unify_line_ends("a\r\nb"), "a\r\nb");
/// ```
pub fn unify_line_ends(text: &str) -> Cow<'_, str> {
    if is_cr_only(text) {
        Cow::Owned(text.replace('\r', "\n"))
    } else {
        Cow::Borrowed(text)
    }
}

/// `s` with every control character (C0, DEL and C1, NUL included — so every terminal escape
/// sequence), line or paragraph separator and bidirectional-text control written as an escape
/// (`\n`, `\0`, `\x1b`, `\u{202e}`), so that text from an input file can be printed in a
/// message without acting on the terminal. Borrowed when nothing needs escaping; applying it
/// twice changes nothing more.
///
/// ```
/// use illum::io::printable;
/// assert_eq!(printable("\u{1b}[2Jx\0"), "\\x1b[2Jx\\0");
/// assert!(matches!(printable("plain °"), std::borrow::Cow::Borrowed(_)));
/// ```
pub fn printable(s: &str) -> Cow<'_, str> {
    if !s.chars().any(needs_escape) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\0' => out.push_str("\\0"),
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            c if needs_escape(c) && (c as u32) < 0x100 => {
                let _ = write!(out, "\\x{:02x}", c as u32);
            }
            c if needs_escape(c) => {
                let _ = write!(out, "\\u{{{:x}}}", c as u32);
            }
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

fn needs_escape(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
        )
}

/// What kind of file `meta` describes, for messages: "a directory", "a FIFO", "a device",
/// "a socket", or "not a file".
pub fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a file"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_directories_are_refused_before_reading() {
        for p in ["/dev/zero", "/dev/null", "/"] {
            let e = read_bytes(Path::new(p), 16, "test").unwrap_err();
            assert!(e.message.contains("not a regular file"), "{p}: {e}");
        }
    }

    #[test]
    fn the_article_follows_how_the_kind_is_read() {
        let e = read_bytes(Path::new("/"), 16, "EPW weather").unwrap_err();
        assert!(e.message.contains(": an EPW weather file must"), "{e}");
        let cases = [("OBJ", "an"), ("PNG", "a"), ("scene", "a"), ("image", "an")];
        for (what, want) in cases {
            assert_eq!(article(what), want, "{what}");
        }
    }

    #[test]
    fn the_limit_is_on_the_bytes_read() {
        let d = std::env::temp_dir().join(format!("illum-io-{}", std::process::id()));
        std::fs::write(&d, b"0123456789").unwrap();
        assert_eq!(read_bytes(&d, 10, "test").unwrap().len(), 10);
        let e = read_bytes(&d, 9, "test").unwrap_err();
        assert!(e.message.contains("limited to 9 bytes"), "{e}");
        std::fs::remove_file(&d).unwrap();
    }

    #[test]
    fn utf16_is_named_and_latin1_is_read() {
        let m = decode(&[0xFF, 0xFE, b'a', 0]).unwrap_err().to_string();
        assert!(m.contains("UTF-16 (little-endian)"), "{m}");
        let m = decode(b"\0I\0E\0S\0N\0A").unwrap_err().to_string();
        assert!(m.contains("UTF-16 (big-endian)"), "{m}");
        assert!(decode(b"I\0E\0S\0N\0A\0").is_err());
        let t = decode(b"\xEF\xBB\xBFabc").unwrap();
        assert_eq!((t.text.as_str(), t.latin1), ("abc", false));
        let t = decode(b"caf\xE9").unwrap();
        assert_eq!((t.text.as_str(), t.latin1), ("café", true));
    }

    #[test]
    fn cr_only_lines_become_lines_and_crlf_is_kept() {
        let t = decode(b"a\rb\rc").unwrap();
        assert_eq!((t.text.as_str(), t.cr_only), ("a\nb\nc", true));
        let t = decode(b"a\r\nb\r\n").unwrap();
        assert_eq!((t.text.as_str(), t.cr_only), ("a\r\nb\r\n", false));
    }

    #[test]
    fn strict_utf8_names_the_line_of_the_first_bad_byte() {
        assert_eq!(
            decode_utf8(b"a\nb\nc\xE9\n").unwrap_err(),
            EncodingError::NotUtf8 {
                line: 3,
                byte: 0xE9
            }
        );
        assert_eq!(decode_utf8("é\n".as_bytes()).unwrap().text, "é\n");
    }

    #[test]
    fn printable_escapes_controls_and_nothing_else() {
        assert_eq!(printable("a\u{1b}]0;x\u{7}b"), "a\\x1b]0;x\\x07b");
        assert_eq!(printable("\u{9b}31m\u{85}"), "\\x9b31m\\x85");
        assert_eq!(printable("x\u{202e}y\r\n"), "x\\u{202e}y\\r\\n");
        assert_eq!(printable("C90° γ µm \\x1b"), "C90° γ µm \\x1b");
        let once = printable("\0\t").into_owned();
        assert_eq!(printable(&once), once.as_str());
    }

    #[test]
    fn the_message_names_file_line_and_field() {
        let e = FileError {
            path: "a.ies".into(),
            line: 3,
            field: "lamps".into(),
            message: "bad".into(),
        };
        assert_eq!(e.to_string(), "a.ies:3: lamps: bad");
        assert_eq!(FileError::whole(Path::new("b"), "x").to_string(), "b: x");
        let e = FileError::at(Path::new("c\u{1b}"), 1, "f", "found '\u{1b}[2J'");
        assert_eq!(e.to_string(), "c\\x1b:1: f: found '\\x1b[2J'");
    }
}

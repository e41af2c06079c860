//! Writing results: to stdout (documents, lines and streams) and to files, safely.
//!
//! - **stdout**: a reader that goes away (`illum … | head`) is not an error and is silent;
//!   a *closed* stdout (`illum … >&-`, which the Rust runtime turns into `/dev/null` opened
//!   read-write) gets a warning that the output is discarded, so it is never lost silently;
//!   it cannot be told from Python's `subprocess.DEVNULL`, which must work, so it is not an
//!   error. [`Stream`] writes long outputs as they are computed, in constant memory.
//! - **files** ([`write_file`]): written whole or not at all, into a temporary `.NAME.PID.tmp`
//!   beside the target, then renamed over it. An existing path (a dangling symbolic link
//!   included) is replaced only with `force`, and a replaced file keeps its permissions. A
//!   path that is one of the command's inputs is refused. Temporaries are removed when the
//!   process gets SIGINT, SIGTERM or SIGHUP ([`install_signal_cleanup`]); one left by a process
//!   that no longer exists (SIGKILL, a crash) is removed by the next run writing that file.
//! - **checks before computing**: [`check_output_file`] and [`check_output_dir`] refuse what
//!   the writes would refuse, so that a long calculation does not end in "cannot write".
//! - **result sets** (`--out DIR`): [`lock_dir`] takes an advisory lock on `DIR/.illum.lock`
//!   for as long as the set is being written; a second run into the same directory waits for
//!   it (saying so on stderr), so each run's set is written whole and never mixed with
//!   another's. The lock is the operating system's (`flock`), released when the process ends
//!   however it ends; the empty lock file stays. [`write_set`] writes the set whole or not at
//!   all: every temporary first, the renames only once all are written, so a full disk
//!   leaves the previous set as it was. The set's files are recorded in `DIR/.illum.set`
//!   (length and modification time of each), staged and renamed with the set; a file of
//!   the set's names that the record does not hold as it is now — the user's own, an illum
//!   file changed since, any file of a directory with no record — is replaced only with
//!   `force` ([`check_set_files`]).

use crate::error::{CliError, CliResult};
use serde::Serialize;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// The name of the lock file that [`lock_dir`] takes in a result directory.
pub const LOCK_FILE: &str = ".illum.lock";

/// The record of the files that `--out` sets wrote in a result directory
/// ([`check_set_files`]): a line `LENGTH MTIME_NS NAME` per file.
pub const SET_RECORD: &str = ".illum.set";

/// Temporary files that exist right now; removed by the signal handler.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temporaries() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARIES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Removes the temporary files of this process when it gets SIGINT, SIGTERM or SIGHUP, then
/// ends it as the signal would have (the shell sees "killed by SIGINT"). Call once, first.
pub fn install_signal_cleanup() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until the process ends: no temporary is created after the clean-up.
                let list = temporaries();
                for p in list.iter() {
                    let _ = fs::remove_file(p);
                }
                let _ = signal_hook::low_level::emulate_default_handler(signal);
                std::process::exit(128 + signal);
            }
        });
    }
}

// ─── stdout ───────────────────────────────────────────────────────────────────────────────

/// Whether stdout may have been closed when the process started: the Rust runtime then
/// opens `/dev/null` read-write in its place, which no shell redirection does (`>/dev/null`
/// opens it write-only) — but Python's `subprocess.DEVNULL` does too, and the two cannot be
/// told apart from inside the process.
fn stdout_maybe_closed() -> bool {
    static CLOSED: OnceLock<bool> = OnceLock::new();
    *CLOSED.get_or_init(stdout_is_runtime_dev_null)
}

#[cfg(unix)]
fn stdout_is_runtime_dev_null() -> bool {
    use rustix::fs::{fcntl_getfl, fstat, stat, OFlags};
    let out = io::stdout();
    let (Ok(flags), Ok(st), Ok(null)) = (fcntl_getfl(&out), fstat(&out), stat("/dev/null")) else {
        return false;
    };
    flags & OFlags::RWMODE == OFlags::RDWR && st.st_dev == null.st_dev && st.st_ino == null.st_ino
}

#[cfg(not(unix))]
fn stdout_is_runtime_dev_null() -> bool {
    false
}

/// Before the first write to a stdout that [`stdout_maybe_closed`]: a warning (once) that
/// the output is discarded, which a closed stdout (`illum … >&-`, probably a mistake) would
/// otherwise do silently; the command goes on and succeeds, as it must for
/// `subprocess.DEVNULL` (it ended in exit 1).
fn warn_if_discarded() {
    static WARNED: OnceLock<()> = OnceLock::new();
    if stdout_maybe_closed() {
        WARNED.get_or_init(|| {
            stderr_line!(
                "illum: warning: stdout is /dev/null opened read-write (a closed stdout, or subprocess.DEVNULL): the output is discarded"
            );
        });
    }
}

/// The result of writing to stdout: a reader that went away is success, other failures are
/// errors.
pub fn finish_stdout(r: io::Result<()>) -> CliResult {
    match r {
        Ok(()) => Ok(()),
        // `illum … | head` closes the pipe early: not an error.
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::input(format!("cannot write to stdout: {e}"))),
    }
}

fn write_all(bytes: &[u8]) -> CliResult {
    warn_if_discarded();
    let mut out = io::stdout().lock();
    finish_stdout(out.write_all(bytes).and_then(|()| out.flush()))
}

/// Prints a JSON document (pretty, newline-terminated).
pub fn print_json<T: Serialize>(value: &T) -> CliResult {
    let mut s = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::input(format!("cannot encode JSON: {e}")))?;
    s.push('\n');
    write_all(s.as_bytes())
}

/// Prints one line.
pub fn print_line(line: &str) -> CliResult {
    let mut s = String::with_capacity(line.len() + 1);
    s.push_str(line);
    s.push('\n');
    write_all(s.as_bytes())
}

/// Prints text as is.
pub fn print_str(text: &str) -> CliResult {
    write_all(text.as_bytes())
}

/// Buffered stdout for output written as it is computed. Write with [`io::Write`] and end
/// with [`finish_stdout`] on the result: a write to a reader that went away fails with
/// `BrokenPipe`, which stops the producer and counts as success.
pub struct Stream {
    out: BufWriter<io::StdoutLock<'static>>,
}

impl Stream {
    /// Opens stdout (a warning when it may be closed: [`warn_if_discarded`]).
    pub fn stdout() -> CliResult<Stream> {
        warn_if_discarded();
        Ok(Stream {
            out: BufWriter::with_capacity(1 << 16, io::stdout().lock()),
        })
    }
}

impl Write for Stream {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

// ─── checks ───────────────────────────────────────────────────────────────────────────────

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into())
}

/// What [`write_file`] refuses at once: an input, a directory, an existing path without
/// `force` (a symbolic link counts, even one to a missing file). The arguments' own faults
/// (an output naming an input, an existing file without `--force`) are usage errors (exit 2);
/// a path the file system cannot take (a directory, a FIFO or device) is an input error
/// (exit 1), as docs/cli.md says.
fn refuse(path: &Path, force: bool, inputs: &[&Path]) -> CliResult {
    refuse_empty(path)?;
    if inputs.iter().any(|i| same_file(path, i)) {
        return Err(CliError::usage(format!(
            "refusing to write {}: it is an input of this command",
            path.display()
        )));
    }
    let Ok(link) = fs::symlink_metadata(path) else {
        return Ok(());
    };
    if fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(CliError::input(format!(
            "cannot write {}: it is a directory",
            path.display()
        )));
    }
    // A FIFO or a device (or a link to one: /dev/null, /dev/stdout) is never replaced: the
    // rename would put a regular file in its place (as root, in /dev).
    if let Some(m) = fs::metadata(path).ok().filter(|m| !m.is_file()) {
        return Err(CliError::input(format!(
            "cannot write {}: it is not a regular file ({}); write to a file, or give - for stdout where the command allows it",
            path.display(),
            illum::io::file_type_name(&m)
        )));
    }
    if !force {
        let what = if link.file_type().is_symlink() && fs::metadata(path).is_err() {
            " (a symbolic link to a missing file)"
        } else {
            ""
        };
        return Err(CliError::usage(format!(
            "{} exists{what}: pass --force to replace it",
            path.display()
        )));
    }
    Ok(())
}

/// The value parser of path arguments (`--out`, `-o`, `--false-colour`, `--weather`): any path,
/// the empty one too, so that `--out ''` is refused by [`refuse_empty`] as `--json ''` is
/// ("empty output path"), not by clap's "a value is required".
pub fn any_path() -> impl clap::builder::TypedValueParser<Value = PathBuf> {
    use clap::builder::TypedValueParser;
    clap::builder::OsStringValueParser::new().map(PathBuf::from)
}

/// Whether `path` is empty or only white space (`--json ' '`): no file name a user means.
fn blank(path: &Path) -> bool {
    path.to_str().is_some_and(|s| s.trim().is_empty())
}

/// "empty" or, for white space only, "blank (only white space)": what is wrong with a
/// [`blank`] path.
fn blank_word(path: &Path) -> &'static str {
    match path.as_os_str().is_empty() {
        true => "empty",
        false => "blank (only white space)",
    }
}

/// An empty or blank output path (`--json ''`, `--json ' '`) is a usage error (exit 2),
/// refused before computing.
pub fn refuse_empty(path: &Path) -> CliResult {
    if blank(path) {
        return Err(CliError::usage(format!(
            "{} output path: give a file name (or - for stdout where the command allows it)",
            blank_word(path)
        )));
    }
    Ok(())
}

/// An empty or blank path given to the output option `option` (`--json ''`, `--out ' '`,
/// `-o ''`) is a usage error (exit 2) that names the option and what it takes (`wanted`: "a
/// file name, or - for stdout"), refused before anything is read.
pub fn refuse_empty_option(path: &Path, option: &str, wanted: &str) -> CliResult {
    refuse_blank(path, "output path", option, wanted)
}

/// An empty or blank path given to the input option `option` (`--weather ''`) is a usage
/// error (exit 2) naming the option and what it takes (`wanted`: "a weather file").
pub fn refuse_empty_input(path: &Path, option: &str, wanted: &str) -> CliResult {
    refuse_blank(path, "path", option, wanted)
}

/// "empty `what` for `option`: give `wanted`" (or "blank …") for a [`blank`] `path`.
fn refuse_blank(path: &Path, what: &str, option: &str, wanted: &str) -> CliResult {
    if blank(path) {
        return Err(CliError::usage(format!(
            "{} {what} for {option}: give {wanted}",
            blank_word(path)
        )));
    }
    Ok(())
}

/// The files in a directory that look like an `--out` set's but that this run does not
/// write ([`stale_files`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Stale {
    /// Their names, sorted.
    pub names: Vec<String>,
    /// How many more there are whose names are not UTF-8 (matched by their lossy form; not
    /// listed, a terminal could not show them).
    pub not_utf8: usize,
}

/// The files in `dir` that look like an `--out` set's (`is_set_file(dir, name)`) but are not
/// among the names this run writes (`written`): another scene's grids, grids this scene no
/// longer has, or the user's own files of such names. They are never removed, only named by
/// [`stale_warning`]; names that are not UTF-8 are counted.
pub fn stale_files(
    dir: &Path,
    written: &[String],
    is_set_file: &dyn Fn(&Path, &str) -> bool,
) -> Stale {
    let Ok(entries) = fs::read_dir(dir) else {
        return Stale::default();
    };
    let mut stale = Stale::default();
    for e in entries.filter_map(Result::ok) {
        if !e.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        match e.file_name().into_string() {
            Ok(n) if is_set_file(dir, &n) && !written.contains(&n) => stale.names.push(n),
            Ok(_) => {}
            Err(raw) if is_set_file(dir, &raw.to_string_lossy()) => stale.not_utf8 += 1,
            Err(_) => {}
        }
    }
    stale.names.sort();
    stale
}

/// Whether `name` in `dir` is a file of an `--out` set of `illum calc` or `illum annual`
/// (either command's: a directory holding the other command's set is warned about too).
pub fn is_any_set_file(dir: &Path, name: &str) -> bool {
    crate::cmd::calc::files::is_set_file(dir, name)
        || crate::cmd::annual::files::is_set_file(dir, name)
}

/// The most [`stale_files`] a warning names; the rest are counted.
const STALE_SHOWN: usize = 6;

/// The warning for [`stale_files`] in `dir`, which does not claim where they came from:
/// "out: 3 files in it not written by this run, named like an --out set's, stay as they
/// were: a.csv, a_false_colour.png, a_isolux.svg; …".
pub fn stale_warning(dir: &Path, stale: &Stale) -> Option<String> {
    let names = &stale.names;
    let n = names.len() + stale.not_utf8;
    if n == 0 {
        return None;
    }
    let mut list = names[..names.len().min(STALE_SHOWN)].join(", ");
    let mut more = Vec::new();
    if names.len() > STALE_SHOWN {
        more.push(format!("{} more", names.len() - STALE_SHOWN));
    }
    if stale.not_utf8 > 0 {
        let whose = if stale.not_utf8 == 1 {
            "whose name is"
        } else {
            "whose names are"
        };
        more.push(format!("{} {whose} not UTF-8", stale.not_utf8));
    }
    for (k, m) in more.iter().enumerate() {
        let sep = if list.is_empty() {
            ""
        } else if k == 0 {
            " and "
        } else {
            ", and "
        };
        list.push_str(sep);
        list.push_str(m);
    }
    let (stay, were, them) = if n == 1 {
        ("stays", "it was", "it")
    } else {
        ("stay", "they were", "them")
    };
    Some(format!(
        "{}: {} in it not written by this run, named like an --out set's, {stay} as {were}: {list}; remove {them}, or write into an empty directory, so as not to mix them up with this run's",
        dir.display(),
        illum::units::count(n, "file", "files"),
    ))
}

/// Creates and removes a temporary file in `dir`: the only sure test that it is writable.
/// An existing file `what` (given `--force`) is named as one that cannot be replaced: it is
/// replaced by a temporary written beside it.
fn probe_writable(dir: &Path, what: &Path) -> CliResult {
    let tmp = dir.join(format!(".illum-probe.{}.tmp", std::process::id()));
    let t = Temporary::new(tmp);
    match File::create_new(&t.path) {
        Ok(_) => {
            t.remove();
            Ok(())
        }
        Err(e) if fs::symlink_metadata(what).is_ok_and(|m| !m.is_dir()) => {
            Err(CliError::input(format!(
                "cannot replace {}: a file is replaced by a temporary written beside it and renamed over it, and {}",
                what.display(),
                unwritable_dir(dir, &e)
            )))
        }
        Err(e) => Err(CliError::input(format!(
            "cannot write {}: {}",
            what.display(),
            unwritable_dir(dir, &e)
        ))),
    }
}

/// Why a file cannot be created in the existing directory `dir`, for a message: the system's
/// "No such file or directory" for a directory that exists (`/proc`, `/sys` refuse new files
/// that way) would read as if `dir` were missing.
fn unwritable_dir(dir: &Path, e: &io::Error) -> String {
    match e.kind() {
        io::ErrorKind::NotFound => format!(
            "{} does not accept new files (creating one there failed: {e})",
            dir.display()
        ),
        io::ErrorKind::PermissionDenied => {
            format!("{}: no permission to create files there", dir.display())
        }
        _ => format!("{}: {e}", dir.display()),
    }
}

/// Checks, before computing, that [`write_file`] could write `path`: not one of `inputs`,
/// not an existing file (or symbolic link) unless `force`, not a directory, and in an
/// existing directory that can be written.
pub fn check_output_file(path: &Path, force: bool, inputs: &[&Path]) -> CliResult {
    refuse(path, force, inputs)?;
    let dir = parent_dir(path);
    match fs::metadata(&dir) {
        Ok(m) if m.is_dir() => probe_writable(&dir, path),
        Ok(_) => Err(CliError::input(format!(
            "cannot write {}: {} is not a directory",
            path.display(),
            dir.display()
        ))),
        Err(e) => Err(CliError::input(format!(
            "cannot write {}: {}: {e}",
            path.display(),
            dir.display()
        ))),
    }
}

/// Refuses, before computing, a `--json` file that is the `--out` directory or lies in it:
/// the set there is written whole (and may hold a file of that name), so one would replace
/// the other.
pub fn check_json_outside_set(json: &Path, dir: &Path) -> CliResult {
    let parent = parent_dir(json);
    let inside = json == dir || same_file(json, dir) || parent == dir || same_file(&parent, dir);
    if inside {
        return Err(CliError::usage(format!(
            "--json {} lies in the --out directory {}, which is written as one set: give --json a path outside it (the set has its own results.json)",
            json.display(),
            dir.display()
        )));
    }
    Ok(())
}

/// Checks, before computing, that `dir` can hold a result set: an existing, writable
/// directory, or one that can be created (its nearest existing ancestor is a writable
/// directory); not a file, not `-` (a usage error: stdout is for `--json -`; `./-` names a
/// directory), and not one of `inputs`.
pub fn check_output_dir(dir: &Path, inputs: &[&Path]) -> CliResult {
    refuse_empty(dir)?;
    if dir == Path::new("-") {
        return Err(CliError::usage(
            "--out takes a directory, not - (stdout is for --json -): for a directory named -, give ./-",
        ));
    }
    if inputs.iter().any(|i| same_file(dir, i)) {
        return Err(CliError::usage(format!(
            "refusing to write into {}: it is an input of this command",
            dir.display()
        )));
    }
    let not_dir = |p: &Path| {
        CliError::input(format!(
            "cannot write into {}: {} is not a directory",
            dir.display(),
            p.display()
        ))
    };
    if fs::symlink_metadata(dir).is_ok() {
        return match fs::metadata(dir) {
            Ok(m) if m.is_dir() => probe_writable(dir, dir),
            Ok(_) => Err(not_dir(dir)),
            Err(e) => Err(CliError::input(format!(
                "cannot write into {}: {e}",
                dir.display()
            ))),
        };
    }
    // The nearest ancestor that exists must be a directory we can create entries in.
    let mut up = parent_dir(dir);
    loop {
        match fs::metadata(&up) {
            Ok(m) if m.is_dir() => return probe_writable(&up, dir),
            Ok(_) => return Err(not_dir(&up)),
            Err(_) => match up.parent() {
                Some(p) if !p.as_os_str().is_empty() => up = p.to_path_buf(),
                _ => return probe_writable(Path::new("."), dir),
            },
        }
    }
}

// ─── files ────────────────────────────────────────────────────────────────────────────────

/// A temporary file registered for removal on a signal; removed on drop unless renamed.
struct Temporary {
    path: PathBuf,
    renamed: bool,
}

impl Temporary {
    /// Registers `path` (before the file is created, so a signal cannot miss it).
    fn new(path: PathBuf) -> Temporary {
        temporaries().push(path.clone());
        Temporary {
            path,
            renamed: false,
        }
    }

    fn remove(self) {
        drop(self);
    }

    /// The file was renamed to its target: nothing to remove.
    fn renamed(mut self) {
        self.renamed = true;
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut list = temporaries();
        if !self.renamed {
            let _ = fs::remove_file(&self.path);
        }
        if let Some(i) = list.iter().position(|p| *p == self.path) {
            list.swap_remove(i);
        }
    }
}

/// Whether process `pid` exists (conservatively true where that cannot be told).
#[cfg(unix)]
fn process_exists(pid: u32) -> bool {
    let Some(pid) = i32::try_from(pid)
        .ok()
        .and_then(rustix::process::Pid::from_raw)
    else {
        return true;
    };
    !matches!(
        rustix::process::test_kill_process(pid),
        Err(rustix::io::Errno::SRCH)
    )
}

/// Whether process `pid` exists: always assumed here, so nothing is removed.
#[cfg(not(unix))]
fn process_exists(_pid: u32) -> bool {
    true
}

/// Removes `.NAME.PID.tmp` files beside `path` left by processes that no longer exist.
fn remove_stale_temporaries(dir: &Path, name: &str) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let prefix = format!(".{name}.");
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(pid) = file
            .to_str()
            .and_then(|f| f.strip_prefix(&prefix))
            .and_then(|f| f.strip_suffix(".tmp"))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !process_exists(pid) {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// A test hook (debug builds only): with `ILLUM_TEST_HOLD_TEMPORARY` set, say where the
/// temporary is on stderr and wait there, so that a test can signal the process.
fn test_hold(tmp: &Path) {
    if cfg!(debug_assertions) && std::env::var_os("ILLUM_TEST_HOLD_TEMPORARY").is_some() {
        stderr_line!("illum: test: holding {}", tmp.display());
        std::thread::sleep(std::time::Duration::from_secs(60));
    }
}

/// Writes `bytes` to `path` whole or not at all: into a temporary file beside it, then
/// renamed over the target. Refuses to replace an existing file (or symbolic link) unless
/// `force`, and refuses a path that is one of `inputs`. A replaced file keeps its permissions.
pub fn write_file(path: &Path, bytes: &[u8], force: bool, inputs: &[&Path]) -> CliResult {
    let tmp = stage(path, bytes, force, inputs, &write_synced)?;
    test_hold(&tmp.path);
    commit(tmp, path)
}

/// [`write_file`] with the bytes written by `fill` into a large buffered writer on the
/// temporary, so that a large document (a fine grid's JSON) is not first built in memory;
/// its writeback started as it is written ([`WriteBack`]); then its data synced, and
/// renamed over `path` as [`write_file`] does.
pub fn write_file_with<F>(path: &Path, force: bool, inputs: &[&Path], fill: F) -> CliResult
where
    F: Fn(&mut BufWriter<WriteBack<'_>>) -> io::Result<()>,
{
    let write = move |f: &mut File, _: &[u8]| -> io::Result<()> {
        let mut w = BufWriter::with_capacity(1 << 20, WriteBack::new(&mut *f));
        fill(&mut w)?;
        w.flush()?;
        drop(w);
        // The data (and the size and blocks needed to read it back) on the disk before the
        // rename: after a crash the path holds the old file or the whole new one. The
        // timestamps need not be synced (`sync_data`, fdatasync).
        f.sync_data()
    };
    let tmp = stage(path, &[], force, inputs, &write)?;
    test_hold(&tmp.path);
    commit(tmp, path)
}

/// Bytes written to a [`WriteBack`] after which their writeback to the disk is started.
const WRITEBACK_CHUNK: u64 = 4 << 20;

/// A file being written whose data is handed to the disk as it comes: every
/// [`WRITEBACK_CHUNK`] bytes, the writeback of those just written is started without
/// waiting for it (on Linux, `posix_fadvise` `DONTNEED` of the range, which starts the
/// writeback of its dirty pages and keeps them cached until they are written), so that the
/// sync before the rename waits for the last few megabytes, not for the whole file (an 18 MB
/// document: its disk writes overlap the formatting of the rest). Only advice: where it is
/// refused, or on other systems, it is a plain file, and the sync still writes everything.
pub struct WriteBack<'a> {
    file: &'a mut File,
    /// Bytes written so far.
    written: u64,
    /// Bytes whose writeback has been started.
    started: u64,
}

impl<'a> WriteBack<'a> {
    /// `file`, from its start (a file just created).
    pub fn new(file: &'a mut File) -> WriteBack<'a> {
        WriteBack {
            file,
            written: 0,
            started: 0,
        }
    }

    /// Starts the writeback of the bytes written since the last start.
    fn start_writeback(&mut self) {
        #[cfg(any(target_os = "linux", target_os = "android"))]
        {
            let len = std::num::NonZeroU64::new(self.written - self.started);
            // Advice only: the sync before the rename writes what it leaves.
            let _ =
                rustix::fs::fadvise(&*self.file, self.started, len, rustix::fs::Advice::DontNeed);
        }
        self.started = self.written;
    }
}

impl Write for WriteBack<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.started >= WRITEBACK_CHUNK {
            self.start_writeback();
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// How a staged file's bytes are written: the real writer, or a failing one in tests.
type Writer<'a> = dyn Fn(&mut File, &[u8]) -> io::Result<()> + 'a;

/// Writes all of `bytes` and waits until they are on the disk.
fn write_synced(f: &mut File, bytes: &[u8]) -> io::Result<()> {
    f.write_all(bytes).and_then(|()| f.sync_all())
}

/// The temporary beside `path` holding `bytes` (what [`write_file`] refuses, refused; a
/// replaced file's permissions copied). On an error the temporary is removed.
fn stage(
    path: &Path,
    bytes: &[u8],
    force: bool,
    inputs: &[&Path],
    write: &Writer,
) -> CliResult<Temporary> {
    refuse(path, force, inputs)?;
    let dir = parent_dir(path);
    let name = file_name(path);
    remove_stale_temporaries(&dir, &name);
    let fail = |e: io::Error| CliError::input(format!("cannot write {}: {e}", path.display()));
    let tmp = Temporary::new(dir.join(format!(".{name}.{}.tmp", std::process::id())));
    {
        let mut f = File::create(&tmp.path).map_err(fail)?;
        write(&mut f, bytes).map_err(fail)?;
    }
    if let Some(old) = fs::metadata(path).ok().filter(|m| m.is_file()) {
        fs::set_permissions(&tmp.path, old.permissions()).map_err(fail)?;
    }
    Ok(tmp)
}

/// Renames the staged temporary over `path`.
fn commit(tmp: Temporary, path: &Path) -> CliResult {
    fs::rename(&tmp.path, path)
        .map_err(|e| CliError::input(format!("cannot write {}: {e}", path.display())))?;
    tmp.renamed();
    Ok(())
}

/// Writes a result set, `files` (name, bytes) into `dir` (created if needed; existing files
/// replaced), whole or not at all: every file is first written to its temporary, and only
/// when all are written are they renamed into place. A failed write (a full disk) removes
/// the temporaries and leaves the files already in `dir` as they were. (The renames need no
/// space; should one fail nonetheless, the error says so.) Call under [`lock_dir`].
pub fn write_set(dir: &Path, files: &[(String, Vec<u8>)], inputs: &[&Path]) -> CliResult {
    write_set_with(dir, files, Vec::new(), inputs, &write_synced)
}

/// [`write_set`] with files already streamed into their temporaries ([`Streamed`], in
/// `dir`) as part of the same set: they are finished (synced, checked again as
/// [`write_file`] would) after the other files are staged, and renamed with them only when
/// every one is ready; on any error every temporary is removed and `dir` is left as it was.
pub fn write_set_streamed(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    streamed: Vec<Streamed>,
    inputs: &[&Path],
) -> CliResult {
    write_set_with(dir, files, streamed, inputs, &write_synced)
}

/// A regular file's length and modification time (ns since 1970): what [`SET_RECORD`] holds.
fn stamp(path: &Path) -> Option<(u64, u128)> {
    let m = fs::symlink_metadata(path).ok().filter(|m| m.is_file())?;
    let t = m
        .modified()
        .ok()?
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?;
    Some((m.len(), t.as_nanos()))
}

/// The files [`SET_RECORD`] in `dir` holds, by name (none when it is missing or unreadable).
fn recorded(dir: &Path) -> std::collections::HashMap<String, (u64, u128)> {
    let text = fs::read_to_string(dir.join(SET_RECORD)).unwrap_or_default();
    let entry = |l: &str| {
        let mut it = l.splitn(3, ' ');
        let len = it.next()?.parse().ok()?;
        let time = it.next()?.parse().ok()?;
        Some((it.next()?.to_string(), (len, time)))
    };
    text.lines().filter_map(entry).collect()
}

/// Refuses a directory, FIFO or device at a set's [`SET_RECORD`] `path` with a message that
/// says what the file is (the generic one said "write to a file, or give - for stdout", or
/// only "it is a directory", leaving the user to guess what `.illum.set` is).
fn refuse_record(path: &Path) -> CliResult {
    let Some(m) = fs::metadata(path).ok().filter(|m| !m.is_file()) else {
        return Ok(());
    };
    let what = match m.is_dir() {
        true => "a directory".to_string(),
        false => format!("not a regular file ({})", illum::io::file_type_name(&m)),
    };
    Err(CliError::input(format!(
        "cannot write {}: it is {what}; {SET_RECORD} is the file in which illum records the files \
         of the output set it writes into {} (so that a later run replaces only its own files): \
         remove or rename what is there",
        path.display(),
        parent_dir(path).display()
    )))
}

/// Refuses, before computing, what writing the set `names` and its [`SET_RECORD`] into `dir`
/// would refuse ([`check_output_file`]: a directory or FIFO at either) and, without `force`,
/// an existing file among them that no earlier run's set wrote as it is now (not in
/// [`SET_RECORD`] with its length and modification time): a file of the user's that shares
/// an output's name, or any file of a directory with no record (an earlier illum version
/// wrote none), a usage error (exit 2).
pub fn check_set_files(dir: &Path, names: &[String], force: bool, inputs: &[&Path]) -> CliResult {
    let record_path = dir.join(SET_RECORD);
    refuse_record(&record_path)?;
    check_output_file(&record_path, true, inputs)?;
    let has_record = fs::symlink_metadata(&record_path).is_ok();
    let record = recorded(dir);
    for name in names {
        let path = dir.join(name);
        check_output_file(&path, true, inputs)?;
        let ours = record.get(name).is_some_and(|s| stamp(&path) == Some(*s));
        if !force && !ours && fs::symlink_metadata(&path).is_ok() {
            return Err(unrecorded(dir, &path, has_record));
        }
    }
    Ok(())
}

/// The refusal of an existing file `path` of the set that `dir`'s [`SET_RECORD`] does not
/// hold as it is now; `has_record`: whether there is a record at all.
fn unrecorded(dir: &Path, path: &Path, has_record: bool) -> CliError {
    let record = dir.join(SET_RECORD);
    let why = if has_record {
        format!(
            "{} exists and {} does not record it as an illum run wrote it (a file of your own, or one changed since illum wrote it)",
            path.display(),
            record.display()
        )
    } else {
        format!(
            "{} has no record that illum wrote {} ({} is missing: it lists the files illum writes into an --out directory; the file may be one of your own, or the directory an earlier illum version's, which wrote none)",
            dir.display(),
            path.display(),
            record.display()
        )
    };
    CliError::usage(format!(
        "{why}: pass --force to replace it, or give --out another directory"
    ))
}

/// The new [`SET_RECORD`] of `dir` for the set `staged` (its temporaries, each with its
/// target): each file as its temporary is now (a rename keeps the length and modification
/// time), with the earlier entries of other files that are unchanged.
fn set_record(dir: &Path, staged: &[(Temporary, PathBuf)]) -> String {
    let mut record = recorded(dir);
    record.retain(|n, s| stamp(&dir.join(n)) == Some(*s));
    for (tmp, path) in staged {
        if let Some(s) = stamp(&tmp.path) {
            record.insert(file_name(path), s);
        }
    }
    let mut lines: Vec<String> = record
        .iter()
        .map(|(n, (len, time))| format!("{len} {time} {n}\n"))
        .collect();
    lines.sort();
    lines.concat()
}

fn write_set_with(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    streamed: Vec<Streamed>,
    inputs: &[&Path],
    write: &Writer,
) -> CliResult {
    fs::create_dir_all(dir)
        .map_err(|e| CliError::input(format!("cannot create {}: {e}", dir.display())))?;
    let total = files.len() + streamed.len();
    let mut staged = Vec::with_capacity(total);
    for (name, bytes) in files {
        let path = dir.join(name);
        // On an error, the temporaries staged so far are dropped, which removes them.
        staged.push((stage(&path, bytes, true, inputs, write)?, path));
    }
    for s in streamed {
        staged.push(s.finish(inputs)?);
    }
    // The record is staged with the set and renamed first: a rename that fails later leaves
    // the files not yet replaced unrecorded as they are (refused without --force), never a
    // replaced file unrecorded.
    let record = dir.join(SET_RECORD);
    refuse_record(&record)?;
    let bytes = set_record(dir, &staged);
    staged.insert(
        0,
        (
            stage(&record, bytes.as_bytes(), true, inputs, write)?,
            record,
        ),
    );
    for (k, (tmp, path)) in staged.into_iter().enumerate() {
        commit(tmp, &path).map_err(|e| {
            CliError::input(format!(
                "{e} ({} of the {total} files of the set in {} were already replaced)",
                k.saturating_sub(1),
                dir.display()
            ))
        })?;
    }
    Ok(())
}

/// A file written piece by piece, whole or not at all (the annual command's hourly
/// matrices): into a temporary beside `path` (removed on an error, a drop or a signal),
/// renamed over `path` with the rest of its set by [`write_set_streamed`]; an existing file
/// is replaced.
pub struct Streamed {
    tmp: Temporary,
    file: BufWriter<File>,
    path: PathBuf,
}

impl Streamed {
    /// Starts the temporary of `path` (refused when `path` is one of `inputs`).
    pub fn create(path: &Path, inputs: &[&Path]) -> CliResult<Streamed> {
        refuse(path, true, inputs)?;
        let dir = parent_dir(path);
        let name = file_name(path);
        remove_stale_temporaries(&dir, &name);
        let tmp = Temporary::new(dir.join(format!(".{name}.{}.tmp", std::process::id())));
        let file = File::create(&tmp.path).map_err(|e| Streamed::fail(path, e))?;
        Ok(Streamed {
            tmp,
            file: BufWriter::with_capacity(1 << 20, file),
            path: path.to_path_buf(),
        })
    }

    fn fail(path: &Path, e: io::Error) -> CliError {
        CliError::input(format!("cannot write {}: {e}", path.display()))
    }

    /// Appends `bytes`.
    pub fn write(&mut self, bytes: &[u8]) -> CliResult {
        self.file
            .write_all(bytes)
            .map_err(|e| Streamed::fail(&self.path, e))
    }

    /// Flushes and syncs the temporary, checks the target again (what [`write_file`]
    /// refuses: a directory or a device put there meanwhile, an input), and copies a replaced
    /// file's permissions: the temporary, ready to be renamed, and its target.
    fn finish(self, inputs: &[&Path]) -> CliResult<(Temporary, PathBuf)> {
        let Streamed { tmp, file, path } = self;
        let f = file
            .into_inner()
            .map_err(|e| Streamed::fail(&path, e.into_error()))?;
        f.sync_all().map_err(|e| Streamed::fail(&path, e))?;
        drop(f);
        refuse(&path, true, inputs)?;
        if let Some(old) = fs::metadata(&path).ok().filter(|m| m.is_file()) {
            fs::set_permissions(&tmp.path, old.permissions())
                .map_err(|e| Streamed::fail(&path, e))?;
        }
        Ok((tmp, path))
    }
}

/// An advisory lock on a result directory, held until dropped (see the module docs).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

/// Creates `dir` if needed and locks it for writing a result set: waits (saying so on
/// stderr) while another run holds the lock.
pub fn lock_dir(dir: &Path) -> CliResult<DirLock> {
    let fail = |e: io::Error| CliError::input(format!("cannot write into {}: {e}", dir.display()));
    fs::create_dir_all(dir)
        .map_err(|e| CliError::input(format!("cannot create {}: {e}", dir.display())))?;
    let file = fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(dir.join(LOCK_FILE))
        .map_err(fail)?;
    match fs4::FileExt::try_lock(&file) {
        Ok(()) => {}
        Err(fs4::TryLockError::WouldBlock) => {
            stderr_line!(
                "illum: waiting for another run writing into {}",
                dir.display()
            );
            fs4::FileExt::lock(&file).map_err(fail)?;
        }
        Err(fs4::TryLockError::Error(e)) => return Err(fail(e)),
    }
    Ok(DirLock { _file: file })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("illum-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    /// A file written through `write_file_with` in writes of every size, past several
    /// writeback chunks (started as it goes), holds every byte in order and replaces the
    /// previous file.
    #[test]
    fn a_file_written_with_its_writeback_started_holds_every_byte() {
        let d = tmpdir("writeback");
        let path = d.join("doc.json");
        fs::write(&path, b"old").unwrap();
        let total = 2 * WRITEBACK_CHUNK as usize + 12_345;
        let expected: Vec<u8> = (0..total).map(|i| (i * 7 + i / 4099) as u8).collect();
        write_file_with(&path, true, &[], |w| {
            // Pieces of 1 byte to 3 MB, some through the buffer and some past it.
            let (mut at, mut size) = (0, 1);
            while at < total {
                let end = (at + size).min(total);
                if size % 2 == 0 {
                    w.flush()?;
                    w.get_mut().write_all(&expected[at..end])?;
                } else {
                    w.write_all(&expected[at..end])?;
                }
                at = end;
                size = size * 5 + 1;
            }
            Ok(())
        })
        .unwrap();
        assert!(
            fs::read(&path).unwrap() == expected,
            "the file's bytes differ"
        );
        let _ = fs::remove_dir_all(&d);
    }

    #[test]
    fn a_second_lock_on_a_directory_waits_for_the_first() {
        let d = tmpdir("lock");
        let first = lock_dir(&d).unwrap();
        let f = File::open(d.join(LOCK_FILE)).unwrap();
        assert!(matches!(
            fs4::FileExt::try_lock(&f),
            Err(fs4::TryLockError::WouldBlock)
        ));
        drop(first);
        assert!(fs4::FileExt::try_lock(&f).is_ok());
    }

    /// A write that fails (the disk full, simulated by a writer that fails on the second
    /// file of three) leaves the previous set as it was and no temporary behind; before, the
    /// set was written file by file and the first file was already replaced.
    #[test]
    fn a_failed_write_leaves_the_previous_set_whole() {
        let d = tmpdir("set");
        let set = |tag: &str| -> Vec<(String, Vec<u8>)> {
            ["a.csv", "b.svg", "c.png"]
                .iter()
                .map(|n| (n.to_string(), format!("{tag} {n}").into_bytes()))
                .collect()
        };
        write_set(&d, &set("old"), &[]).unwrap();
        let full = |f: &mut File, bytes: &[u8]| -> io::Result<()> {
            if bytes.ends_with(b"b.svg") {
                f.write_all(&bytes[..2])?;
                return Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"));
            }
            write_synced(f, bytes)
        };
        let e = write_set_with(&d, &set("new"), Vec::new(), &[], &full).unwrap_err();
        assert!(
            e.to_string().contains("b.svg") && e.to_string().contains("no space"),
            "{e}"
        );
        let mut names: Vec<String> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        // The first set's record stays too (the failed set recorded nothing).
        assert_eq!(names, [SET_RECORD, "a.csv", "b.svg", "c.png"]);
        assert_eq!(recorded(&d).len(), 3);
        for (n, bytes) in set("old") {
            assert_eq!(fs::read(d.join(&n)).unwrap(), bytes, "{n}");
        }
        assert!(temporaries().iter().all(|t| !t.starts_with(&d)));
        write_set(&d, &set("new"), &[]).unwrap();
        assert_eq!(fs::read(d.join("c.png")).unwrap(), b"new c.png");
    }

    /// The record is part of the set: a directory at `.illum.set` fails the set before any
    /// rename (before, every file was replaced, then the record failed).
    #[test]
    fn a_record_that_cannot_be_written_leaves_the_set_unwritten() {
        let d = tmpdir("record");
        fs::create_dir(d.join(SET_RECORD)).unwrap();
        let files = vec![("a.csv".to_string(), b"a".to_vec())];
        let e = write_set(&d, &files, &[]).unwrap_err();
        assert!(e.to_string().contains("it is a directory"), "{e}");
        assert!(!d.join("a.csv").exists());
        assert!(temporaries().iter().all(|t| !t.starts_with(&d)));
    }

    #[test]
    fn temporaries_are_registered_until_renamed_or_removed() {
        let d = tmpdir("registry");
        let p = d.join("a.txt");
        write_file(&p, b"x", false, &[]).unwrap();
        assert!(temporaries().iter().all(|t| !t.starts_with(&d)));
        let t = Temporary::new(d.join(".b.tmp"));
        File::create(&t.path).unwrap();
        assert!(temporaries().contains(&t.path));
        let path = t.path.clone();
        t.remove();
        assert!(!path.exists() && !temporaries().contains(&path));
    }
}

//! What the commands print: lines on standard output, notes and errors on standard error.
//!
//! `println!` panics when a write fails, and one fails whenever the reader of a pipe has gone
//! (`rotpend presets | head -1`). The [`say!`](crate::say) macro writes the same line but
//! returns the error; the commands pass it on with `?`, and the binary ends quietly on it
//! ([`is_closed_pipe`]) with [`CLOSED_PIPE_EXIT_CODE`], as a Unix tool that SIGPIPE stops. The
//! commands print only after their output is written, so a closed pipe never leaves half of it.
//! [`note!`](crate::note) is `eprintln!` without its panic.

use std::fmt;
use std::io::{self, Write};

/// The exit code after the reader of standard output went away: 128 + SIGPIPE, what a shell
/// reports for a program that the signal stopped.
pub const CLOSED_PIPE_EXIT_CODE: u8 = 141;

/// `println!`'s line, returning the write's error (`std::io::Result<()>`) instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::terminal::line(format_args!($($arg)*))
    };
}

/// Writes `args` and a newline on standard output.
pub fn line(args: fmt::Arguments) -> io::Result<()> {
    let mut out = io::stdout().lock();
    out.write_fmt(args)?;
    out.write_all(b"\n")?;
    out.flush()
}

/// Writes `text` as it is (a file's text, ending in its own newline) on standard output.
pub fn text(text: &str) -> io::Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// `eprintln!`'s line, for notes beside the output: where stderr is closed there is no one left
/// to tell, so a failed write is dropped instead of `eprintln!`'s panic.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::terminal::note_line(format_args!($($arg)*))
    };
}

/// Writes `args` and a newline on standard error, dropping a failed write (see
/// [`note!`](crate::note)).
pub fn note_line(args: fmt::Arguments) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// Whether `e`, or one of its causes, is a write to a pipe that its reader has closed.
pub fn is_closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| cause.downcast_ref::<io::Error>().is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe))
}

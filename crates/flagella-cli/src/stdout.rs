//! Standard output that never panics: `println!` panics when the reader has gone away
//! (`flagella modes | head -1`) or the device is full (`> /dev/full`). Output is collected
//! and written once; a closed pipe ends the program quietly (the reader wanted no more), any
//! other failure is an error naming standard output.

use std::io::{ErrorKind, Write};

/// Writes `text` to standard output and flushes it.
pub fn print(text: &str) -> miette::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(miette::miette!("cannot write to standard output: {e}")),
    }
}

//! The stdio transport: one JSON object per line in, one per line out (a ROS 2 node, or
//! any program, spawns the server and talks over its pipes); logs go to stderr.

use std::io::{self, BufRead, Write};

use crate::protocol::{MAX_MESSAGE, ProtocolError, error};
use crate::session::Session;

/// One line read, kept within the size limit.
enum Line {
    /// The line, without its newline.
    Text(String),
    /// Longer than the limit (read to its end and dropped): its length.
    TooLong(usize),
    /// Not UTF-8.
    NotText,
}

/// Reads a line of at most `max` bytes (a longer one is read to its end and dropped,
/// so memory stays bounded); `None` at the end of the input.
fn read_line(input: &mut impl BufRead, max: usize) -> io::Result<Option<Line>> {
    let mut buf = Vec::new();
    let mut len = 0usize;
    loop {
        let chunk = input.fill_buf()?;
        if chunk.is_empty() {
            if len == 0 {
                return Ok(None);
            }
            break;
        }
        let (part, found) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (&chunk[..i], Some(i + 1)),
            None => (chunk, None),
        };
        len += part.len();
        if len <= max {
            buf.extend_from_slice(part);
        }
        let used = found.unwrap_or(chunk.len());
        input.consume(used);
        if found.is_some() {
            break;
        }
    }
    if len > max {
        return Ok(Some(Line::TooLong(len)));
    }
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    Ok(Some(String::from_utf8(buf).map_or(Line::NotText, Line::Text)))
}

/// Serves `session` over `input` and `output` until the input ends: every line answered
/// in order, the pushes after the answer (this connection receives them once it has
/// subscribed). Blank lines are skipped.
pub fn serve_stdio(
    session: &mut Session<'_>,
    mut input: impl BufRead,
    mut output: impl Write,
) -> io::Result<()> {
    while let Some(line) = read_line(&mut input, MAX_MESSAGE)? {
        let out = match line {
            Line::Text(t) if t.trim().is_empty() => continue,
            Line::Text(t) => session.handle(0, &t),
            Line::TooLong(size) => {
                vec![(0, error(None, &ProtocolError::TooLarge { size, limit: MAX_MESSAGE }).to_string())]
            }
            Line::NotText => {
                let e =
                    ProtocolError::NotJson { line: 1, column: 1, message: "the line is not UTF-8".into() };
                vec![(0, error(None, &e).to_string())]
            }
        };
        for (_, text) in out {
            output.write_all(text.as_bytes())?;
            output.write_all(b"\n")?;
        }
        output.flush()?;
    }
    Ok(())
}

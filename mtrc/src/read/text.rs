//! A byte tokenizer for the text formats that tracks 1-based line and column.
//!
//! Tokens are runs of non-whitespace bytes. An optional comment byte (`#` for
//! Netpbm) skips to the end of the line. Works on raw bytes, so non-UTF-8
//! input is reported, never a panic.
use crate::error::ReadError;

/// One token and where it starts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tok<'a> {
    pub text: &'a [u8],
    pub line: u32,
    pub col: u32,
}

impl Tok<'_> {
    /// The token as text for messages (lossy for non-UTF-8).
    pub fn show(&self) -> String {
        // Non-ASCII bytes are shown escaped (`\xff`), so the message is
        // always plain ASCII whatever the input.
        let cut = &self.text[..self.text.len().min(40)];
        let more = if cut.len() < self.text.len() {
            "..."
        } else {
            ""
        };
        format!("'{}{more}'", cut.escape_ascii())
    }
}

/// Cursor over bytes.
#[derive(Debug)]
pub(crate) struct Cursor<'a> {
    pub file: &'a str,
    pub bytes: &'a [u8],
    pub pos: usize,
    pub line: u32,
    pub col: u32,
    pub comment: Option<u8>,
}

impl<'a> Cursor<'a> {
    pub fn new(file: &'a str, bytes: &'a [u8]) -> Self {
        Cursor {
            file,
            bytes,
            pos: 0,
            line: 1,
            col: 1,
            comment: None,
        }
    }

    fn bump(&mut self) {
        if self.bytes[self.pos] == b'\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        self.pos += 1;
    }

    /// Skips whitespace and comments.
    pub fn skip_ws(&mut self) {
        while self.pos < self.bytes.len() {
            let b = self.bytes[self.pos];
            if b.is_ascii_whitespace() {
                self.bump();
            } else if Some(b) == self.comment {
                while self.pos < self.bytes.len() && self.bytes[self.pos] != b'\n' {
                    self.bump();
                }
            } else {
                break;
            }
        }
    }

    /// Next token, or `None` at the end.
    pub fn next(&mut self) -> Option<Tok<'a>> {
        self.skip_ws();
        if self.pos >= self.bytes.len() {
            return None;
        }
        let (start, line, col) = (self.pos, self.line, self.col);
        while self.pos < self.bytes.len()
            && !self.bytes[self.pos].is_ascii_whitespace()
            && Some(self.bytes[self.pos]) != self.comment
        {
            self.bump();
        }
        Some(Tok {
            text: &self.bytes[start..self.pos],
            line,
            col,
        })
    }

    /// An error at the current position.
    pub fn err_here(&self, msg: impl Into<String>) -> ReadError {
        ReadError::at(self.file, self.line, self.col, msg)
    }

    /// An error at a token.
    pub fn err_at(&self, t: &Tok<'_>, msg: impl Into<String>) -> ReadError {
        ReadError::at(self.file, t.line, t.col, msg)
    }

    /// Next token, or an "expected WHAT, found end of file" error.
    pub fn expect(&mut self, what: &str) -> Result<Tok<'a>, ReadError> {
        match self.next() {
            Some(t) => Ok(t),
            None => Err(self.err_here(format!("expected {what}, found end of file"))),
        }
    }

    /// Next token as an unsigned integer no larger than `max`.
    pub fn uint(&mut self, what: &str, max: u64) -> Result<u64, ReadError> {
        let t = self.expect(what)?;
        match core::str::from_utf8(t.text)
            .ok()
            .and_then(|s| s.parse::<u64>().ok())
        {
            Some(v) if v <= max => Ok(v),
            Some(v) => Err(self.err_at(&t, format!("expected {what} (at most {max}), found {v}"))),
            None => Err(self.err_at(&t, format!("expected {what}, found {}", t.show()))),
        }
    }

    /// Next token as a finite number.
    pub fn float(&mut self, what: &str) -> Result<f64, ReadError> {
        let t = self.expect(what)?;
        match core::str::from_utf8(t.text)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
        {
            Some(v) if v.is_finite() => Ok(v),
            Some(_) => Err(self.err_at(
                &t,
                format!("expected {what} as a finite number, found {}", t.show()),
            )),
            None => Err(self.err_at(&t, format!("expected {what}, found {}", t.show()))),
        }
    }
}

//! A small JSON parser that keeps the byte offset of every value, so that
//! errors in GeoJSON and earcut files can point at a line and column (a
//! `serde_json::Value` forgets where things were).
//!
//! RFC 8259 grammar; strings are decoded (escapes, surrogate pairs), numbers
//! must be finite as `f64`, nesting is limited to [`MAX_DEPTH`] so that no
//! input can exhaust the stack. Non-UTF-8 bytes inside strings are an error.
use crate::error::ReadError;

/// Deepest nesting of arrays and objects accepted.
pub const MAX_DEPTH: usize = 128;

/// A JSON value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum J {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Node>),
    Obj(Vec<(String, Node)>),
}

/// A value and the byte offset where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node {
    pub v: J,
    pub pos: usize,
}

impl Node {
    /// Member `key` of an object (the first one, if repeated).
    pub fn get(&self, key: &str) -> Option<&Node> {
        match &self.v {
            J::Obj(m) => m.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
    pub fn as_str(&self) -> Option<&str> {
        match &self.v {
            J::Str(s) => Some(s),
            _ => None,
        }
    }
    pub fn as_array(&self) -> Option<&[Node]> {
        match &self.v {
            J::Arr(a) => Some(a),
            _ => None,
        }
    }
    pub fn as_f64(&self) -> Option<f64> {
        match self.v {
            J::Num(x) => Some(x),
            _ => None,
        }
    }
    /// A short description for messages.
    pub fn kind(&self) -> String {
        match &self.v {
            J::Null => "null".into(),
            J::Bool(b) => b.to_string(),
            J::Num(x) => x.to_string(),
            J::Str(s) => format!("{:?}", s.chars().take(40).collect::<String>()),
            J::Arr(_) => "an array".into(),
            J::Obj(_) => "an object".into(),
        }
    }
}

/// 1-based line and byte column of an offset.
pub(crate) fn line_col(bytes: &[u8], pos: usize) -> (u32, u32) {
    let pos = pos.min(bytes.len());
    let line = bytes[..pos].iter().filter(|b| **b == b'\n').count() as u32 + 1;
    let col = bytes[..pos]
        .iter()
        .rev()
        .take_while(|b| **b != b'\n')
        .count() as u32
        + 1;
    (line, col)
}

/// An error at a byte offset of `bytes`.
pub(crate) fn err_at(name: &str, bytes: &[u8], pos: usize, msg: impl Into<String>) -> ReadError {
    let (l, c) = line_col(bytes, pos);
    ReadError::at(name, l, c, msg)
}

struct P<'a> {
    name: &'a str,
    b: &'a [u8],
    i: usize,
}

impl P<'_> {
    fn err(&self, pos: usize, msg: impl Into<String>) -> ReadError {
        err_at(self.name, self.b, pos, msg)
    }
    fn ws(&mut self) {
        while self.i < self.b.len() && matches!(self.b[self.i], b' ' | b'\t' | b'\n' | b'\r') {
            self.i += 1;
        }
    }
    fn found(&self) -> String {
        match self.b.get(self.i) {
            None => "end of file".into(),
            Some(&c) if c.is_ascii_graphic() => format!("'{}'", c as char),
            Some(&c) => format!("byte 0x{c:02x}"),
        }
    }
    fn value(&mut self, depth: usize) -> Result<Node, ReadError> {
        self.ws();
        let pos = self.i;
        let v = match self.b.get(self.i) {
            None => return Err(self.err(pos, "expected a JSON value, found end of file")),
            Some(b'{') => {
                if depth >= MAX_DEPTH {
                    return Err(self.err(
                        pos,
                        format!("expected at most {MAX_DEPTH} levels of nesting"),
                    ));
                }
                self.i += 1;
                let mut m = Vec::new();
                self.ws();
                if self.b.get(self.i) == Some(&b'}') {
                    self.i += 1;
                } else {
                    loop {
                        self.ws();
                        if self.b.get(self.i) != Some(&b'"') {
                            return Err(self.err(
                                self.i,
                                format!("expected a member name in quotes, found {}", self.found()),
                            ));
                        }
                        let k = self.string()?;
                        self.ws();
                        if self.b.get(self.i) != Some(&b':') {
                            return Err(self.err(
                                self.i,
                                format!("expected ':' after a member name, found {}", self.found()),
                            ));
                        }
                        self.i += 1;
                        let v = self.value(depth + 1)?;
                        m.push((k, v));
                        self.ws();
                        match self.b.get(self.i) {
                            Some(b',') => self.i += 1,
                            Some(b'}') => {
                                self.i += 1;
                                break;
                            }
                            _ => {
                                return Err(self.err(
                                    self.i,
                                    format!(
                                        "expected ',' or '}}' in an object, found {}",
                                        self.found()
                                    ),
                                ));
                            }
                        }
                    }
                }
                J::Obj(m)
            }
            Some(b'[') => {
                if depth >= MAX_DEPTH {
                    return Err(self.err(
                        pos,
                        format!("expected at most {MAX_DEPTH} levels of nesting"),
                    ));
                }
                self.i += 1;
                let mut a = Vec::new();
                self.ws();
                if self.b.get(self.i) == Some(&b']') {
                    self.i += 1;
                } else {
                    loop {
                        a.push(self.value(depth + 1)?);
                        self.ws();
                        match self.b.get(self.i) {
                            Some(b',') => self.i += 1,
                            Some(b']') => {
                                self.i += 1;
                                break;
                            }
                            _ => {
                                return Err(self.err(
                                    self.i,
                                    format!(
                                        "expected ',' or ']' in an array, found {}",
                                        self.found()
                                    ),
                                ));
                            }
                        }
                    }
                }
                J::Arr(a)
            }
            Some(b'"') => J::Str(self.string()?),
            Some(b't') => self.word("true", J::Bool(true))?,
            Some(b'f') => self.word("false", J::Bool(false))?,
            Some(b'n') => self.word("null", J::Null)?,
            Some(b'-' | b'0'..=b'9') => J::Num(self.number()?),
            Some(_) => {
                return Err(self.err(
                    pos,
                    format!("expected a JSON value, found {}", self.found()),
                ));
            }
        };
        Ok(Node { v, pos })
    }
    fn word(&mut self, w: &str, v: J) -> Result<J, ReadError> {
        if self.b[self.i..].starts_with(w.as_bytes()) {
            self.i += w.len();
            Ok(v)
        } else {
            Err(self.err(
                self.i,
                format!("expected a JSON value, found {}", self.found()),
            ))
        }
    }
    fn number(&mut self) -> Result<f64, ReadError> {
        let start = self.i;
        let digits = |p: &mut Self| {
            let s = p.i;
            while p.i < p.b.len() && p.b[p.i].is_ascii_digit() {
                p.i += 1;
            }
            p.i > s
        };
        if self.b.get(self.i) == Some(&b'-') {
            self.i += 1;
        }
        let int_start = self.i;
        if !digits(self) || (self.b[int_start] == b'0' && self.i - int_start > 1) {
            return Err(self.err(start, "expected a JSON number (digits, no leading zeros)"));
        }
        if self.b.get(self.i) == Some(&b'.') {
            self.i += 1;
            if !digits(self) {
                return Err(self.err(self.i, "expected digits after '.' in a number"));
            }
        }
        if matches!(self.b.get(self.i), Some(b'e' | b'E')) {
            self.i += 1;
            if matches!(self.b.get(self.i), Some(b'+' | b'-')) {
                self.i += 1;
            }
            if !digits(self) {
                return Err(self.err(self.i, "expected digits in a number's exponent"));
            }
        }
        let text = core::str::from_utf8(&self.b[start..self.i]).unwrap_or("");
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.err(
                start,
                format!("expected a finite number, found {text} (out of range)"),
            )),
        }
    }
    fn string(&mut self) -> Result<String, ReadError> {
        let start = self.i;
        self.i += 1; // opening quote
        let mut out: Vec<u8> = Vec::new();
        loop {
            let Some(&c) = self.b.get(self.i) else {
                return Err(self.err(
                    start,
                    "expected a closing '\"' for this string, found end of file",
                ));
            };
            match c {
                b'"' => {
                    self.i += 1;
                    break;
                }
                b'\\' => {
                    let e = self.b.get(self.i + 1).copied();
                    let simple = match e {
                        Some(b'"') => Some(b'"'),
                        Some(b'\\') => Some(b'\\'),
                        Some(b'/') => Some(b'/'),
                        Some(b'b') => Some(8),
                        Some(b'f') => Some(12),
                        Some(b'n') => Some(b'\n'),
                        Some(b'r') => Some(b'\r'),
                        Some(b't') => Some(b'\t'),
                        _ => None,
                    };
                    if let Some(s) = simple {
                        out.push(s);
                        self.i += 2;
                    } else if e == Some(b'u') {
                        let hex = |p: &Self, at: usize| -> Option<u32> {
                            let h = p.b.get(at..at + 4)?;
                            u32::from_str_radix(core::str::from_utf8(h).ok()?, 16).ok()
                        };
                        let Some(mut cp) = hex(self, self.i + 2) else {
                            return Err(self.err(self.i, "expected 4 hex digits after \\u"));
                        };
                        self.i += 6;
                        if (0xd800..0xdc00).contains(&cp) {
                            let lo = if self.b.get(self.i..self.i + 2) == Some(b"\\u") {
                                hex(self, self.i + 2)
                            } else {
                                None
                            };
                            match lo {
                                Some(l) if (0xdc00..0xe000).contains(&l) => {
                                    cp = 0x10000 + ((cp - 0xd800) << 10) + (l - 0xdc00);
                                    self.i += 6;
                                }
                                _ => {
                                    return Err(self
                                        .err(self.i, "expected a low surrogate \\uDC00..\\uDFFF"));
                                }
                            }
                        }
                        let ch = char::from_u32(cp).ok_or_else(|| {
                            self.err(self.i - 6, "expected a valid unicode code point")
                        })?;
                        let mut buf = [0u8; 4];
                        out.extend_from_slice(ch.encode_utf8(&mut buf).as_bytes());
                    } else {
                        return Err(self.err(
                            self.i,
                            "expected a JSON escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)",
                        ));
                    }
                }
                0..=0x1f => {
                    return Err(self.err(self.i, "expected no control characters inside a string"));
                }
                _ => {
                    out.push(c);
                    self.i += 1;
                }
            }
        }
        String::from_utf8(out).map_err(|e| {
            self.err(
                start + 1 + e.utf8_error().valid_up_to(),
                "expected UTF-8 text inside a string",
            )
        })
    }
}

/// Parses a whole JSON document.
pub(crate) fn parse(name: &str, bytes: &[u8]) -> Result<Node, ReadError> {
    let mut p = P {
        name,
        b: bytes,
        i: 0,
    };
    if bytes.starts_with(b"\xef\xbb\xbf") {
        p.i = 3; // a UTF-8 byte-order mark
    }
    let v = p.value(0)?;
    p.ws();
    if p.i < bytes.len() {
        return Err(p.err(
            p.i,
            format!(
                "expected end of file after the JSON value, found {}",
                p.found()
            ),
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Compares with serde_json, an independent parser, on valid documents.
    fn same(n: &Node, v: &serde_json::Value) -> bool {
        match (&n.v, v) {
            (J::Null, serde_json::Value::Null) => true,
            (J::Bool(a), serde_json::Value::Bool(b)) => a == b,
            (J::Num(a), serde_json::Value::Number(b)) => Some(*a) == b.as_f64(),
            (J::Str(a), serde_json::Value::String(b)) => a == b,
            (J::Arr(a), serde_json::Value::Array(b)) => {
                a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(x, y))
            }
            (J::Obj(a), serde_json::Value::Object(b)) => {
                a.len() == b.len() && a.iter().all(|(k, x)| b.get(k).is_some_and(|y| same(x, y)))
            }
            _ => false,
        }
    }

    fn same_as_serde(src: &str) {
        let ours = parse("t", src.as_bytes()).unwrap();
        let theirs: serde_json::Value = serde_json::from_str(src).unwrap();
        assert!(same(&ours, &theirs), "{src}");
    }

    #[test]
    fn agrees_with_serde_json() {
        for src in [
            r#"{"a": [1, -2.5, 3e2, 0.5E-1], "b": {"c": null, "d": true, "e": false}, "s": "x\"\\\/\n\u00e9\ud83d\ude00"}"#,
            "[]",
            " [ [ ] , { } ] ",
            r#"{"type":"FeatureCollection","features":[]}"#,
        ] {
            same_as_serde(src);
        }
    }

    #[test]
    fn agrees_with_serde_json_on_every_json_file_in_the_repository() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut n = 0;
        for dir in ["maps", "maps/external", "tests/malformed"] {
            for e in std::fs::read_dir(root.join(dir)).unwrap() {
                let p = e.unwrap().path();
                if !matches!(
                    p.extension().and_then(|x| x.to_str()),
                    Some("json" | "geojson")
                ) {
                    continue;
                }
                let bytes = std::fs::read(&p).unwrap();
                let ours = parse("t", &bytes);
                match serde_json::from_slice::<serde_json::Value>(&bytes) {
                    Ok(v) => assert!(same(ours.as_ref().unwrap(), &v), "{}", p.display()),
                    Err(_) => assert!(ours.is_err(), "{}", p.display()),
                }
                n += 1;
            }
        }
        assert!(n >= 15, "{n}");
    }

    #[test]
    fn positions_and_errors() {
        let src = b"{\n  \"a\": [1,\n    2]\n}";
        let v = parse("t", src).unwrap();
        let a = v.get("a").unwrap();
        assert_eq!(line_col(src, a.pos), (2, 8));
        assert_eq!(line_col(src, a.as_array().unwrap()[1].pos), (3, 5));
        let cases: [(&[u8], &str); 8] = [
            (
                b"{\"a\" 1}",
                "t:1:6: expected ':' after a member name, found '1'",
            ),
            (b"[1,]", "t:1:4: expected a JSON value, found ']'"),
            (
                b"[1 2]",
                "t:1:4: expected ',' or ']' in an array, found '2'",
            ),
            (
                b"[01]",
                "t:1:2: expected a JSON number (digits, no leading zeros)",
            ),
            (
                b"[1e999]",
                "t:1:2: expected a finite number, found 1e999 (out of range)",
            ),
            (b"[NaN]", "t:1:2: expected a JSON value, found 'N'"),
            (b"\"\xff\"", "t:1:2: expected UTF-8 text inside a string"),
            (
                b"[1] x",
                "t:1:5: expected end of file after the JSON value, found 'x'",
            ),
        ];
        for (src, want) in cases {
            assert_eq!(parse("t", src).unwrap_err().to_string(), want);
        }
        let deep = "[".repeat(100_000);
        assert!(
            parse("t", deep.as_bytes())
                .unwrap_err()
                .to_string()
                .contains("levels of nesting")
        );
    }
}

//! What a `.mtr` file holds, for people and for tools.
//!
//! In: `.mtr` bytes (validated by `mtr-runtime`'s loader, so these reports
//! see exactly what a game sees). Out: the JSON dump ([`write_json`]),
//! written to any [`std::io::Write`] as it is produced, compact by default or
//! indented; the text report is [`crate::mtrfile::inspect_text`], with
//! [`crate::mtrfile::inspect_text_limited`] for a summary of large files.
//!
//! The JSON schema (field by field, with units, and its version rule) is
//! `formats/INSPECT-JSON.md`; [`JSON_SCHEMA`] and [`JSON_VERSION`] are its
//! name and version, written first in every dump. Memory: the file's bytes,
//! plus 12 bytes per interval entry (the entries regrouped by MTR, since the
//! file keeps them by cell), plus one grid row; nothing is built as a tree.
use crate::mtrfile::MtrFileError;
use mtr_runtime::MtrMap;
use std::io::{self, Write};

/// The `"schema"` value of every dump.
pub const JSON_SCHEMA: &str = "mtrc-inspect";
/// The `"version"` of the dump's schema: bumped when a field is removed or
/// changes meaning (adding fields does not bump it).
pub const JSON_VERSION: u32 = 1;

/// Why a report could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum InspectError {
    /// The bytes are not a valid `.mtr` file.
    #[error(transparent)]
    File(#[from] MtrFileError),
    /// Writing the report failed (a closed pipe, a full disk).
    #[error("cannot write the report: {0}")]
    Write(#[from] io::Error),
}

impl From<mtr_runtime::LoadError> for InspectError {
    fn from(e: mtr_runtime::LoadError) -> Self {
        InspectError::File(MtrFileError::Load(e))
    }
}

/// `true` when `bytes` start with the `.mtr` magic (whatever follows).
pub fn has_mtr_magic(bytes: &[u8]) -> bool {
    bytes.starts_with(&mtr_format::layout::MAGIC)
}

/// Counts over a whole file, as `inspect` prints them.
#[derive(Clone, Debug, PartialEq)]
pub struct FileStats {
    /// All cells. [Unit: cells]
    pub cells: u64,
    /// Free cells. [Unit: cells]
    pub free_cells: u64,
    /// Free cells with at least one interval entry. [Unit: cells]
    pub covered_free_cells: u64,
    /// MTRs.
    pub mtrs: u32,
    /// Interval entries (cell, MTR) over all cells.
    pub interval_entries: u64,
    /// Supporting-path vertices over all MTRs.
    pub path_vertices: u64,
    /// Unordered pairs of MTRs that share a cell.
    pub overlapping_pairs: u64,
    /// The file's size. [Unit: bytes]
    pub bytes: u64,
}

impl FileStats {
    /// Of a validated map whose file is `bytes` long.
    pub fn of(m: &MtrMap<'_>, bytes: usize) -> FileStats {
        let f = m.file();
        let mut free = 0u64;
        let mut covered = 0u64;
        for i in 0..f.cell_count() {
            if m.is_free(i) {
                free += 1;
                covered += u64::from(m.entries(i).next().is_some());
            }
        }
        FileStats {
            cells: u64::from(f.cell_count()),
            free_cells: free,
            covered_free_cells: covered,
            mtrs: m.mtr_count(),
            interval_entries: u64::from(f.entry_count()),
            path_vertices: u64::from(f.vertex_count()),
            overlapping_pairs: u64::from(f.overlap_count() / 2),
            bytes: bytes as u64,
        }
    }
    /// Covered share of the free cells, 0..=1 (1 without free cells).
    pub fn coverage(&self) -> f64 {
        ratio(self.covered_free_cells, self.free_cells, 1.0)
    }
}

fn ratio(a: u64, b: u64, none: f64) -> f64 {
    if b == 0 { none } else { a as f64 / b as f64 }
}

/// A minimal streaming JSON writer: objects and arrays are opened and
/// closed explicitly, commas and (with `pretty`) newlines and two-space
/// indents are placed by it. Arrays opened with `inline` stay on one line.
struct Json<W: Write> {
    out: W,
    pretty: bool,
    /// Per open container: (has an element already, is inline).
    stack: Vec<(bool, bool)>,
    /// A key was just written; the next value follows it directly.
    after_key: bool,
}

impl<W: Write> Json<W> {
    fn new(out: W, pretty: bool) -> Self {
        Json {
            out,
            pretty,
            stack: Vec::new(),
            after_key: false,
        }
    }
    fn inline(&self) -> bool {
        self.stack.last().is_some_and(|s| s.1)
    }
    fn newline(&mut self) -> io::Result<()> {
        if self.pretty {
            self.out.write_all(b"\n")?;
            for _ in 0..self.stack.len() {
                self.out.write_all(b"  ")?;
            }
        }
        Ok(())
    }
    /// Comma and line break before a new element of the open container.
    fn element(&mut self) -> io::Result<()> {
        if self.after_key {
            self.after_key = false;
            return Ok(());
        }
        let inline = self.inline();
        if let Some(top) = self.stack.last_mut() {
            let first = !top.0;
            top.0 = true;
            if !first {
                self.out
                    .write_all(if inline && self.pretty { b", " } else { b"," })?;
            }
            if !inline {
                self.newline()?;
            }
        }
        Ok(())
    }
    fn open(&mut self, c: u8, inline: bool) -> io::Result<()> {
        self.element()?;
        self.out.write_all(&[c])?;
        self.stack.push((false, inline || self.inline()));
        Ok(())
    }
    fn close(&mut self, c: u8) -> io::Result<()> {
        let (any, inline) = self.stack.pop().unwrap_or((false, false));
        if any && !inline {
            self.newline()?;
        }
        self.out.write_all(&[c])
    }
    fn key(&mut self, k: &str) -> io::Result<()> {
        self.element()?;
        self.string_raw(k)?;
        self.out.write_all(if self.pretty { b": " } else { b":" })?;
        self.after_key = true;
        Ok(())
    }
    fn string_raw(&mut self, s: &str) -> io::Result<()> {
        self.out.write_all(b"\"")?;
        for ch in s.chars() {
            match ch {
                '"' => self.out.write_all(b"\\\"")?,
                '\\' => self.out.write_all(b"\\\\")?,
                '\n' => self.out.write_all(b"\\n")?,
                '\r' => self.out.write_all(b"\\r")?,
                '\t' => self.out.write_all(b"\\t")?,
                c if (c as u32) < 0x20 => write!(self.out, "\\u{:04x}", c as u32)?,
                c => write!(self.out, "{c}")?,
            }
        }
        self.out.write_all(b"\"")
    }
    fn str(&mut self, s: &str) -> io::Result<()> {
        self.element()?;
        self.string_raw(s)
    }
    fn uint(&mut self, v: u64) -> io::Result<()> {
        self.element()?;
        write!(self.out, "{v}")
    }
    fn bool(&mut self, v: bool) -> io::Result<()> {
        self.element()?;
        self.out.write_all(if v { b"true" } else { b"false" })
    }
    /// A number in the shortest form that reads back as the same `f64`
    /// (`null` for a non-finite value, which a valid file never holds).
    fn num(&mut self, v: f64) -> io::Result<()> {
        self.element()?;
        if v.is_finite() {
            write!(self.out, "{v:?}")
        } else {
            self.out.write_all(b"null")
        }
    }
    fn kv_uint(&mut self, k: &str, v: u64) -> io::Result<()> {
        self.key(k)?;
        self.uint(v)
    }
    fn kv_num(&mut self, k: &str, v: f64) -> io::Result<()> {
        self.key(k)?;
        self.num(v)
    }
    fn kv_str(&mut self, k: &str, v: &str) -> io::Result<()> {
        self.key(k)?;
        self.str(v)
    }
}

/// Writes the JSON dump of the `.mtr` file `bytes` to `out`, as it goes,
/// ending with a newline. Schema: `formats/INSPECT-JSON.md`.
///
/// # Errors
/// [`InspectError::File`] (before anything is written) for an invalid
/// file; [`InspectError::Write`] when `out` fails.
pub fn write_json(bytes: &[u8], out: impl Write, pretty: bool) -> Result<(), InspectError> {
    let m = MtrMap::from_bytes(bytes)?;
    let f = m.file();
    let stats = FileStats::of(&m, bytes.len());
    let (w, h) = (m.width(), m.height());
    let mut j = Json::new(out, pretty);
    j.open(b'{', false)?;
    j.kv_str("schema", JSON_SCHEMA)?;
    j.kv_uint("version", u64::from(JSON_VERSION))?;
    j.key("file")?;
    j.open(b'{', false)?;
    j.kv_uint("format_version", u64::from(mtr_format::layout::VERSION))?;
    j.kv_uint("bytes", stats.bytes)?;
    j.kv_uint("flags", u64::from(f.flags()))?;
    j.key("wide_deltas")?;
    j.bool(f.flags() & mtr_format::layout::FLAG_WIDE_DELTAS != 0)?;
    j.kv_uint("block_free_cells", 1u64 << f.block_shift())?;
    j.key("sections")?;
    j.open(b'[', false)?;
    for (i, (off, len)) in f.sections().iter().enumerate() {
        j.open(b'{', true)?;
        j.kv_str("kind", mtr_format::layout::kind::name(i as u32 + 1))?;
        j.kv_uint("offset", u64::from(*off))?;
        j.kv_uint("bytes", u64::from(*len))?;
        j.close(b'}')?;
    }
    j.close(b']')?;
    j.close(b'}')?;
    j.kv_str("name", m.name())?;
    j.kv_str("source_hash", &format!("{:016x}", m.source_hash()))?;
    j.kv_str("params_hash", &format!("{:016x}", m.params_hash()))?;
    j.key("params")?;
    j.open(b'{', false)?;
    j.kv_num("lambda", m.lambda())?;
    j.kv_num("cell_size", m.params_cell_size())?;
    j.close(b'}')?;
    j.key("statistics")?;
    j.open(b'{', false)?;
    j.kv_uint("cells", stats.cells)?;
    j.kv_uint("free_cells", stats.free_cells)?;
    j.kv_uint("covered_free_cells", stats.covered_free_cells)?;
    j.kv_num("coverage", stats.coverage())?;
    j.kv_uint("mtrs", u64::from(stats.mtrs))?;
    j.kv_uint("interval_entries", stats.interval_entries)?;
    j.kv_num(
        "entries_per_free_cell",
        ratio(stats.interval_entries, stats.free_cells, 0.0),
    )?;
    j.kv_uint("path_vertices", stats.path_vertices)?;
    j.kv_uint("overlapping_pairs", stats.overlapping_pairs)?;
    j.kv_num(
        "bytes_per_free_cell",
        ratio(stats.bytes, stats.free_cells, 0.0),
    )?;
    j.close(b'}')?;
    j.key("grid")?;
    j.open(b'{', false)?;
    j.kv_uint("width", u64::from(w))?;
    j.kv_uint("height", u64::from(h))?;
    j.kv_num("cell_size", f64::from(m.cell_size()))?;
    j.key("origin")?;
    j.open(b'[', true)?;
    j.num(f64::from(m.origin()[0]))?;
    j.num(f64::from(m.origin()[1]))?;
    j.close(b']')?;
    j.key("rows")?;
    j.open(b'[', false)?;
    let mut row = String::with_capacity(w as usize);
    for r in 0..h {
        row.clear();
        for c in 0..w {
            row.push(if m.is_free(r * w + c) { '.' } else { '@' });
        }
        j.str(&row)?;
    }
    j.close(b']')?;
    j.close(b'}')?;
    // The file keeps entries by cell; regroup them by MTR (counting pass,
    // then one flat array), in cell order within each MTR.
    let n = m.mtr_count() as usize;
    let mut start = vec![0usize; n + 1];
    for cell in 0..f.cell_count() {
        for e in m.entries(cell) {
            if let Some(k) = start.get_mut(e.mtr as usize + 1) {
                *k += 1;
            }
        }
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut flat = vec![(0u32, 0f32, 0f32); start[n]];
    for cell in 0..f.cell_count() {
        for e in m.entries(cell) {
            if let Some(k) = fill.get_mut(e.mtr as usize) {
                flat[*k] = (cell, e.s, e.t);
                *k += 1;
            }
        }
    }
    j.key("mtrs")?;
    j.open(b'[', false)?;
    for id in 0..m.mtr_count() {
        j.open(b'{', false)?;
        j.kv_uint("id", u64::from(id))?;
        j.kv_uint("edge", u64::from(m.mtr_edge(id)))?;
        j.kv_num("length", f64::from(m.path_length(id)))?;
        j.key("path")?;
        j.open(b'[', true)?;
        for p in m.path_vertices(id) {
            j.open(b'[', true)?;
            j.num(f64::from(p[0]))?;
            j.num(f64::from(p[1]))?;
            j.close(b']')?;
        }
        j.close(b']')?;
        let mut overlaps: Vec<u32> = m.overlapping(id).collect();
        overlaps.sort_unstable();
        j.key("overlaps")?;
        j.open(b'[', true)?;
        for o in overlaps {
            j.uint(u64::from(o))?;
        }
        j.close(b']')?;
        j.key("cells")?;
        j.open(b'[', !pretty)?;
        let i = id as usize;
        for &(cell, s, t) in &flat[start[i]..start[i + 1]] {
            j.open(b'[', true)?;
            j.uint(u64::from(cell % w.max(1)))?;
            j.uint(u64::from(cell / w.max(1)))?;
            j.num(f64::from(s))?;
            j.num(f64::from(t))?;
            j.close(b']')?;
        }
        j.close(b']')?;
        j.close(b'}')?;
    }
    j.close(b']')?;
    j.close(b'}')?;
    j.out.write_all(b"\n")?;
    j.out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mtrfile::{decode, sample_compiled, to_bytes};

    fn dump(pretty: bool) -> serde_json::Value {
        let b = to_bytes(&sample_compiled());
        let mut out = Vec::new();
        write_json(&b, &mut out, pretty).unwrap();
        assert!(out.ends_with(b"\n"));
        if !pretty {
            assert_eq!(out.iter().filter(|&&c| c == b'\n').count(), 1, "compact");
        }
        serde_json::from_slice(&out).expect("valid JSON")
    }

    /// The dump, read back by an independent parser, says what `decode`
    /// (the loader) says, field by field; compact and pretty agree.
    #[test]
    fn json_agrees_with_decode() {
        let b = to_bytes(&sample_compiled());
        let d = decode(&b).unwrap();
        let j = dump(false);
        assert_eq!(j, dump(true));
        assert_eq!(j["schema"], JSON_SCHEMA);
        assert_eq!(j["version"], JSON_VERSION);
        assert_eq!(j["file"]["bytes"], b.len() as u64);
        assert_eq!(j["name"], "sample");
        assert_eq!(j["source_hash"], "123456789abcdef0");
        let g = &j["grid"];
        assert_eq!(
            (g["width"].as_u64(), g["height"].as_u64()),
            (Some(7), Some(5))
        );
        assert_eq!(g["cell_size"].as_f64(), Some(1.0));
        assert_eq!(g["rows"][1], "...@...");
        assert_eq!(g["rows"].as_array().unwrap().len(), 5);
        let st = &j["statistics"];
        assert_eq!(st["cells"], 35);
        assert_eq!(st["free_cells"], 32);
        assert_eq!(st["mtrs"], 3);
        // Entries: 5 + 4 + 1 in the hand-built sample.
        assert_eq!(st["interval_entries"], 10);
        assert_eq!(st["overlapping_pairs"], 1);
        let mtrs = j["mtrs"].as_array().unwrap();
        assert_eq!(mtrs.len(), d.mtrs.len());
        for (jm, dm) in mtrs.iter().zip(&d.mtrs) {
            assert_eq!(jm["id"], dm.id);
            assert_eq!(jm["edge"], dm.edge);
            assert_eq!(jm["length"].as_f64(), Some(dm.length));
            let path: Vec<[f64; 2]> = jm["path"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
                .collect();
            assert_eq!(path, dm.path);
            let cells = jm["cells"].as_array().unwrap();
            assert_eq!(cells.len(), dm.cells.len());
            for (jc, dc) in cells.iter().zip(&dm.cells) {
                assert_eq!(
                    jc[0].as_u64().unwrap() + 7 * jc[1].as_u64().unwrap(),
                    u64::from(dc.cell)
                );
                assert_eq!(jc[2].as_f64(), Some(dc.s), "s to the last bit");
                assert_eq!(jc[3].as_f64(), Some(dc.t), "t to the last bit");
            }
        }
        assert_eq!(mtrs[0]["overlaps"], serde_json::json!([1]));
        assert_eq!(mtrs[1]["overlaps"], serde_json::json!([0]));
    }

    #[test]
    fn strings_are_escaped() {
        let mut out = Vec::new();
        let mut j = Json::new(&mut out, false);
        j.open(b'[', false).unwrap();
        j.str("a\"b\\c\n\u{1}é").unwrap();
        j.close(b']').unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(v[0], "a\"b\\c\n\u{1}é");
    }

    #[test]
    fn an_invalid_file_writes_nothing() {
        let mut b = to_bytes(&sample_compiled());
        b[20] ^= 0xff;
        let mut out = Vec::new();
        assert!(write_json(&b, &mut out, false).is_err());
        assert!(out.is_empty());
        assert!(has_mtr_magic(&b));
        assert!(!has_mtr_magic(b"type octile\n"));
    }
}

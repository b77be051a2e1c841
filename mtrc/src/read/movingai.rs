//! Moving AI grid maps (`.map`, the `type octile` format of the game
//! pathfinding benchmarks).
//!
//! Layout: `type octile`, `height H`, `width W` (these two in either order),
//! `map`, then exactly H rows of exactly W characters (a trailing `\r` is
//! ignored; blank lines after the last row are allowed).
//!
//! Characters: `.` `G` (ground) and `S` (swamp, passable at a cost in the
//! benchmarks) are free; `@` `O` (out of bounds) and `T` (trees) are blocked.
//! `W` (water) is **blocked**: the benchmarks let only some agents cross
//! water, and the targets we follow walk, so water is an obstacle both for
//! their motion and, conservatively, for the camera. Any other byte is an
//! error at its line and column. Row 0 is the first map row (world `y` points
//! down the picture); cell (c, r) covers `[c, c+1]·cs × [r, r+1]·cs`.
use super::text::Tok;
use crate::error::{Hint, ReadError};
use crate::map::Grid;

/// Splits into lines with their 1-based numbers, without `\n` / `\r\n`.
/// A final `\n` ends the last line; it does not start an empty one.
fn lines(bytes: &[u8]) -> impl Iterator<Item = (u32, &[u8])> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    let parts = if body.is_empty() && bytes.len() <= 1 {
        None
    } else {
        Some(body.split(|b| *b == b'\n'))
    };
    parts.into_iter().flatten().enumerate().map(|(i, l)| {
        let l = l.strip_suffix(b"\r").unwrap_or(l);
        ((i + 1) as u32, l)
    })
}

fn show(bytes: &[u8]) -> String {
    Tok {
        text: bytes,
        line: 0,
        col: 0,
    }
    .show()
}

/// Parses a header line `key N`; returns N.
fn keyed(name: &str, ln: u32, line: &[u8], key: &str) -> Result<Option<(u64, u32)>, ReadError> {
    let mut parts = line
        .split(|b| *b == b' ' || *b == b'\t')
        .filter(|p| !p.is_empty());
    if parts.next() != Some(key.as_bytes()) {
        return Ok(None);
    }
    let col = line
        .windows(key.len())
        .position(|w| w == key.as_bytes())
        .unwrap_or(0)
        + key.len()
        + 2;
    let num = parts.next();
    let v = num
        .and_then(|n| core::str::from_utf8(n).ok())
        .and_then(|n| n.parse::<u64>().ok());
    match (v, parts.next()) {
        (Some(v), None) => Ok(Some((v, col as u32))),
        _ => Err(ReadError::at(
            name,
            ln,
            col as u32,
            format!(
                "expected '{key} <N>' with N a whole number, found {}",
                show(line)
            ),
        )),
    }
}

/// Parses a Moving AI map. `cs` is the world size of one cell.
pub fn parse(name: &str, bytes: &[u8], cs: f64) -> Result<Grid, ReadError> {
    let mut it = lines(bytes).peekable();
    let eof_at = |what: &str| {
        // The position just past the last byte.
        let line = bytes.iter().filter(|b| **b == b'\n').count() as u32 + 1;
        let col = bytes.iter().rev().take_while(|b| **b != b'\n').count() as u32 + 1;
        ReadError::at(
            name,
            line,
            col,
            format!("expected {what}, found end of file"),
        )
    };
    // type octile
    let (ln, l) = it.next().ok_or_else(|| eof_at("'type octile'"))?;
    let words: Vec<&[u8]> = l
        .split(|b| *b == b' ' || *b == b'\t')
        .filter(|p| !p.is_empty())
        .collect();
    if words.len() != 2 || words[0] != b"type" || words[1] != b"octile" {
        return Err(ReadError::at(
            name,
            ln,
            1,
            format!("expected 'type octile', found {}", show(l)),
        ));
    }
    let (mut h, mut w) = (None, None);
    for _ in 0..2 {
        let (ln, l) = it
            .next()
            .ok_or_else(|| eof_at("'height <N>' / 'width <N>'"))?;
        if h.is_none()
            && let Some(v) = keyed(name, ln, l, "height")?
        {
            h = Some((v.0, ln, v.1));
            continue;
        }
        if w.is_none()
            && let Some(v) = keyed(name, ln, l, "width")?
        {
            w = Some((v.0, ln, v.1));
            continue;
        }
        let want = if h.is_none() { "height" } else { "width" };
        return Err(ReadError::at(
            name,
            ln,
            1,
            format!("expected '{want} <N>', found {}", show(l)),
        ));
    }
    let (h, hl, hc) = h.ok_or_else(|| eof_at("'height <N>'"))?;
    let (w, wl, wc) = w.ok_or_else(|| eof_at("'width <N>'"))?;
    let (pl, pc) = if wl > hl { (wl, wc) } else { (hl, hc) };
    super::check_size(name, "header", w, h, Hint::None, Some((pl, pc)))?;
    let (ln, l) = it.next().ok_or_else(|| eof_at("'map'"))?;
    if l.trim_ascii() != b"map" {
        return Err(ReadError::at(
            name,
            ln,
            1,
            format!("expected 'map', found {}", show(l)),
        ));
    }
    let mut grid = Grid::new_free(w as u32, h as u32, cs, [0.0, 0.0]);
    for r in 0..h as u32 {
        let (ln, l) = it
            .next()
            .ok_or_else(|| eof_at(&format!("row {} of {h} ({w} characters)", r + 1)))?;
        // Classify before checking the length so a stray byte is reported where it is.
        for (c, &b) in l.iter().enumerate().take(w as usize) {
            let blocked = match b {
                b'.' | b'G' | b'S' => false,
                b'@' | b'O' | b'T' | b'W' => true,
                _ => {
                    let found = if b.is_ascii_graphic() || b == b' ' {
                        format!("'{}'", b as char)
                    } else {
                        format!("byte 0x{b:02x}")
                    };
                    return Err(ReadError::at(
                        name,
                        ln,
                        c as u32 + 1,
                        format!("expected a map character (one of . G S @ O T W), found {found}"),
                    ));
                }
            };
            let i = grid.index(c as u32, r);
            grid.blocked[i] = blocked;
        }
        if l.len() != w as usize {
            return Err(ReadError::at(
                name,
                ln,
                (l.len().min(w as usize) + 1) as u32,
                format!(
                    "expected {w} characters in map row {}, found {}",
                    r + 1,
                    l.len()
                ),
            ));
        }
    }
    for (ln, l) in it {
        if !l.trim_ascii().is_empty() {
            return Err(ReadError::at(
                name,
                ln,
                1,
                format!("expected end of file after {h} map rows, found more text"),
            ));
        }
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_small_map_with_every_character() {
        let g = parse(
            "t.map",
            b"type octile\nheight 2\nwidth 4\nmap\n.GS@\r\nOTW.\n",
            1.0,
        )
        .unwrap();
        assert_eq!((g.width, g.height), (4, 2));
        assert_eq!(
            g.blocked,
            vec![false, false, false, true, true, true, true, false]
        );
    }

    #[test]
    fn width_before_height_is_accepted() {
        let g = parse("t.map", b"type octile\nwidth 3\nheight 1\nmap\n.@.\n", 2.0).unwrap();
        assert_eq!((g.width, g.height, g.cell_size), (3, 1, 2.0));
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse("a.map", b"type octile\nheight 2\nwidht 3\nmap\n", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.map:3:1: expected 'width <N>', found 'widht 3'"
        );
        let e = parse("a.map", b"type octile\nheight 2\nwidth x\n", 1.0).unwrap_err();
        assert!(
            e.to_string().starts_with("a.map:3:7: expected 'width <N>'"),
            "{e}"
        );
        let e = parse("a.map", b"type octile\nheight 1\nwidth 3\nmap\n.x.\n", 1.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("a.map:5:2: expected a map character"),
            "{e}"
        );
        let e = parse(
            "a.map",
            b"type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
            1.0,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.map:6:3: expected 3 characters in map row 2, found 2"
        );
        let e = parse(
            "a.map",
            b"type octile\nheight 100000\nwidth 100000\nmap\n",
            1.0,
        )
        .unwrap_err();
        assert!(e.to_string().contains("map too large"), "{e}");
    }
}

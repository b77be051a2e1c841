//! Netpbm bitmaps: P1/P4 (PBM), P2/P5 (PGM), P3/P6 (PPM), hand-written.
//!
//! Header: magic, width, height and (except PBM) maxval (1–65535), separated
//! by whitespace, with `#` comments. Binary rasters follow one whitespace
//! byte; samples are 1 byte (maxval < 256) or 2 bytes big-endian. Samples are
//! scaled to 0–255, colour reduced to luma, then thresholded as in
//! [`super::bitmap`]. In PBM, 1 is black. Errors in the header and in ASCII
//! rasters give line and column; errors in binary rasters give the byte
//! offset. Row 0 is the top image row.
use super::ReadOptions;
use super::bitmap::{is_obstacle, luma};
use super::text::Cursor;
use crate::error::{Hint, ReadError};
use crate::map::Grid;

/// Parses a Netpbm file.
pub fn parse(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<Grid, ReadError> {
    let mut cur = Cursor::new(name, bytes);
    cur.comment = Some(b'#');
    let magic = cur.expect("a Netpbm magic number (P1..P6)")?;
    let kind = match magic.text {
        b"P1" => 1,
        b"P2" => 2,
        b"P3" => 3,
        b"P4" => 4,
        b"P5" => 5,
        b"P6" => 6,
        _ => {
            return Err(cur.err_at(
                &magic,
                format!(
                    "expected a Netpbm magic number (P1..P6), found {}",
                    magic.show()
                ),
            ));
        }
    };
    let wtok_line = cur.line;
    let w = cur.uint("the image width", u32::MAX as u64)?;
    let h = cur.uint("the image height", u32::MAX as u64)?;
    let maxval = if kind == 1 || kind == 4 {
        1
    } else {
        cur.uint("the maximum sample value (1..65535)", 65535)?
    };
    if maxval == 0 {
        return Err(cur.err_here("expected a maximum sample value of 1..65535, found 0"));
    }
    super::check_size(name, "header", w, h, Hint::None, Some((wtok_line, 1)))?;
    let channels = if kind == 3 || kind == 6 { 3 } else { 1 };
    let n = (w * h) as usize;
    let mut grid = Grid::new_free(w as u32, h as u32, opts.cell_size(), [0.0, 0.0]);
    let scale = |v: u64| -> u8 { ((v.min(maxval) * 255 + maxval / 2) / maxval) as u8 };
    let mut px = [0u8; 3];
    if kind <= 3 {
        for i in 0..n {
            for p in px.iter_mut().take(channels) {
                let what = || {
                    format!(
                        "a sample for pixel {} of row {}",
                        i % w as usize,
                        i / w as usize
                    )
                };
                let v = if kind == 1 {
                    // PBM ASCII digits may be packed without spaces.
                    cur.skip_ws();
                    match cur.bytes.get(cur.pos) {
                        Some(b'0') => 0,
                        Some(b'1') => 1,
                        Some(_) => return Err(cur.err_here("expected a PBM pixel '0' or '1'")),
                        None => {
                            return Err(
                                cur.err_here(format!("expected {}, found end of file", what()))
                            );
                        }
                    }
                } else {
                    let t = match cur.next() {
                        Some(t) => t,
                        None => {
                            return Err(
                                cur.err_here(format!("expected {}, found end of file", what()))
                            );
                        }
                    };
                    match core::str::from_utf8(t.text)
                        .ok()
                        .and_then(|s| s.parse::<u64>().ok())
                    {
                        Some(v) if v <= maxval => v,
                        _ => {
                            return Err(cur.err_at(
                                &t,
                                format!("expected a sample 0..{maxval}, found {}", t.show()),
                            ));
                        }
                    }
                };
                if kind == 1 {
                    cur.pos += 1;
                    cur.col += 1;
                }
                *p = if kind == 1 {
                    if v == 1 { 0 } else { 255 }
                } else {
                    scale(v)
                };
            }
            let g = if channels == 3 {
                luma(px[0], px[1], px[2])
            } else {
                px[0]
            };
            grid.blocked[i] = is_obstacle(g, opts);
        }
        return Ok(grid);
    }
    // Binary: exactly one whitespace byte after the header.
    match cur.bytes.get(cur.pos) {
        Some(b) if b.is_ascii_whitespace() => cur.pos += 1,
        _ => return Err(cur.err_here("expected one whitespace byte before the binary raster")),
    }
    let data = &bytes[cur.pos..];
    let bps = if maxval < 256 { 1 } else { 2 };
    let need: u64 = if kind == 4 {
        w.div_ceil(8) * h
    } else {
        w * h * channels as u64 * bps as u64
    };
    if (data.len() as u64) < need {
        return Err(ReadError::inn(
            name,
            format!("byte {}", cur.pos + data.len()),
            format!(
                "expected {need} bytes of raster data, found {} (file truncated)",
                data.len()
            ),
        ));
    }
    let row_bytes = w.div_ceil(8) as usize;
    for i in 0..n {
        let (c, r) = (i % w as usize, i / w as usize);
        if kind == 4 {
            let byte = data[r * row_bytes + c / 8];
            let black = (byte >> (7 - (c % 8))) & 1 == 1;
            grid.blocked[i] = is_obstacle(if black { 0 } else { 255 }, opts);
            continue;
        }
        for (k, p) in px.iter_mut().enumerate().take(channels) {
            let o = (i * channels + k) * bps;
            let v = if bps == 1 {
                data[o] as u64
            } else {
                (data[o] as u64) << 8 | data[o + 1] as u64
            };
            *p = scale(v);
        }
        let g = if channels == 3 {
            luma(px[0], px[1], px[2])
        } else {
            px[0]
        };
        grid.blocked[i] = is_obstacle(g, opts);
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blocked(bytes: &[u8]) -> Vec<bool> {
        parse("t", bytes, &ReadOptions::default()).unwrap().blocked
    }

    #[test]
    fn every_kind_gives_the_same_grid() {
        let want = vec![true, false, false, true];
        assert_eq!(blocked(b"P1\n2 2\n1 0\n01\n"), want);
        assert_eq!(blocked(b"P2\n# c\n2 2 255\n0 255\n200 3\n"), want);
        assert_eq!(
            blocked(b"P3 2 2 15\n0 0 0 15 15 15\n15 15 15 0 0 0\n"),
            want
        );
        assert_eq!(blocked(b"P4\n2 2\n\x80\x40"), want);
        assert_eq!(blocked(b"P5 2 2 255\n\x00\xff\xff\x00"), want);
        assert_eq!(
            blocked(b"P6 2 2 255\n\x00\x00\x00\xff\xff\xff\xff\xff\xff\x00\x00\x00"),
            want
        );
        assert_eq!(
            blocked(b"P5 2 2 65535\n\x00\x00\xff\xff\xff\xff\x00\x10"),
            want
        );
    }

    #[test]
    fn header_errors_have_positions() {
        let e = parse("m.pgm", b"P2\n2 x 255\n", &ReadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.pgm:2:3: expected the image height, found 'x'"
        );
        let e = parse("m.pgm", b"P5 2 2 255\n\x00", &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("truncated"), "{e}");
        let e = parse("m.pgm", b"P7\n", &ReadOptions::default()).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("m.pgm:1:1: expected a Netpbm magic"),
            "{e}"
        );
    }
}

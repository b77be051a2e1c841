//! Bitmaps: PNG decoding and the grey-level threshold shared with [`super::pnm`].
//!
//! Each pixel becomes one cell of `cell_size` world units; row 0 is the top
//! image row. Colour is reduced to luma `(299 R + 587 G + 114 B) / 1000`
//! (8-bit); an alpha channel is composited over white (a transparent pixel is
//! free space when obstacles are dark). A pixel is blocked iff
//! `luma < threshold` ([`ReadOptions::obstacle_dark`] = true, the default) or
//! `luma >= threshold` (false). The image size is checked against
//! [`super::MAX_CELLS`] from the header, before any pixel is decoded.
use super::ReadOptions;
use crate::error::{Hint, ReadError};
use crate::map::Grid;

/// Is a pixel of grey level `luma` (0–255) an obstacle?
pub fn is_obstacle(luma: u8, opts: &ReadOptions) -> bool {
    if opts.obstacle_dark {
        luma < opts.threshold
    } else {
        luma >= opts.threshold
    }
}

/// 8-bit luma of an RGB pixel.
pub fn luma(r: u8, g: u8, b: u8) -> u8 {
    ((299 * r as u32 + 587 * g as u32 + 114 * b as u32 + 500) / 1000) as u8
}

/// Composites grey `v` with alpha `a` over white.
fn over_white(v: u8, a: u8) -> u8 {
    ((v as u32 * a as u32 + 255 * (255 - a as u32) + 127) / 255) as u8
}

/// Decodes a PNG into a grid.
pub fn parse_png(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<Grid, ReadError> {
    let bad = |msg: String| ReadError::inn(name, "PNG", msg);
    let mut dec = png::Decoder::new_with_limits(
        std::io::Cursor::new(bytes),
        png::Limits {
            bytes: 4 * super::MAX_CELLS as usize + (1 << 20),
        },
    );
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    // The header is checked before the limits apply to the image data.
    let mut reader = dec
        .read_info()
        .map_err(|e| bad(format!("expected a valid PNG file: {e}")))?;
    let (w, h) = {
        let info = reader.info();
        (info.width as u64, info.height as u64)
    };
    super::check_size(name, "PNG header", w, h, Hint::None, None)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| bad("image too large to decode".into()))?;
    let mut buf = vec![0u8; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| bad(format!("expected valid PNG image data: {e}")))?;
    let (color, depth) = reader.output_color_type();
    if depth != png::BitDepth::Eight {
        return Err(bad(format!(
            "unexpected bit depth {depth:?} after expansion"
        )));
    }
    let ch = color.samples();
    let line = frame.line_size;
    let mut grid = Grid::new_free(w as u32, h as u32, opts.cell_size(), [0.0, 0.0]);
    for r in 0..h as usize {
        let row = buf
            .get(r * line..r * line + w as usize * ch)
            .ok_or_else(|| bad("truncated image data".into()))?;
        for c in 0..w as usize {
            let p = &row[c * ch..(c + 1) * ch];
            let v = match color {
                png::ColorType::Grayscale => p[0],
                png::ColorType::GrayscaleAlpha => over_white(p[0], p[1]),
                png::ColorType::Rgb => luma(p[0], p[1], p[2]),
                png::ColorType::Rgba => over_white(luma(p[0], p[1], p[2]), p[3]),
                png::ColorType::Indexed => return Err(bad("palette was not expanded".into())),
            };
            grid.blocked[r * w as usize + c] = is_obstacle(v, opts);
        }
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encode(w: u32, h: u32, color: png::ColorType, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut e = png::Encoder::new(&mut out, w, h);
        e.set_color(color);
        e.set_depth(png::BitDepth::Eight);
        e.write_header().unwrap().write_image_data(data).unwrap();
        out
    }

    #[test]
    fn gray_and_rgba_threshold_both_ways() {
        let bytes = encode(3, 1, png::ColorType::Grayscale, &[0, 127, 128]);
        let o = ReadOptions::default();
        assert_eq!(
            parse_png("a.png", &bytes, &o).unwrap().blocked,
            vec![true, true, false]
        );
        let o2 = ReadOptions {
            obstacle_dark: false,
            ..o.clone()
        };
        assert_eq!(
            parse_png("a.png", &bytes, &o2).unwrap().blocked,
            vec![false, false, true]
        );
        // Black opaque, black transparent, white opaque.
        let bytes = encode(
            3,
            1,
            png::ColorType::Rgba,
            &[0, 0, 0, 255, 0, 0, 0, 0, 255, 255, 255, 255],
        );
        assert_eq!(
            parse_png("a.png", &bytes, &o).unwrap().blocked,
            vec![true, false, false]
        );
    }

    #[test]
    fn palette_one_bit_and_sixteen_bit_pngs_expand() {
        let o = ReadOptions::default();
        // Palette: index 0 = black, 1 = white.
        let mut out = Vec::new();
        {
            let mut e = png::Encoder::new(&mut out, 3, 1);
            e.set_color(png::ColorType::Indexed);
            e.set_depth(png::BitDepth::Eight);
            e.set_palette(vec![0, 0, 0, 255, 255, 255]);
            e.write_header()
                .unwrap()
                .write_image_data(&[0, 1, 0])
                .unwrap();
        }
        assert_eq!(
            parse_png("p.png", &out, &o).unwrap().blocked,
            vec![true, false, true]
        );
        // 1-bit grey: bits 1 0 1 1 (1 = white).
        let mut out = Vec::new();
        {
            let mut e = png::Encoder::new(&mut out, 4, 1);
            e.set_color(png::ColorType::Grayscale);
            e.set_depth(png::BitDepth::One);
            e.write_header()
                .unwrap()
                .write_image_data(&[0b1011_0000])
                .unwrap();
        }
        assert_eq!(
            parse_png("b.png", &out, &o).unwrap().blocked,
            vec![false, true, false, false]
        );
        // 16-bit grey: 0x0100 (dark) and 0xff00 (light).
        let mut out = Vec::new();
        {
            let mut e = png::Encoder::new(&mut out, 2, 1);
            e.set_color(png::ColorType::Grayscale);
            e.set_depth(png::BitDepth::Sixteen);
            e.write_header()
                .unwrap()
                .write_image_data(&[1, 0, 255, 0])
                .unwrap();
        }
        assert_eq!(
            parse_png("s.png", &out, &o).unwrap().blocked,
            vec![true, false]
        );
    }

    #[test]
    fn garbage_is_an_error() {
        let e = parse_png(
            "x.png",
            b"\x89PNG\r\n\x1a\nrubbish",
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("x.png: PNG: expected"), "{e}");
    }
}

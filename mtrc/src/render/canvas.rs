//! A tiny vector canvas with two backends: SVG text and PNG pixels.
//!
//! Pictures are built as a display list of [`Shape`]s in picture pixels
//! (x right, y down), then written by [`Canvas::to_svg`] or
//! [`Canvas::to_png`]. The PNG backend is a small scanline rasterizer:
//! polygons are filled by the even–odd rule with 4 sub-scanlines per pixel
//! and exact horizontal coverage (so edges are anti-aliased), strokes are
//! one quad per segment plus round joins, and text uses the public-domain
//! 8×8 IBM PC glyphs of `font8x8`, scaled by an integer factor. Output is
//! deterministic: the same display list gives the same bytes.
use core::fmt::Write as _;

/// An sRGB colour with alpha.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgba(pub u8, pub u8, pub u8, pub u8);

impl Rgba {
    /// Opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
        Rgba(r, g, b, 255)
    }
    /// Same colour with alpha `a`.
    pub const fn with_alpha(self, a: u8) -> Rgba {
        Rgba(self.0, self.1, self.2, a)
    }
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
    /// From HSL, `h` in degrees, `s` and `l` in 0..=1.
    pub fn hsl(h: f64, s: f64, l: f64) -> Rgba {
        let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
        let hp = (h.rem_euclid(360.0)) / 60.0;
        let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
        let (r, g, b) = match hp as u32 {
            0 => (c, x, 0.0),
            1 => (x, c, 0.0),
            2 => (0.0, c, x),
            3 => (0.0, x, c),
            4 => (x, 0.0, c),
            _ => (c, 0.0, x),
        };
        let m = l - c / 2.0;
        let u = |v: f64| ((v + m).clamp(0.0, 1.0) * 255.0).round() as u8;
        Rgba::rgb(u(r), u(g), u(b))
    }
}

/// One drawing operation, in picture pixels.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned filled rectangle.
    Rect {
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Rgba,
    },
    /// Polygon with holes (even–odd), optionally filled and/or outlined.
    Path {
        rings: Vec<Vec<[f64; 2]>>,
        fill: Option<Rgba>,
        stroke: Option<(Rgba, f64)>,
    },
    /// Open polyline.
    Line {
        pts: Vec<[f64; 2]>,
        color: Rgba,
        width: f64,
    },
    /// Circle.
    Circle {
        c: [f64; 2],
        r: f64,
        fill: Rgba,
        stroke: Option<(Rgba, f64)>,
    },
    /// Text with its top-left corner at `pos`; glyphs are `8·scale` px square.
    Text {
        pos: [f64; 2],
        scale: u32,
        color: Rgba,
        text: String,
    },
    /// A raster of `cols × rows` colours stretched over a rectangle,
    /// sampled nearest-neighbour (used for the grid cells).
    Image {
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        cols: u32,
        rows: u32,
        pixels: Vec<Rgba>,
    },
}

/// A picture: size, background and a display list.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    /// Width. [Unit: px]
    pub width: u32,
    /// Height. [Unit: px]
    pub height: u32,
    /// Background colour.
    pub background: Rgba,
    /// Shapes, drawn in order.
    pub shapes: Vec<Shape>,
}

/// Width of `text` at `scale`. [Unit: px]
pub fn text_width(text: &str, scale: u32) -> f64 {
    (text.chars().count() as u32 * 8 * scale) as f64
}

impl Canvas {
    /// An empty canvas.
    pub fn new(width: u32, height: u32, background: Rgba) -> Canvas {
        Canvas {
            width,
            height,
            background,
            shapes: Vec::new(),
        }
    }
    /// Adds a shape.
    pub fn push(&mut self, s: Shape) {
        self.shapes.push(s);
    }
    /// Adds text.
    pub fn text(&mut self, x: f64, y: f64, scale: u32, color: Rgba, text: impl Into<String>) {
        self.push(Shape::Text {
            pos: [x, y],
            scale,
            color,
            text: text.into(),
        });
    }

    /// The picture as an SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(
            s,
            r#"<rect width="100%" height="100%" fill="{}"/>"#,
            self.background.hex()
        );
        let op = |c: Rgba| {
            if c.3 == 255 {
                String::new()
            } else {
                format!(r#" fill-opacity="{:.3}""#, c.3 as f64 / 255.0)
            }
        };
        let sop = |c: Rgba| {
            if c.3 == 255 {
                String::new()
            } else {
                format!(r#" stroke-opacity="{:.3}""#, c.3 as f64 / 255.0)
            }
        };
        for sh in &self.shapes {
            match sh {
                Shape::Rect { x, y, w, h, fill } => {
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}"{}/>"#,
                        fill.hex(),
                        op(*fill)
                    );
                }
                Shape::Path {
                    rings,
                    fill,
                    stroke,
                } => {
                    let mut d = String::new();
                    for r in rings {
                        for (i, p) in r.iter().enumerate() {
                            let _ = write!(
                                d,
                                "{}{:.2} {:.2} ",
                                if i == 0 { "M" } else { "L" },
                                p[0],
                                p[1]
                            );
                        }
                        d.push_str("Z ");
                    }
                    let f = match fill {
                        Some(c) => format!(r#"fill="{}"{}"#, c.hex(), op(*c)),
                        None => "fill=\"none\"".into(),
                    };
                    let st = match stroke {
                        Some((c, w)) => format!(
                            r#" stroke="{}" stroke-width="{w:.2}" stroke-linejoin="round"{}"#,
                            c.hex(),
                            sop(*c)
                        ),
                        None => String::new(),
                    };
                    let _ = writeln!(
                        s,
                        r#"<path d="{}" fill-rule="evenodd" {f}{st}/>"#,
                        d.trim_end()
                    );
                }
                Shape::Line { pts, color, width } => {
                    let mut p = String::new();
                    for q in pts {
                        let _ = write!(p, "{:.2},{:.2} ", q[0], q[1]);
                    }
                    let _ = writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linecap="round" stroke-linejoin="round"{}/>"#,
                        p.trim_end(),
                        color.hex(),
                        sop(*color)
                    );
                }
                Shape::Circle { c, r, fill, stroke } => {
                    let st = match stroke {
                        Some((sc, w)) => format!(r#" stroke="{}" stroke-width="{w:.2}""#, sc.hex()),
                        None => String::new(),
                    };
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="{r:.2}" fill="{}"{}{st}/>"#,
                        c[0],
                        c[1],
                        fill.hex(),
                        op(*fill)
                    );
                }
                Shape::Text {
                    pos,
                    scale,
                    color,
                    text,
                } => {
                    let size = 8.0 * *scale as f64;
                    let esc = text
                        .replace('&', "&amp;")
                        .replace('<', "&lt;")
                        .replace('>', "&gt;");
                    let _ = writeln!(
                        s,
                        r#"<text x="{:.2}" y="{:.2}" font-family="monospace" font-size="{:.1}" textLength="{:.1}" lengthAdjust="spacingAndGlyphs" fill="{}">{esc}</text>"#,
                        pos[0],
                        pos[1] + size * 0.85,
                        size * 1.2,
                        text_width(text, *scale),
                        color.hex()
                    );
                }
                Shape::Image {
                    x,
                    y,
                    w,
                    h,
                    cols,
                    rows,
                    pixels,
                } => {
                    // Upsample by the whole number of picture pixels per
                    // image pixel, so renderers that smooth scaled images
                    // (and ignore `image-rendering`) still draw crisp cells.
                    let k = if *cols == 0 {
                        1
                    } else {
                        ((w / *cols as f64).floor() as u32).clamp(1, 32)
                    };
                    let k = if (*cols as u64 * k as u64).max(*rows as u64 * k as u64) > 4096 {
                        1
                    } else {
                        k
                    };
                    let (uc, ur) = (cols * k, rows * k);
                    let mut rgba = Vec::with_capacity(uc as usize * ur as usize * 4);
                    for y in 0..ur {
                        for x in 0..uc {
                            let c = pixels
                                .get(((y / k) * cols + x / k) as usize)
                                .copied()
                                .unwrap_or(Rgba(0, 0, 0, 0));
                            rgba.extend_from_slice(&[c.0, c.1, c.2, c.3]);
                        }
                    }
                    let png = encode_png(uc, ur, &rgba);
                    let _ = writeln!(
                        s,
                        r#"<image x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" preserveAspectRatio="none" style="image-rendering:pixelated;image-rendering:crisp-edges" xlink:href="data:image/png;base64,{b}"/>"#,
                        b = base64(&png)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The picture as PNG bytes (8-bit RGBA).
    pub fn to_png(&self) -> Vec<u8> {
        let mut px = Pixmap::new(self.width, self.height, self.background);
        for sh in &self.shapes {
            match sh {
                Shape::Rect { x, y, w, h, fill } => px.fill_rings(
                    &[vec![[*x, *y], [x + w, *y], [x + w, y + h], [*x, y + h]]],
                    *fill,
                ),
                Shape::Path {
                    rings,
                    fill,
                    stroke,
                } => {
                    if let Some(c) = fill {
                        px.fill_rings(rings, *c);
                    }
                    if let Some((c, w)) = stroke {
                        for r in rings {
                            let mut closed = r.clone();
                            if let Some(&f) = r.first() {
                                closed.push(f);
                            }
                            px.stroke(&closed, *c, *w);
                        }
                    }
                }
                Shape::Line { pts, color, width } => px.stroke(pts, *color, *width),
                Shape::Circle { c, r, fill, stroke } => {
                    px.fill_rings(&[circle(*c, *r)], *fill);
                    if let Some((sc, w)) = stroke {
                        let mut ring = circle(*c, *r);
                        ring.push(ring[0]);
                        px.stroke(&ring, *sc, *w);
                    }
                }
                Shape::Text {
                    pos,
                    scale,
                    color,
                    text,
                } => px.text(*pos, *scale, *color, text),
                Shape::Image {
                    x,
                    y,
                    w,
                    h,
                    cols,
                    rows,
                    pixels,
                } => px.image([*x, *y, *w, *h], *cols, *rows, pixels),
            }
        }
        let bytes: Vec<u8> = px
            .data
            .iter()
            .flat_map(|p| [to8(p[0]), to8(p[1]), to8(p[2]), 255])
            .collect();
        encode_png(self.width, self.height, &bytes)
    }
}

fn to8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn circle(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = ((r * 2.0) as usize).clamp(12, 64);
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * core::f64::consts::TAU;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

/// PNG bytes of an RGBA8 image.
pub fn encode_png(w: u32, h: u32, rgba: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, w.max(1), h.max(1));
        e.set_color(png::ColorType::Rgba);
        e.set_depth(png::BitDepth::Eight);
        e.set_compression(png::Compression::Balanced);
        // Encoding into memory only fails on a size mismatch, which the
        // callers rule out; an empty Vec is returned rather than panicking.
        let ok = e
            .write_header()
            .and_then(|mut wr| wr.write_image_data(rgba));
        if ok.is_err() {
            return Vec::new();
        }
    }
    out
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for ch in bytes.chunks(3) {
        let b = [ch[0], *ch.get(1).unwrap_or(&0), *ch.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        s.push(T[(n >> 18) as usize & 63] as char);
        s.push(T[(n >> 12) as usize & 63] as char);
        s.push(if ch.len() > 1 {
            T[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        s.push(if ch.len() > 2 {
            T[n as usize & 63] as char
        } else {
            '='
        });
    }
    s
}

/// Linear-RGB-free float pixel buffer (sRGB values blended directly).
struct Pixmap {
    w: u32,
    h: u32,
    data: Vec<[f32; 3]>,
}

const SUB: usize = 4;

impl Pixmap {
    fn new(w: u32, h: u32, bg: Rgba) -> Pixmap {
        let c = [
            bg.0 as f32 / 255.0,
            bg.1 as f32 / 255.0,
            bg.2 as f32 / 255.0,
        ];
        Pixmap {
            w,
            h,
            data: vec![c; w as usize * h as usize],
        }
    }

    fn blend(&mut self, x: usize, y: usize, c: Rgba, cover: f32) {
        let a = (c.3 as f32 / 255.0) * cover.clamp(0.0, 1.0);
        if a <= 0.0 {
            return;
        }
        let p = &mut self.data[y * self.w as usize + x];
        let src = [c.0 as f32 / 255.0, c.1 as f32 / 255.0, c.2 as f32 / 255.0];
        for k in 0..3 {
            p[k] = src[k] * a + p[k] * (1.0 - a);
        }
    }

    /// Even–odd fill with anti-aliased coverage.
    fn fill_rings(&mut self, rings: &[Vec<[f64; 2]>], c: Rgba) {
        let mut edges: Vec<[f64; 4]> = Vec::new();
        let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in rings {
            for i in 0..r.len() {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                if !(a[0].is_finite() && a[1].is_finite() && b[0].is_finite() && b[1].is_finite()) {
                    return;
                }
                xlo = xlo.min(a[0]);
                xhi = xhi.max(a[0]);
                if a[1] == b[1] {
                    continue;
                }
                let (p, q) = if a[1] < b[1] { (a, b) } else { (b, a) };
                edges.push([p[0], p[1], q[0], q[1]]);
                ylo = ylo.min(p[1]);
                yhi = yhi.max(q[1]);
            }
        }
        if edges.is_empty() {
            return;
        }
        edges.sort_by(|a, b| a[1].total_cmp(&b[1]));
        let y0 = ylo.floor().max(0.0) as usize;
        let y1 = (yhi.ceil().min(self.h as f64)).max(0.0) as usize;
        let x0 = xlo.floor().max(0.0) as usize;
        let x1 = (xhi.ceil().min(self.w as f64)).max(0.0) as usize;
        if x0 >= x1 {
            return;
        }
        let mut cover = vec![0f32; x1 - x0 + 1];
        let mut next = 0usize;
        let mut active: Vec<usize> = Vec::new();
        let mut xs: Vec<f64> = Vec::new();
        for y in y0..y1 {
            cover.iter_mut().for_each(|v| *v = 0.0);
            for k in 0..SUB {
                let sy = y as f64 + (k as f64 + 0.5) / SUB as f64;
                while next < edges.len() && edges[next][1] <= sy {
                    active.push(next);
                    next += 1;
                }
                active.retain(|&i| edges[i][3] > sy);
                xs.clear();
                for &i in &active {
                    let e = edges[i];
                    if e[1] <= sy && sy < e[3] {
                        xs.push(e[0] + (sy - e[1]) * (e[2] - e[0]) / (e[3] - e[1]));
                    }
                }
                xs.sort_by(f64::total_cmp);
                for pair in xs.chunks_exact(2) {
                    let a = pair[0].max(x0 as f64);
                    let b = pair[1].min(x1 as f64);
                    if b <= a {
                        continue;
                    }
                    let (pa, pb) = (a.floor() as usize, (b.ceil() as usize).min(x1));
                    for px in pa..pb {
                        let l = a.max(px as f64);
                        let r = b.min(px as f64 + 1.0);
                        if r > l {
                            cover[px - x0] += ((r - l) / SUB as f64) as f32;
                        }
                    }
                }
            }
            for (i, &v) in cover.iter().enumerate() {
                if v > 0.0 && x0 + i < self.w as usize {
                    self.blend(x0 + i, y, c, v);
                }
            }
        }
    }

    fn stroke(&mut self, pts: &[[f64; 2]], c: Rgba, width: f64) {
        let hw = width / 2.0;
        for s in pts.windows(2) {
            let (a, b) = (s[0], s[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt();
            if len == 0.0 || !len.is_finite() {
                continue;
            }
            let (nx, ny) = (-dy / len * hw, dx / len * hw);
            self.fill_rings(
                &[vec![
                    [a[0] + nx, a[1] + ny],
                    [b[0] + nx, b[1] + ny],
                    [b[0] - nx, b[1] - ny],
                    [a[0] - nx, a[1] - ny],
                ]],
                c,
            );
        }
        if width >= 2.5 {
            for p in pts.iter().skip(1).take(pts.len().saturating_sub(2)) {
                self.fill_rings(&[circle(*p, hw)], c);
            }
        }
    }

    fn text(&mut self, pos: [f64; 2], scale: u32, c: Rgba, text: &str) {
        let s = scale.max(1) as i64;
        let (x0, y0) = (pos[0].round() as i64, pos[1].round() as i64);
        for (i, ch) in text.chars().enumerate() {
            let code = ch as usize;
            let glyph = if code < 128 {
                font8x8::legacy::BASIC_LEGACY[code]
            } else {
                font8x8::legacy::BASIC_LEGACY[b'?' as usize]
            };
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 0 {
                        continue;
                    }
                    for dy in 0..s {
                        for dx in 0..s {
                            let x = x0 + (i as i64 * 8 + col) * s + dx;
                            let y = y0 + row as i64 * s + dy;
                            if x >= 0 && y >= 0 && x < self.w as i64 && y < self.h as i64 {
                                self.blend(x as usize, y as usize, c, 1.0);
                            }
                        }
                    }
                }
            }
        }
    }

    fn image(&mut self, r: [f64; 4], cols: u32, rows: u32, pixels: &[Rgba]) {
        if cols == 0
            || rows == 0
            || pixels.len() != cols as usize * rows as usize
            || r[2] <= 0.0
            || r[3] <= 0.0
        {
            return;
        }
        let px0 = r[0].floor().max(0.0) as usize;
        let py0 = r[1].floor().max(0.0) as usize;
        let px1 = ((r[0] + r[2]).ceil().min(self.w as f64)).max(0.0) as usize;
        let py1 = ((r[1] + r[3]).ceil().min(self.h as f64)).max(0.0) as usize;
        for y in py0..py1 {
            let fy = (y as f64 + 0.5 - r[1]) / r[3] * rows as f64;
            if fy < 0.0 || fy >= rows as f64 {
                continue;
            }
            for x in px0..px1 {
                let fx = (x as f64 + 0.5 - r[0]) / r[2] * cols as f64;
                if fx < 0.0 || fx >= cols as f64 {
                    continue;
                }
                let c = pixels[fy as usize * cols as usize + fx as usize];
                self.blend(x, y, c, 1.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
        let d = png::Decoder::new(std::io::Cursor::new(png));
        let mut r = d.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        (info.width, info.height, buf)
    }

    #[test]
    fn filled_square_has_exact_area_and_hole() {
        let mut c = Canvas::new(20, 20, Rgba::rgb(255, 255, 255));
        let outer = vec![[2.0, 2.0], [12.0, 2.0], [12.0, 12.0], [2.0, 12.0]];
        let hole = vec![[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]];
        c.push(Shape::Path {
            rings: vec![outer, hole],
            fill: Some(Rgba::rgb(0, 0, 0)),
            stroke: None,
        });
        let (w, h, px) = decode(&c.to_png());
        assert_eq!((w, h), (20, 20));
        let black = px.chunks(4).filter(|p| p[0] == 0).count();
        assert_eq!(black, 100 - 4);
        assert_eq!(px[(5 * 20 + 5) * 4], 255, "hole stays white");
    }

    #[test]
    fn half_covered_pixel_is_grey_and_text_draws() {
        let mut c = Canvas::new(4, 1, Rgba::rgb(255, 255, 255));
        c.push(Shape::Rect {
            x: 0.0,
            y: 0.0,
            w: 1.5,
            h: 1.0,
            fill: Rgba::rgb(0, 0, 0),
        });
        let (_, _, px) = decode(&c.to_png());
        assert_eq!(px[0], 0);
        assert!((126..=129).contains(&px[4]), "{}", px[4]);
        let mut t = Canvas::new(16, 8, Rgba::rgb(255, 255, 255));
        t.text(0.0, 0.0, 1, Rgba::rgb(0, 0, 0), "H");
        let (_, _, px) = decode(&t.to_png());
        assert!(px.chunks(4).filter(|p| p[0] == 0).count() > 10);
        assert!(t.to_svg().contains(">H</text>"));
    }

    #[test]
    fn base64_matches_rfc4648_vectors() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}

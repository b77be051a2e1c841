//! Pictures of one run: an animated SVG (SMIL, loops in any browser) and a
//! PNG strip of frames (for quick looks and for documents).
//!
//! In: the [`Env`], the camera's [`View`] and the recorded [`Frame`]s. Out:
//! SVG text or PNG bytes. Each frame shows the obstacles (dark), the targets
//! (filled blue when the camera sees them, hollow grey when not), the ghost
//! targets (orange rings), the camera (red) with its view cone, the path it
//! follows (a supporting path for MTR cameras, a roadmap path for VAR), and
//! the flock's goal (a faint green cross the camera does not know).
//! World `y` grows downward in the picture (row 0 at the top), as in `mtrc render`.
use crate::env::{Env, View};
use crate::geom::V2;
use crate::run::Frame;
use core::fmt::Write as _;

fn obstacle_runs(env: &dyn Env) -> Vec<(u32, u32, u32)> {
    let mut out = Vec::new();
    for r in 0..env.height() {
        let mut c = 0;
        while c < env.width() {
            if env.is_free(r * env.width() + c) {
                c += 1;
                continue;
            }
            let s = c;
            while c < env.width() && !env.is_free(r * env.width() + c) {
                c += 1;
            }
            out.push((r, s, c));
        }
    }
    out
}

fn cone_path(p: V2, heading: f32, v: &View) -> String {
    let a0 = heading - v.angle / 2.0;
    let a1 = heading + v.angle / 2.0;
    let pt = |r: f32, a: f32| (p[0] + r * a.cos(), p[1] + r * a.sin());
    let large = if v.angle > core::f32::consts::PI {
        1
    } else {
        0
    };
    let (x0, y0) = pt(v.r_near, a0);
    let (x1, y1) = pt(v.r_far, a0);
    let (x2, y2) = pt(v.r_far, a1);
    let (x3, y3) = pt(v.r_near, a1);
    format!(
        "M{x0:.2},{y0:.2} L{x1:.2},{y1:.2} A{rf:.2},{rf:.2} 0 {large} 1 {x2:.2},{y2:.2} L{x3:.2},{y3:.2} A{rn:.2},{rn:.2} 0 {large} 0 {x0:.2},{y0:.2} Z",
        rf = v.r_far,
        rn = v.r_near.max(0.001)
    )
}

/// An animated SVG of the frames, `seconds_per_frame` each, looping.
pub fn svg(
    env: &dyn Env,
    view: &View,
    frames: &[Frame],
    title: &str,
    seconds_per_frame: f32,
) -> String {
    let cs = env.cell_size();
    let o = env.origin();
    let (w, h) = (env.width() as f32 * cs, env.height() as f32 * cs);
    let scale = (900.0 / w.max(h)).clamp(1.0, 40.0);
    let (pw, ph) = (w * scale, h * scale + 28.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{pw:.0}" height="{ph:.0}" viewBox="0 0 {pw:.0} {ph:.0}" font-family="sans-serif" font-size="14">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fafafa"/>"##);
    let _ = writeln!(
        s,
        r#"<text x="6" y="19">{}</text>"#,
        title.replace('&', "&amp;").replace('<', "&lt;")
    );
    let _ = writeln!(
        s,
        r#"<g transform="translate(0,28) scale({scale}) translate({},{})">"#,
        -o[0], -o[1]
    );
    let _ = writeln!(
        s,
        r##"<rect x="{}" y="{}" width="{w}" height="{h}" fill="white" stroke="#888" stroke-width="{}"/>"##,
        o[0],
        o[1],
        1.0 / scale
    );
    let n = frames.len().max(1);
    let total = n as f32 * seconds_per_frame;
    let tr = 0.35 * cs;
    // View cones first, then the obstacles over them, then the rest.
    for (i, f) in frames.iter().enumerate() {
        let a = i as f32 / n as f32;
        let b = (i + 1) as f32 / n as f32;
        // Frame 0 is visible by default, so a static viewer shows it.
        if i == 0 {
            let _ = write!(
                s,
                r#"<g visibility="visible"><animate attributeName="visibility" values="visible;hidden" keyTimes="0;{b:.5}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            );
        } else {
            let _ = write!(
                s,
                r#"<g visibility="hidden"><animate attributeName="visibility" values="hidden;visible;hidden" keyTimes="0;{a:.5};{b:.5}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            );
        }
        let _ = write!(
            s,
            r##"<path d="{}" fill="#e74c3c" fill-opacity="0.13" stroke="#e74c3c" stroke-width="{:.3}"/>"##,
            cone_path(f.pose.pos, f.pose.heading, view),
            0.08 * cs
        );
        s.push_str("</g>\n");
    }
    let _ = write!(s, r##"<g fill="#333" shape-rendering="crispEdges">"##);
    for (r, c0, c1) in obstacle_runs(env) {
        let _ = write!(
            s,
            r#"<rect x="{}" y="{}" width="{}" height="{}"/>"#,
            o[0] + c0 as f32 * cs,
            o[1] + r as f32 * cs,
            (c1 - c0) as f32 * cs,
            cs
        );
    }
    s.push_str("</g>\n");
    for (i, f) in frames.iter().enumerate() {
        let a = i as f32 / n as f32;
        let b = (i + 1) as f32 / n as f32;
        // Frame 0 is visible by default, so a static viewer shows it.
        if i == 0 {
            let _ = write!(
                s,
                r#"<g visibility="visible"><animate attributeName="visibility" values="visible;hidden" keyTimes="0;{b:.5}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            );
        } else {
            let _ = write!(
                s,
                r#"<g visibility="hidden"><animate attributeName="visibility" values="hidden;visible;hidden" keyTimes="0;{a:.5};{b:.5}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/>"#
            );
        }
        if f.path.len() >= 2 {
            let pts: Vec<String> = f
                .path
                .iter()
                .map(|p| format!("{:.2},{:.2}", p[0], p[1]))
                .collect();
            let _ = write!(
                s,
                r##"<polyline points="{}" fill="none" stroke="#1f5fbf" stroke-width="{:.3}" stroke-opacity="0.8"/>"##,
                pts.join(" "),
                0.25 * cs
            );
        }
        let g = f.goal;
        let _ = write!(
            s,
            r##"<path d="M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}" stroke="#27ae60" stroke-width="{:.3}" stroke-opacity="0.6"/>"##,
            g[0] - cs,
            g[1] - cs,
            g[0] + cs,
            g[1] + cs,
            g[0] - cs,
            g[1] + cs,
            g[0] + cs,
            g[1] - cs,
            0.2 * cs
        );
        for gp in &f.ghosts {
            let _ = write!(
                s,
                r##"<circle cx="{:.2}" cy="{:.2}" r="{tr:.3}" fill="none" stroke="#e67e22" stroke-width="{:.3}"/>"##,
                gp[0],
                gp[1],
                0.12 * cs
            );
        }
        for (p, v) in f.targets.iter().zip(&f.visible) {
            if *v {
                let _ = write!(
                    s,
                    r##"<circle cx="{:.2}" cy="{:.2}" r="{tr:.3}" fill="#1f77b4"/>"##,
                    p[0], p[1]
                );
            } else {
                let _ = write!(
                    s,
                    r##"<circle cx="{:.2}" cy="{:.2}" r="{tr:.3}" fill="none" stroke="#999" stroke-width="{:.3}"/>"##,
                    p[0],
                    p[1],
                    0.1 * cs
                );
            }
        }
        let _ = write!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.3}" fill="#c0392b"/>"##,
            f.pose.pos[0],
            f.pose.pos[1],
            0.55 * cs
        );
        let seen = f.visible.iter().filter(|v| **v).count();
        let _ = write!(
            s,
            r#"<text x="{:.2}" y="{:.2}" font-size="{:.2}" fill="black">step {} · sees {}/{} · ghosts {}</text>"#,
            o[0] + 0.5 * cs,
            o[1] + h - 0.6 * cs,
            14.0 / scale,
            f.step,
            seen,
            f.targets.len(),
            f.ghosts.len()
        );
        s.push_str("</g>\n");
    }
    s.push_str("</g>\n</svg>\n");
    s
}

/// A simple RGB canvas.
struct Canvas {
    w: u32,
    h: u32,
    px: Vec<[u8; 3]>,
}

impl Canvas {
    fn blend(&mut self, x: i64, y: i64, c: [u8; 3], a: f32) {
        if x < 0 || y < 0 || x >= self.w as i64 || y >= self.h as i64 {
            return;
        }
        let p = &mut self.px[(y as u32 * self.w + x as u32) as usize];
        for k in 0..3 {
            p[k] = (p[k] as f32 * (1.0 - a) + c[k] as f32 * a).round() as u8;
        }
    }
    fn disc(&mut self, cx: f32, cy: f32, r: f32, c: [u8; 3], ring: bool) {
        let (x0, x1) = ((cx - r - 1.0).floor() as i64, (cx + r + 1.0).ceil() as i64);
        let (y0, y1) = ((cy - r - 1.0).floor() as i64, (cy + r + 1.0).ceil() as i64);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let d = ((x as f32 + 0.5 - cx).powi(2) + (y as f32 + 0.5 - cy).powi(2)).sqrt();
                let inside = if ring { (d - r).abs() <= 0.8 } else { d <= r };
                if inside {
                    self.blend(x, y, c, 1.0);
                }
            }
        }
    }
    fn line(&mut self, a: (f32, f32), b: (f32, f32), width: f32, c: [u8; 3]) {
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let n = (len * 2.0).ceil().max(1.0) as u32;
        for i in 0..=n {
            let t = i as f32 / n as f32;
            self.disc(
                a.0 + t * (b.0 - a.0),
                a.1 + t * (b.1 - a.1),
                width / 2.0,
                c,
                false,
            );
        }
    }
}

/// A PNG strip of `frames` (each `tile` pixels on its longer side), `cols` per row.
pub fn png_strip(
    env: &dyn Env,
    view: &View,
    frames: &[Frame],
    cols: u32,
    tile: u32,
) -> Result<Vec<u8>, png::EncodingError> {
    let cs = env.cell_size();
    let o = env.origin();
    let (ww, wh) = (env.width() as f32 * cs, env.height() as f32 * cs);
    let scale = tile as f32 / ww.max(wh);
    let (tw, th) = ((ww * scale).ceil() as u32, (wh * scale).ceil() as u32);
    let cols = cols.max(1).min(frames.len().max(1) as u32);
    let rows = (frames.len() as u32).div_ceil(cols).max(1);
    let gap = 6u32;
    let (w, h) = (cols * (tw + gap) + gap, rows * (th + gap) + gap);
    let mut cv = Canvas {
        w,
        h,
        px: vec![[200, 200, 200]; (w * h) as usize],
    };
    for (i, f) in frames.iter().enumerate() {
        let (ox, oy) = (
            gap + (i as u32 % cols) * (tw + gap),
            gap + (i as u32 / cols) * (th + gap),
        );
        let to = |p: V2| {
            (
                ox as f32 + (p[0] - o[0]) * scale,
                oy as f32 + (p[1] - o[1]) * scale,
            )
        };
        for y in 0..th {
            for x in 0..tw {
                let wp = [
                    o[0] + (x as f32 + 0.5) / scale,
                    o[1] + (y as f32 + 0.5) / scale,
                ];
                let free = env.free_at(wp);
                let mut c = if free {
                    [255u8, 255, 255]
                } else {
                    [51, 51, 51]
                };
                if free
                    && crate::env::in_cone(
                        &crate::env::Pose {
                            pos: f.pose.pos,
                            heading: f.pose.heading,
                        },
                        view,
                        wp,
                    )
                {
                    c = [251, 222, 219];
                }
                cv.px[((oy + y) * w + ox + x) as usize] = c;
            }
        }
        let pxs = (0.35 * cs * scale).max(1.5);
        for wpair in f.path.windows(2) {
            cv.line(
                to(wpair[0]),
                to(wpair[1]),
                (0.25 * cs * scale).max(1.5),
                [31, 95, 191],
            );
        }
        let g = to(f.goal);
        cv.line(
            (g.0 - 3.0, g.1 - 3.0),
            (g.0 + 3.0, g.1 + 3.0),
            1.5,
            [39, 174, 96],
        );
        cv.line(
            (g.0 - 3.0, g.1 + 3.0),
            (g.0 + 3.0, g.1 - 3.0),
            1.5,
            [39, 174, 96],
        );
        for gp in &f.ghosts {
            let q = to(*gp);
            cv.disc(q.0, q.1, pxs + 0.5, [230, 126, 34], true);
        }
        for (p, v) in f.targets.iter().zip(&f.visible) {
            let q = to(*p);
            if *v {
                cv.disc(q.0, q.1, pxs, [31, 119, 180], false);
            } else {
                cv.disc(q.0, q.1, pxs, [140, 140, 140], true);
            }
        }
        let c = to(f.pose.pos);
        cv.disc(c.0, c.1, (0.6 * cs * scale).max(3.0), [192, 57, 43], false);
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header()?;
        let flat: Vec<u8> = cv.px.iter().flat_map(|p| p.iter().copied()).collect();
        wr.write_image_data(&flat)?;
    }
    Ok(out)
}

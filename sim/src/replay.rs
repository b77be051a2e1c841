//! Pictures of one run: an animated SVG (SMIL, loops in any browser) and a
//! PNG strip of frames (for quick looks and for documents).
//!
//! In: the [`Env`], the camera's [`View`], the recorded [`Frame`]s and the
//! run's timeline (targets in view after every step). Out: SVG text or PNG
//! bytes. Each frame shows the obstacles (dark), the targets (filled blue
//! when the camera sees them, hollow grey when not), the ghost targets
//! (orange rings), the camera (red) with the region it actually sees (its
//! view cone clipped by the obstacles under the same line of sight that
//! judges it, `crate::view_region`; the SVG also outlines the unclipped cone
//! faintly), the path it follows (a supporting path for MTR cameras, a
//! roadmap path for VAR), and the flock's goal (a faint green cross the
//! camera does not know). Below the map, a timeline of the whole run marks
//! in red every step in which the camera saw no target, with a marker at
//! the frame shown; a legend names every mark. World `y` grows downward in
//! the picture (row 0 at the top), as in `mtrc render`.
use crate::env::{Env, Pose, View};
use crate::geom::V2;
use crate::run::Frame;
use crate::view_region::visible_region;
use core::fmt::Write as _;

/// Height of the blind-steps timeline. [Unit: px]
const TIMELINE_PX: f32 = 16.0;
/// Height of the legend row. [Unit: px]
const LEGEND_PX: f32 = 42.0;

/// Runs of consecutive blind steps (no target in view) as `(first, end)`
/// step indices (0-based, end exclusive).
pub fn blind_runs(timeline: &[u32]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < timeline.len() {
        if timeline[i] == 0 {
            let s = i;
            while i < timeline.len() && timeline[i] == 0 {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn region_path(poly: &[V2]) -> String {
    let mut d = String::new();
    for (i, p) in poly.iter().enumerate() {
        let _ = write!(
            d,
            "{}{:.2},{:.2}",
            if i == 0 { "M" } else { "L" },
            p[0],
            p[1]
        );
    }
    d.push('Z');
    d
}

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
/// `timeline[t]` is the number of targets in view after step `t + 1` of the
/// whole run (the frames' steps index into it).
pub fn svg(
    env: &dyn Env,
    view: &View,
    frames: &[Frame],
    timeline: &[u32],
    title: &str,
    seconds_per_frame: f32,
) -> String {
    let cs = env.cell_size();
    let o = env.origin();
    let (w, h) = (env.width() as f32 * cs, env.height() as f32 * cs);
    let scale = (900.0 / w.max(h)).clamp(1.0, 40.0);
    let map_h = h * scale + 28.0;
    let (pw, ph) = (
        w.max(1.0) * scale,
        map_h + 26.0 + TIMELINE_PX + LEGEND_PX + 8.0,
    );
    let pw = pw.max(640.0);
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
        let pose = Pose {
            pos: f.pose.pos,
            heading: f.pose.heading,
        };
        let _ = write!(
            s,
            r##"<path d="{}" fill="none" stroke="#e74c3c" stroke-opacity="0.35" stroke-dasharray="{:.2} {:.2}" stroke-width="{:.3}"/>"##,
            cone_path(f.pose.pos, f.pose.heading, view),
            0.5 * cs,
            0.5 * cs,
            0.06 * cs
        );
        let _ = write!(
            s,
            r##"<path d="{}" fill="#e74c3c" fill-opacity="0.22" stroke="#e74c3c" stroke-width="{:.3}"/>"##,
            region_path(&visible_region(env, &pose, view)),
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
    s.push_str("</g>\n");
    svg_timeline(&mut s, frames, timeline, map_h + 6.0, pw, seconds_per_frame);
    svg_legend(&mut s, map_h + 34.0 + TIMELINE_PX, pw);
    s.push_str("</svg>\n");
    s
}

/// The blind-steps timeline at `y` (px), `pw` wide, with a marker that
/// follows the frames.
fn svg_timeline(
    s: &mut String,
    frames: &[Frame],
    timeline: &[u32],
    y: f32,
    pw: f32,
    seconds_per_frame: f32,
) {
    let n = timeline.len().max(1) as f32;
    let (x0, x1) = (6.0, pw - 6.0);
    let wpx = x1 - x0;
    let blind: usize = timeline.iter().filter(|&&k| k == 0).count();
    let _ = writeln!(
        s,
        r#"<text x="{x0}" y="{:.1}" font-size="12">timeline of all {} steps: red = no target in view ({:.1}% of steps)</text>"#,
        y + 10.0,
        timeline.len(),
        100.0 * blind as f32 / n
    );
    let ty = y + 14.0;
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{ty:.1}" width="{wpx:.1}" height="{TIMELINE_PX}" fill="#d5e8d4" stroke="#888" stroke-width="0.5"/>"##
    );
    for (a, b) in blind_runs(timeline) {
        let xa = x0 + wpx * a as f32 / n;
        let wb = (wpx * (b - a) as f32 / n).max(0.6);
        let _ = write!(
            s,
            r##"<rect x="{xa:.2}" y="{ty:.1}" width="{wb:.2}" height="{TIMELINE_PX}" fill="#c0392b"/>"##
        );
    }
    s.push('\n');
    if !frames.is_empty() {
        let xs: Vec<String> = frames
            .iter()
            .map(|f| format!("{:.2}", x0 + wpx * (f.step.saturating_sub(1)) as f32 / n))
            .collect();
        let total = frames.len() as f32 * seconds_per_frame;
        let _ = writeln!(
            s,
            r##"<line x1="{x}" x2="{x}" y1="{:.1}" y2="{:.1}" stroke="black" stroke-width="2"><animate attributeName="x1" values="{v}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/><animate attributeName="x2" values="{v}" dur="{total:.2}s" repeatCount="indefinite" calcMode="discrete"/></line>"##,
            ty - 3.0,
            ty + TIMELINE_PX + 3.0,
            x = xs[0],
            v = xs.join(";")
        );
    }
}

/// The legend at `y` (px), wrapped to `pw` px (at most two rows).
fn svg_legend(s: &mut String, y: f32, pw: f32) {
    let mut cy = y + 10.0;
    let mut x = 8.0f32;
    let mut item = |s: &mut String, mark: String, label: &str| {
        let wi = 30.0 + 7.4 * label.chars().count() as f32;
        if x + wi > pw - 4.0 && x > 8.0 {
            x = 8.0;
            cy += 18.0;
        }
        s.push_str(
            &mark
                .replace("{X}", &format!("{x:.1}"))
                .replace("{Y}", &format!("{cy:.1}")),
        );
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12">{label}</text>"#,
            x + 14.0,
            cy + 4.0
        );
        x += wi;
    };
    item(
        s,
        r##"<circle cx="{X}" cy="{Y}" r="5" fill="#c0392b"/>"##.into(),
        "camera",
    );
    item(
        s,
        r##"<rect x="{X}" y="{Y}" width="10" height="8" transform="translate(-5,-4)" fill="#e74c3c" fill-opacity="0.3" stroke="#e74c3c"/>"##.into(),
        "what it sees (cone clipped by walls)",
    );
    item(
        s,
        r##"<rect x="{X}" y="{Y}" width="10" height="8" transform="translate(-5,-4)" fill="none" stroke="#e74c3c" stroke-opacity="0.5" stroke-dasharray="2 2"/>"##.into(),
        "view cone",
    );
    item(
        s,
        r##"<circle cx="{X}" cy="{Y}" r="4" fill="#1f77b4"/>"##.into(),
        "target seen",
    );
    item(
        s,
        r##"<circle cx="{X}" cy="{Y}" r="4" fill="none" stroke="#999" stroke-width="1.2"/>"##
            .into(),
        "not seen",
    );
    item(
        s,
        r##"<circle cx="{X}" cy="{Y}" r="4" fill="none" stroke="#e67e22" stroke-width="1.5"/>"##
            .into(),
        "ghost",
    );
    item(
        s,
        r##"<rect x="{X}" y="{Y}" width="12" height="3" transform="translate(-6,-1.5)" fill="#1f5fbf"/>"##.into(),
        "path followed",
    );
    item(
        s,
        r##"<path d="M{X},{Y}m-4,-4l8,8m0,-8l-8,8" stroke="#27ae60" stroke-width="1.5"/>"##.into(),
        "flock goal",
    );
    item(
        s,
        r##"<rect x="{X}" y="{Y}" width="10" height="8" transform="translate(-5,-4)" fill="#c0392b"/>"##.into(),
        "blind steps",
    );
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
    fn rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: [u8; 3]) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.blend(xx, yy, c, 1.0);
            }
        }
    }
    /// 8×8 glyphs (font8x8), top-left at `(x, y)`.
    fn text(&mut self, x: i64, y: i64, text: &str, c: [u8; 3]) {
        for (i, ch) in text.chars().enumerate() {
            let code = ch as usize;
            let glyph = if code < 128 {
                font8x8::legacy::BASIC_LEGACY[code]
            } else {
                font8x8::legacy::BASIC_LEGACY[b'?' as usize]
            };
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 1 {
                        self.blend(x + i as i64 * 8 + col, y + row as i64, c, 1.0);
                    }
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

/// A PNG strip of `frames` (each `tile` pixels on its longer side), `cols`
/// per row, with the run's blind-steps timeline (`timeline` as for [`svg`])
/// and a legend below.
pub fn png_strip(
    env: &dyn Env,
    view: &View,
    frames: &[Frame],
    timeline: &[u32],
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
    let label = 12u32;
    let below = 16 + 14 + 2 * 14 + 8; // timeline caption, bar, two legend rows
    let w = (cols * (tw + gap) + gap).max(560);
    let grid_h = rows * (th + label + gap) + gap;
    let h = grid_h + below;
    let mut cv = Canvas {
        w,
        h,
        px: vec![[200, 200, 200]; (w * h) as usize],
    };
    for (i, f) in frames.iter().enumerate() {
        let (ox, oy) = (
            gap + (i as u32 % cols) * (tw + gap),
            gap + label + (i as u32 / cols) * (th + label + gap),
        );
        let seen_now = f.visible.iter().filter(|v| **v).count();
        cv.text(
            ox as i64,
            oy as i64 - 10,
            &format!("step {}: sees {}/{}", f.step, seen_now, f.targets.len()),
            [0, 0, 0],
        );
        let pose = crate::env::Pose {
            pos: f.pose.pos,
            heading: f.pose.heading,
        };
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
                // What the camera sees: the cone clipped by the walls,
                // under the line of sight that judges it.
                if free && env.sees(&pose, view, wp) {
                    c = [248, 200, 194];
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
    // Timeline of the whole run: red where no target was in view, ticks at
    // the frames shown.
    let (x0, x1) = (gap as i64, w as i64 - gap as i64);
    let n = timeline.len().max(1) as f64;
    let blind = timeline.iter().filter(|&&k| k == 0).count();
    let ty = grid_h as i64;
    cv.text(
        x0,
        ty,
        &format!(
            "all {} steps; red: no target in view ({:.1}%)",
            timeline.len(),
            100.0 * blind as f64 / n
        ),
        [0, 0, 0],
    );
    let by = ty + 12;
    cv.rect(x0, by, x1 - x0, 12, [213, 232, 212]);
    for (a, b) in blind_runs(timeline) {
        let xa = x0 + ((x1 - x0) as f64 * a as f64 / n).floor() as i64;
        let xb = x0 + ((x1 - x0) as f64 * b as f64 / n).ceil() as i64;
        cv.rect(xa, by, (xb - xa).max(1), 12, [192, 57, 43]);
    }
    for f in frames {
        let x = x0 + ((x1 - x0) as f64 * f.step.saturating_sub(1) as f64 / n) as i64;
        cv.rect(x, by - 2, 2, 16, [0, 0, 0]);
    }
    // Legend.
    let mut lx = x0;
    let mut ly = by + 20;
    let items: [(&str, u8); 8] = [
        ("camera", 0),
        ("what it sees", 1),
        ("target seen", 2),
        ("not seen", 3),
        ("ghost", 4),
        ("path", 5),
        ("goal", 6),
        ("blind", 7),
    ];
    for (name, kind) in items {
        let wi = 20 + 8 * name.len() as i64 + 10;
        if lx + wi > w as i64 - 4 {
            lx = x0;
            ly += 14;
        }
        let (cx, cy) = (lx as f32 + 6.0, ly as f32 + 4.0);
        match kind {
            0 => cv.disc(cx, cy, 4.0, [192, 57, 43], false),
            1 => cv.rect(lx, ly, 12, 9, [248, 200, 194]),
            2 => cv.disc(cx, cy, 3.5, [31, 119, 180], false),
            3 => cv.disc(cx, cy, 3.5, [140, 140, 140], true),
            4 => cv.disc(cx, cy, 4.0, [230, 126, 34], true),
            5 => cv.line((cx - 6.0, cy), (cx + 6.0, cy), 2.0, [31, 95, 191]),
            6 => {
                cv.line(
                    (cx - 3.0, cy - 3.0),
                    (cx + 3.0, cy + 3.0),
                    1.5,
                    [39, 174, 96],
                );
                cv.line(
                    (cx - 3.0, cy + 3.0),
                    (cx + 3.0, cy - 3.0),
                    1.5,
                    [39, 174, 96],
                );
            }
            _ => cv.rect(lx, ly, 12, 9, [192, 57, 43]),
        }
        cv.text(lx + 16, ly, name, [0, 0, 0]);
        lx += wi;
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

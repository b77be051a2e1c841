//! Pictures of maps and compiled results, as PNG or SVG.
//!
//! In: a [`Scene`] (the grid, optional exact polygons, optional medial-axis
//! graph and MTRs) and [`RenderOptions`] (which [`Layer`], which MTR). Out:
//! a [`canvas::Canvas`], written by its SVG or PNG backend. Every picture
//! has a title line, the map — grid maps (Moving AI, bitmaps, Tiled) with
//! row 0 at the top (world `y` down, as the files and their editors show
//! them), polygon maps (GeoJSON, `.poly`, earcut) with `y` up, as GIS tools
//! draw them; the subtitle says which — a scale bar in world units and a legend that names every
//! colour used. Layers:
//!
//! * `map`: free cells white, blocked cells dark; polygon outlines (blue) for
//!   polygon maps; grid lines when a cell is at least 8 px.
//! * `grid`: the same with grid lines whenever a cell is at least 3 px and
//!   column/row numbers along the top and left edges.
//! * `ma`: the medial-axis graph over the faded map: edges (blue polylines),
//!   junction nodes (red), end nodes (orange), loop nodes (purple).
//! * `mtr`: one MTR: its cells coloured by their interval (s, t) — hue by s
//!   (red at 0 → violet at 1), lightness by t (dark at 0 → light at 1), with
//!   a triangular s/t legend — and its supporting path in black with marks
//!   at s = 0, ¼, ½, ¾, 1.
//! * `overview`: every free cell shaded by how many MTRs cover it (light to
//!   dark blue), uncovered free cells in magenta, and each MTR's supporting
//!   path in its own colour.
//!
//! Deterministic: the same scene and options give the same bytes.
pub mod canvas;

use crate::map::{Grid, PolygonMap};
use crate::model::{MedialGraph, Mtr, NodeKind};
use canvas::{Canvas, Rgba, Shape, text_width};

/// What to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// Free/blocked cells and polygon outlines.
    Map,
    /// The map with grid lines and cell numbers.
    Grid,
    /// The medial-axis graph.
    Ma,
    /// One MTR with its supporting path and (s, t) colours.
    Mtr,
    /// All MTRs: coverage counts and supporting paths.
    Overview,
}

impl Layer {
    /// Lowercase name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Layer::Map => "map",
            Layer::Grid => "grid",
            Layer::Ma => "ma",
            Layer::Mtr => "mtr",
            Layer::Overview => "overview",
        }
    }
}

/// Options of one picture.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// The layer.
    pub layer: Layer,
    /// The MTR for [`Layer::Mtr`]; `None` = MTR 0.
    pub mtr: Option<u32>,
    /// Longer side of the map area; cells are at most 32 px. [Unit: px]
    pub max_px: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            layer: Layer::Map,
            mtr: None,
            max_px: 900,
        }
    }
}

/// What a picture is made from.
#[derive(Clone, Copy, Debug)]
pub struct Scene<'a> {
    /// Map name, for the title.
    pub name: &'a str,
    /// The grid.
    pub grid: &'a Grid,
    /// Exact polygons, for polygon maps.
    pub polygons: Option<&'a PolygonMap>,
    /// The medial-axis graph, if known.
    pub graph: Option<&'a MedialGraph>,
    /// The MTRs, if known (empty otherwise).
    pub mtrs: &'a [Mtr],
}

/// Why a picture could not be drawn.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RenderError {
    /// `--mtr` names an MTR that does not exist.
    #[error("expected an MTR id below {count}, found {id}")]
    NoSuchMtr {
        /// The id asked for.
        id: u32,
        /// How many MTRs there are.
        count: usize,
    },
    /// The layer needs data the input does not hold.
    #[error("layer '{layer}' needs {what}, which this input does not hold")]
    Missing {
        /// The layer.
        layer: &'static str,
        /// What is missing.
        what: &'static str,
    },
    /// The grid has no cells.
    #[error("the map has no cells")]
    Empty,
}

const MARGIN: f64 = 16.0;
const INK: Rgba = Rgba::rgb(20, 20, 28);
const FREE: Rgba = Rgba::rgb(255, 255, 255);
const BLOCKED: Rgba = Rgba::rgb(58, 58, 68);
const BLOCKED_FADED: Rgba = Rgba::rgb(150, 150, 160);
const FREE_FADED: Rgba = Rgba::rgb(248, 248, 250);
const OUTLINE: Rgba = Rgba::rgb(30, 100, 220);
const GRIDLINE: Rgba = Rgba::rgb(205, 205, 215);
const MA_EDGE: Rgba = Rgba::rgb(25, 70, 210);
const JUNCTION: Rgba = Rgba::rgb(220, 30, 40);
const END: Rgba = Rgba::rgb(245, 150, 20);
const LOOP: Rgba = Rgba::rgb(150, 40, 190);
const UNCOVERED: Rgba = Rgba::rgb(255, 0, 170);

/// Colour of an MTR cell with interval (s, t): hue by s, lightness by t.
pub fn st_color(s: f64, t: f64) -> Rgba {
    Rgba::hsl(
        270.0 * s.clamp(0.0, 1.0),
        0.9,
        0.28 + 0.47 * t.clamp(0.0, 1.0),
    )
}

/// Colour of a free cell covered by `n ≥ 1` of at most `max` MTRs.
pub fn count_color(n: u32, max: u32) -> Rgba {
    let f = if max <= 1 {
        0.0
    } else {
        (n - 1) as f64 / (max - 1) as f64
    };
    Rgba::hsl(210.0, 0.75, 0.85 - 0.55 * f)
}

/// Colour of MTR `id`'s path (golden-angle hues).
pub fn mtr_color(id: u32) -> Rgba {
    Rgba::hsl(id as f64 * 137.507_764, 0.8, 0.38)
}

/// One legend entry.
enum Swatch {
    Fill(Rgba),
    Line(Rgba),
    Dot(Rgba),
}

struct Frame {
    /// Top-left of the map area. [Unit: px]
    mx: f64,
    my: f64,
    /// Pixels per cell.
    ppc: f64,
    origin: [f64; 2],
    cs: f64,
    /// Rows of the grid. [Unit: cells]
    rows: f64,
    /// Draw world `y` up (row 0 at the bottom).
    y_up: bool,
}

impl Frame {
    fn px(&self, p: [f64; 2]) -> [f64; 2] {
        let r = (p[1] - self.origin[1]) / self.cs;
        let r = if self.y_up { self.rows - r } else { r };
        [
            self.mx + (p[0] - self.origin[0]) / self.cs * self.ppc,
            self.my + r * self.ppc,
        ]
    }
    /// Picture `y` of the grid line at row boundary `r`. [Unit: px]
    fn row_y(&self, r: f64) -> f64 {
        self.my + if self.y_up { self.rows - r } else { r } * self.ppc
    }
}

/// Draws a scene.
pub fn render(scene: &Scene<'_>, opts: &RenderOptions) -> Result<Canvas, RenderError> {
    let g = scene.grid;
    if g.is_empty() {
        return Err(RenderError::Empty);
    }
    let layer = opts.layer;
    let chosen = match layer {
        Layer::Mtr => {
            let id = opts.mtr.unwrap_or(0);
            if scene.mtrs.is_empty() {
                return Err(RenderError::Missing {
                    layer: "mtr",
                    what: "MTRs",
                });
            }
            Some(scene.mtrs.get(id as usize).ok_or(RenderError::NoSuchMtr {
                id,
                count: scene.mtrs.len(),
            })?)
        }
        _ => None,
    };
    if layer == Layer::Ma
        && scene
            .graph
            .is_none_or(|gr| gr.nodes.is_empty() && gr.edges.is_empty())
    {
        return Err(RenderError::Missing {
            layer: "ma",
            what: "a medial-axis graph",
        });
    }
    if layer == Layer::Overview && scene.mtrs.is_empty() {
        return Err(RenderError::Missing {
            layer: "overview",
            what: "MTRs",
        });
    }

    let big = g.width.max(g.height) as f64;
    let ppc = (opts.max_px.max(64) as f64 / big).min(32.0);
    let axis = layer == Layer::Grid;
    let (left, top) = (
        MARGIN + if axis { 48.0 } else { 0.0 },
        48.0 + if axis { 14.0 } else { 0.0 },
    );
    let (map_w, map_h) = (g.width as f64 * ppc, g.height as f64 * ppc);
    let f = Frame {
        mx: left,
        my: top,
        ppc,
        origin: g.origin,
        cs: g.cell_size,
        rows: g.height as f64,
        y_up: scene.polygons.is_some(),
    };

    // Cells.
    let faded = matches!(layer, Layer::Ma | Layer::Mtr);
    let (free_c, blocked_c) = if faded {
        (FREE_FADED, BLOCKED_FADED)
    } else {
        (FREE, BLOCKED)
    };
    let mut pixels: Vec<Rgba> = g
        .blocked
        .iter()
        .map(|&b| if b { blocked_c } else { free_c })
        .collect();
    let mut legend: Vec<(Swatch, String)> = vec![
        (Swatch::Fill(free_c), format!("free ({})", g.free_count())),
        (
            Swatch::Fill(blocked_c),
            format!("blocked ({})", g.len() - g.free_count()),
        ),
    ];
    let mut subtitle = format!(
        "{}x{} cells of {} units, origin ({}, {})",
        g.width,
        g.height,
        trim(g.cell_size),
        trim(g.origin[0]),
        trim(g.origin[1])
    );
    if let Some(m) = chosen {
        for c in &m.cells {
            if let Some(p) = pixels.get_mut(c.cell as usize) {
                *p = st_color(c.s, c.t);
            }
        }
        subtitle = format!(
            "MTR {} of {}: {} cells, path length {:.1}, on MA edge {}",
            m.id,
            scene.mtrs.len(),
            m.cells.len(),
            m.length,
            m.edge
        );
    }
    let mut max_count = 0;
    if layer == Layer::Overview {
        let mut count = vec![0u32; g.len()];
        for m in scene.mtrs {
            for c in &m.cells {
                if let Some(n) = count.get_mut(c.cell as usize) {
                    *n += 1;
                }
            }
        }
        max_count = count.iter().copied().max().unwrap_or(0);
        let mut uncovered = 0;
        for (i, p) in pixels.iter_mut().enumerate() {
            if g.blocked[i] {
                continue;
            }
            *p = if count[i] == 0 {
                uncovered += 1;
                UNCOVERED
            } else {
                count_color(count[i], max_count)
            };
        }
        let free = g.free_count().max(1);
        subtitle = format!(
            "{}; {:.2}% of {} free cells covered",
            crate::error::count(scene.mtrs.len(), "MTR"),
            100.0 * (free - uncovered.min(free)) as f64 / free as f64,
            g.free_count()
        );
        legend.truncate(1);
        legend[0] = (
            Swatch::Fill(UNCOVERED),
            format!("uncovered free ({uncovered})"),
        );
        legend.push((Swatch::Fill(BLOCKED), "blocked".into()));
    }

    // Legend entries that depend on the layer.
    if scene.polygons.is_some() && matches!(layer, Layer::Map | Layer::Grid) {
        legend.push((Swatch::Line(OUTLINE), "polygon outline".into()));
    }
    if let (Layer::Ma, Some(gr)) = (layer, scene.graph) {
        let n = |k: NodeKind| gr.nodes.iter().filter(|x| x.kind == k).count();
        legend.push((
            Swatch::Line(MA_EDGE),
            format!("MA edge ({})", gr.edges.len()),
        ));
        legend.push((
            Swatch::Dot(JUNCTION),
            format!("junction ({})", n(NodeKind::Junction)),
        ));
        legend.push((Swatch::Dot(END), format!("end ({})", n(NodeKind::End))));
        if n(NodeKind::Loop) > 0 {
            legend.push((
                Swatch::Dot(LOOP),
                format!("loop node ({})", n(NodeKind::Loop)),
            ));
        }
        subtitle = format!(
            "medial axis: {} nodes, {} edges",
            gr.nodes.len(),
            gr.edges.len()
        );
    }
    if layer == Layer::Mtr {
        legend.push((Swatch::Line(INK), "supporting path".into()));
    }
    if layer == Layer::Overview {
        legend.push((
            Swatch::Line(mtr_color(0)),
            "supporting path, one colour per MTR".into(),
        ));
    }

    subtitle.push_str(if f.y_up {
        "; y points up (row 0 at the bottom, as GIS tools draw it)"
    } else {
        "; y points down (row 0 at the top)"
    });

    // Legend layout (flowing rows), computed before the canvas size.
    let mut width = (left + map_w + MARGIN).max(600.0);
    let title = format!("{} - {}", scene.name, layer.name());
    width = width
        .max(text_width(&title, 2) + 2.0 * MARGIN)
        .max(text_width(&subtitle, 1) + 2.0 * MARGIN);
    let row_h = 24.0;
    let mut rows: Vec<Vec<usize>> = vec![vec![]];
    let mut x = MARGIN;
    for (i, (_, label)) in legend.iter().enumerate() {
        let w = 28.0 + text_width(label, 2) + 20.0;
        if x + w > width - MARGIN && !rows.last().is_none_or(|r| r.is_empty()) {
            rows.push(vec![]);
            x = MARGIN;
        }
        if let Some(r) = rows.last_mut() {
            r.push(i);
        }
        x += w;
    }
    let extra_h = match layer {
        Layer::Mtr => 92.0,
        Layer::Overview => 30.0,
        _ => 0.0,
    };
    let scale_y = top + map_h + 14.0;
    let legend_y = scale_y + 34.0;
    let height = legend_y + rows.len() as f64 * row_h + extra_h + MARGIN;
    let mut cv = Canvas::new(
        width.ceil() as u32,
        height.ceil() as u32,
        Rgba::rgb(255, 255, 255),
    );

    cv.text(MARGIN, 10.0, 2, INK, title);
    cv.text(MARGIN, 30.0, 1, Rgba::rgb(80, 80, 90), subtitle);
    if f.y_up {
        pixels = pixels
            .chunks(g.width as usize)
            .rev()
            .flatten()
            .copied()
            .collect();
    }
    cv.push(Shape::Image {
        x: f.mx,
        y: f.my,
        w: map_w,
        h: map_h,
        cols: g.width,
        rows: g.height,
        pixels,
    });

    // Grid lines and numbers.
    if ppc >= if axis { 3.0 } else { 8.0 } {
        for c in 0..=g.width {
            cv.push(Shape::Rect {
                x: f.mx + c as f64 * ppc - 0.5,
                y: f.my,
                w: 1.0,
                h: map_h,
                fill: GRIDLINE.with_alpha(160),
            });
        }
        for r in 0..=g.height {
            cv.push(Shape::Rect {
                x: f.mx,
                y: f.my + r as f64 * ppc - 0.5,
                w: map_w,
                h: 1.0,
                fill: GRIDLINE.with_alpha(160),
            });
        }
    }
    if axis {
        let step = nice_step(40.0 / ppc);
        let mut c = 0.0;
        while c < g.width as f64 {
            cv.text(f.mx + c * ppc, f.my - 12.0, 1, INK, format!("{}", c as u64));
            c += step;
        }
        let mut r = 0.0;
        while r < g.height as f64 {
            let s = format!("{}", r as u64);
            let y = if f.y_up { f.row_y(r + 1.0) } else { f.row_y(r) };
            cv.text(f.mx - 6.0 - text_width(&s, 1), y, 1, INK, s);
            r += step;
        }
    }
    cv.push(Shape::Path {
        rings: vec![vec![
            [f.mx, f.my],
            [f.mx + map_w, f.my],
            [f.mx + map_w, f.my + map_h],
            [f.mx, f.my + map_h],
        ]],
        fill: None,
        stroke: Some((INK, 1.0)),
    });

    // Polygon outlines.
    if let (Some(pm), true) = (scene.polygons, matches!(layer, Layer::Map | Layer::Grid)) {
        let mut rings = Vec::new();
        if let Some(b) = &pm.boundary {
            rings.push(&b.outer);
            rings.extend(b.holes.iter());
        }
        for o in &pm.obstacles {
            rings.push(&o.outer);
            rings.extend(o.holes.iter());
        }
        let pr: Vec<Vec<[f64; 2]>> = rings
            .iter()
            .map(|r| r.iter().map(|p| f.px(*p)).collect())
            .collect();
        cv.push(Shape::Path {
            rings: pr,
            fill: None,
            stroke: Some((OUTLINE, 1.5)),
        });
    }

    // Medial axis.
    if let (Layer::Ma, Some(gr)) = (layer, scene.graph) {
        let w = (ppc * 0.35).clamp(1.5, 4.0);
        for e in &gr.edges {
            cv.push(Shape::Line {
                pts: e.polyline.iter().map(|p| f.px(*p)).collect(),
                color: MA_EDGE,
                width: w,
            });
        }
        let r = (ppc * 0.45).clamp(3.0, 7.0);
        for n in &gr.nodes {
            let c = match n.kind {
                NodeKind::Junction => JUNCTION,
                NodeKind::End => END,
                NodeKind::Loop => LOOP,
            };
            cv.push(Shape::Circle {
                c: f.px(n.pos),
                r,
                fill: c,
                stroke: Some((Rgba::rgb(255, 255, 255), 1.0)),
            });
        }
    }

    // One MTR's path with marks.
    if let Some(m) = chosen {
        let pts: Vec<[f64; 2]> = m.path.iter().map(|p| f.px(*p)).collect();
        cv.push(Shape::Line {
            pts: pts.clone(),
            color: Rgba::rgb(255, 255, 255),
            width: 5.0,
        });
        cv.push(Shape::Line {
            pts,
            color: INK,
            width: 2.5,
        });
        for (k, u) in [0.0, 0.25, 0.5, 0.75, 1.0].iter().enumerate() {
            let p = f.px(path_point(m, *u));
            let r = if k == 0 || k == 4 { 5.0 } else { 3.5 };
            cv.push(Shape::Circle {
                c: p,
                r,
                fill: st_color(*u, *u),
                stroke: Some((INK, 1.5)),
            });
            let label = ["s=0", "1/4", "1/2", "3/4", "s=1"][k];
            cv.text(p[0] + 6.0, p[1] - 14.0, 1, INK, label);
        }
    }

    // Overview paths.
    if layer == Layer::Overview {
        for m in scene.mtrs {
            cv.push(Shape::Line {
                pts: m.path.iter().map(|p| f.px(*p)).collect(),
                color: mtr_color(m.id),
                width: 1.5,
            });
        }
    }

    // Scale bar.
    let world_w = g.width as f64 * g.cell_size;
    let len = nice_step(world_w / 5.0);
    let bar = len / g.cell_size * ppc;
    cv.push(Shape::Rect {
        x: MARGIN,
        y: scale_y + 4.0,
        w: bar,
        h: 4.0,
        fill: INK,
    });
    cv.push(Shape::Rect {
        x: MARGIN,
        y: scale_y,
        w: 2.0,
        h: 12.0,
        fill: INK,
    });
    cv.push(Shape::Rect {
        x: MARGIN + bar - 2.0,
        y: scale_y,
        w: 2.0,
        h: 12.0,
        fill: INK,
    });
    cv.text(
        MARGIN + bar + 10.0,
        scale_y - 1.0,
        2,
        INK,
        format!("{} units", trim(len)),
    );

    // Legend.
    for (ri, row) in rows.iter().enumerate() {
        let y = legend_y + ri as f64 * row_h;
        let mut x = MARGIN;
        for &i in row {
            let (sw, label) = &legend[i];
            match sw {
                Swatch::Fill(c) => {
                    cv.push(Shape::Rect {
                        x,
                        y,
                        w: 20.0,
                        h: 16.0,
                        fill: *c,
                    });
                    cv.push(Shape::Path {
                        rings: vec![vec![
                            [x, y],
                            [x + 20.0, y],
                            [x + 20.0, y + 16.0],
                            [x, y + 16.0],
                        ]],
                        fill: None,
                        stroke: Some((INK, 1.0)),
                    });
                }
                Swatch::Line(c) => cv.push(Shape::Line {
                    pts: vec![[x, y + 8.0], [x + 20.0, y + 8.0]],
                    color: *c,
                    width: 3.0,
                }),
                Swatch::Dot(c) => cv.push(Shape::Circle {
                    c: [x + 10.0, y + 8.0],
                    r: 6.0,
                    fill: *c,
                    stroke: None,
                }),
            }
            cv.text(x + 28.0, y, 2, INK, label.clone());
            x += 28.0 + text_width(label, 2) + 20.0;
        }
    }
    let extra_y = legend_y + rows.len() as f64 * row_h + 4.0;
    if layer == Layer::Mtr {
        // Triangle legend: s to the right, t downwards, only s <= t.
        let n = 16;
        let cell = 5.0;
        let (x0, y0) = (MARGIN + 40.0, extra_y + 6.0);
        for i in 0..n {
            for j in i..n {
                let (s, t) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                cv.push(Shape::Rect {
                    x: x0 + i as f64 * cell,
                    y: y0 + j as f64 * cell,
                    w: cell,
                    h: cell,
                    fill: st_color(s, t),
                });
            }
        }
        let side = n as f64 * cell;
        cv.text(x0 - 36.0, y0 - 2.0, 1, INK, "t=0");
        cv.text(x0 - 36.0, y0 + side - 8.0, 1, INK, "t=1");
        cv.text(x0 - 4.0, y0 + side + 4.0, 1, INK, "s=0");
        cv.text(x0 + side - 20.0, y0 + side + 4.0, 1, INK, "s=1");
        cv.text(
            x0 + side + 16.0,
            y0 + 4.0,
            2,
            INK,
            "cell colour = its interval (s, t) on the path:",
        );
        cv.text(
            x0 + side + 16.0,
            y0 + 26.0,
            2,
            INK,
            "hue by s (red 0 .. violet 1),",
        );
        cv.text(
            x0 + side + 16.0,
            y0 + 48.0,
            2,
            INK,
            "lightness by t (dark 0 .. light 1)",
        );
    }
    if layer == Layer::Overview && max_count > 0 {
        let mut x = MARGIN;
        cv.text(x, extra_y + 2.0, 2, INK, "MTRs per cell:");
        x += text_width("MTRs per cell:", 2) + 10.0;
        let steps = max_count.min(8);
        for k in 0..steps {
            let n = if steps == max_count {
                k + 1
            } else {
                1 + (k * (max_count - 1)) / (steps - 1).max(1)
            };
            cv.push(Shape::Rect {
                x,
                y: extra_y,
                w: 20.0,
                h: 16.0,
                fill: count_color(n, max_count),
            });
            let s = format!("{n}");
            cv.text(x + 24.0, extra_y, 2, INK, s.clone());
            x += 32.0 + text_width(&s, 2);
        }
    }
    Ok(cv)
}

/// Point of an MTR's path at arc-length fraction `u`.
pub fn path_point(m: &Mtr, u: f64) -> [f64; 2] {
    let pts = &m.path;
    if pts.is_empty() {
        return [0.0, 0.0];
    }
    let mut cum = Vec::with_capacity(pts.len());
    let mut acc = 0.0;
    cum.push(0.0);
    for w in pts.windows(2) {
        acc += ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        cum.push(acc);
    }
    let target = u.clamp(0.0, 1.0) * acc;
    for i in 1..pts.len() {
        if cum[i] >= target {
            let seg = cum[i] - cum[i - 1];
            let f = if seg > 0.0 {
                (target - cum[i - 1]) / seg
            } else {
                0.0
            };
            return [
                pts[i - 1][0] + f * (pts[i][0] - pts[i - 1][0]),
                pts[i - 1][1] + f * (pts[i][1] - pts[i - 1][1]),
            ];
        }
    }
    pts[pts.len() - 1]
}

/// 1, 2 or 5 times a power of ten, at least `x` (x > 0).
fn nice_step(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= x {
            return m * p;
        }
    }
    10.0 * p
}

fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests;

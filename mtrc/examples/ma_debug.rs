//! Debug picture and timing of the distance transform and approximate medial
//! axis of any map file `mtrc::read` reads.
//!
//! ```text
//! cargo run --release -p mtrc --example ma_debug -- [--lambda L] [--spur FACTOR,TAPER] [--runs N] [--scale S] [--png OUT.png] MAP...
//! ```
//! For each map it prints cells, free cells, graph size and the median
//! time of `distance_transform` and `medial_axis` over N runs; with `--png`
//! (one map) it writes a picture: obstacles dark grey, free space white,
//! λ-ridge light blue, skeleton red, junction nodes green, end nodes blue,
//! loop nodes magenta. `--scale S` first scales the map up S× (each cell
//! becomes S×S cells of 1/S the size; λ stays in world units) to measure how
//! time grows.

use core::time::Duration;
use mtrc::distance::distance_transform;
use mtrc::map::Grid;
use mtrc::medial_axis::{MaParams, medial_axis};
use mtrc::model::NodeKind;
use mtrc::read::{ReadOptions, read_map};
use std::time::Instant;

fn read(path: &str) -> Result<Grid, String> {
    let p = std::path::Path::new(path);
    let mut r = read_map(p, &ReadOptions::default());
    if let Err(mtrc::error::ReadError::TooLarge { .. }) = r {
        r = read_map(
            p,
            &ReadOptions {
                cell_size: Some(100.0),
                ..Default::default()
            },
        );
    }
    r.map(|m| m.grid).map_err(|e| e.to_string())
}

fn scale_grid(g: &Grid, s: u32) -> Grid {
    let mut out = Grid::new_free(g.width * s, g.height * s, g.cell_size / s as f64, g.origin);
    for r in 0..out.height {
        for c in 0..out.width {
            let i = out.index(c, r);
            out.blocked[i] = g.blocked[g.index(c / s, r / s)];
        }
    }
    out
}

/// CPU time of the calling thread (Linux `/proc/thread-self/schedstat`,
/// nanoseconds on CPU), so that timings on a loaded machine are meaningful.
fn thread_cpu() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(Duration::from_nanos(
        s.split_whitespace().next()?.parse().ok()?,
    ))
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn write_png(path: &str, g: &Grid, ma: &mtrc::medial_axis::MedialAxis) -> Result<(), String> {
    let px = if g.width.max(g.height) <= 200 { 4 } else { 2 };
    let (w, h) = (g.width * px, g.height * px);
    let mut img = vec![255u8; (w * h * 3) as usize];
    let put = |c: u32, r: u32, rgb: [u8; 3], img: &mut Vec<u8>| {
        for dy in 0..px {
            for dx in 0..px {
                let o = (((r * px + dy) * w + c * px + dx) * 3) as usize;
                img[o..o + 3].copy_from_slice(&rgb);
            }
        }
    };
    for i in 0..g.len() {
        let (c, r) = g.coords(i);
        let rgb = if g.blocked[i] {
            [70, 70, 70]
        } else if ma.skeleton[i] {
            [220, 30, 30]
        } else if ma.ridge[i] {
            [170, 200, 255]
        } else {
            [255, 255, 255]
        };
        put(c, r, rgb, &mut img);
    }
    for (k, node) in ma.graph.nodes.iter().enumerate() {
        let (c, r) = g.coords(ma.node_cells[k] as usize);
        let rgb = match node.kind {
            NodeKind::Junction => [0, 170, 0],
            NodeKind::End => [0, 60, 255],
            NodeKind::Loop => [220, 0, 220],
        };
        for dr in -1i64..=1 {
            for dc in -1i64..=1 {
                let (cc, rr) = (c as i64 + dc, r as i64 + dr);
                if cc >= 0 && rr >= 0 && cc < g.width as i64 && rr < g.height as i64 {
                    put(cc as u32, rr as u32, rgb, &mut img);
                }
            }
        }
    }
    let file = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc.write_header().map_err(|e| format!("{path}: {e}"))?;
    wr.write_image_data(&img)
        .map_err(|e| format!("{path}: {e}"))?;
    Ok(())
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let (mut lambda, mut runs, mut scale, mut png_out, mut maps) =
        (1.0f64, 1usize, 1u32, None, Vec::new());
    let mut spur: Option<(f64, f64)> = None;
    while let Some(a) = args.next() {
        let mut val = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--lambda" => lambda = val("--lambda")?.parse().map_err(|_| "bad --lambda")?,
            "--spur" => {
                let v = val("--spur")?;
                let (f, t) = v.split_once(',').ok_or("--spur wants FACTOR,TAPER")?;
                spur = Some((
                    f.parse().map_err(|_| "bad --spur factor")?,
                    t.parse().map_err(|_| "bad --spur taper")?,
                ));
            }
            "--runs" => runs = val("--runs")?.parse().map_err(|_| "bad --runs")?,
            "--scale" => scale = val("--scale")?.parse().map_err(|_| "bad --scale")?,
            "--png" => png_out = Some(val("--png")?),
            _ => maps.push(a),
        }
    }
    if maps.is_empty() {
        return Err(
            "usage: ma_debug [--lambda L] [--spur FACTOR,TAPER] [--runs N] [--scale S] [--png OUT.png] MAP...".into(),
        );
    }
    println!("map\tcells\tfree\tnodes\tedges\tignored\tedt_ms\tma_ms\tma_cpu_ms");
    for path in &maps {
        let mut g = read(path)?;
        if scale > 1 {
            g = scale_grid(&g, scale);
        }
        let mut params = MaParams::from_lambda(lambda);
        if let Some((f, t)) = spur {
            params.spur_factor = f;
            params.spur_taper = t;
        }
        let (mut t_edt, mut t_ma, mut c_ma) = (Vec::new(), Vec::new(), Vec::new());
        let mut last = None;
        for _ in 0..runs.max(1) {
            let t0 = Instant::now();
            let df = distance_transform(&g);
            let t1 = Instant::now();
            let c1 = thread_cpu();
            let ma = medial_axis(&g, &df, &params);
            let c2 = thread_cpu();
            let t2 = Instant::now();
            t_edt.push(t1 - t0);
            t_ma.push(t2 - t1);
            if let (Some(a), Some(b)) = (c1, c2) {
                c_ma.push(b - a);
            }
            last = Some(ma);
        }
        let ma = last.ok_or("no run")?;
        let name = std::path::Path::new(path)
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        println!(
            "{}\t{}\t{}\t{}\t{}\t{}\t{:.2}\t{:.2}\t{}",
            name,
            g.len(),
            g.free_count(),
            ma.graph.nodes.len(),
            ma.graph.edges.len(),
            ma.ignored_obstacles,
            median(t_edt).as_secs_f64() * 1e3,
            median(t_ma).as_secs_f64() * 1e3,
            if c_ma.is_empty() {
                "-".to_string()
            } else {
                format!("{:.2}", median(c_ma).as_secs_f64() * 1e3)
            }
        );
        if let Some(out) = &png_out {
            let out = if maps.len() > 1 {
                format!("{}-{}.png", out.trim_end_matches(".png"), name)
            } else {
                out.clone()
            };
            write_png(&out, &g, &ma)?;
        }
    }
    Ok(())
}

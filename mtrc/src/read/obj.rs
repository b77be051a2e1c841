//! Wavefront `.obj` obstacle models (the shepherding simulator's extruded
//! 2-D obstacles; `y` is up).
//!
//! The footprint is the projection of every face onto the x–z plane: world
//! `x` = OBJ `x`, world `y` = OBJ `z`. Each projected face is rasterized
//! with the rule of [`crate::raster`] (cells whose open square the face
//! meets are blocked; vertical faces project to segments and block the
//! cells they cross). The grid covers the footprint's bounding box grown by
//! [`crate::raster::MARGIN_FRACTION`] of its larger side on every side. No exact
//! polygons are kept (the footprint is a union of many overlapping faces),
//! so the map behaves like a bitmap map downstream. Only `v` and `f` lines
//! are read (`f` indices may be `i`, `i/t`, `i//n`, `i/t/n`, negative =
//! relative); other statements are ignored.
use crate::error::ReadError;
use crate::map::{Grid, Point};
use crate::raster::{fill_centres, mark_edges};

/// Parses an OBJ model into a grid at cell size `cs`.
pub fn parse(name: &str, bytes: &[u8], cs: f64) -> Result<Grid, ReadError> {
    let mut verts: Vec<Point> = Vec::new();
    let mut faces: Vec<Vec<u32>> = Vec::new();
    for (ln, line) in bytes.split(|b| *b == b'\n').enumerate() {
        let ln = ln as u32 + 1;
        let mut toks = Vec::new();
        let mut i = 0;
        while i < line.len() {
            if line[i].is_ascii_whitespace() {
                i += 1;
                continue;
            }
            let s = i;
            while i < line.len() && !line[i].is_ascii_whitespace() {
                i += 1;
            }
            toks.push((&line[s..i], s as u32 + 1));
        }
        let Some(&(kw, _)) = toks.first() else {
            continue;
        };
        match kw {
            b"v" => {
                let mut xyz = [0.0; 3];
                for (k, slot) in xyz.iter_mut().enumerate() {
                    let (t, c) = toks
                        .get(k + 1)
                        .copied()
                        .unwrap_or((b"", line.len() as u32 + 1));
                    match core::str::from_utf8(t)
                        .ok()
                        .and_then(|s| s.parse::<f64>().ok())
                    {
                        Some(v) if v.is_finite() => *slot = v,
                        _ => {
                            return Err(ReadError::at(
                                name,
                                ln,
                                c,
                                format!(
                                    "expected coordinate {} of a vertex as a finite number, found '{}'",
                                    "xyz".as_bytes()[k] as char,
                                    t.escape_ascii()
                                ),
                            ));
                        }
                    }
                }
                verts.push([xyz[0], xyz[2]]);
            }
            b"f" => {
                let mut face = Vec::new();
                for &(t, c) in &toks[1..] {
                    let idx = t.split(|b| *b == b'/').next().unwrap_or(b"");
                    let v = core::str::from_utf8(idx)
                        .ok()
                        .and_then(|s| s.parse::<i64>().ok());
                    let n = verts.len() as i64;
                    let resolved = match v {
                        Some(v) if v > 0 && v <= n => Some(v - 1),
                        Some(v) if v < 0 && -v <= n => Some(n + v),
                        _ => None,
                    };
                    match resolved {
                        Some(r) => face.push(r as u32),
                        None => {
                            return Err(ReadError::at(
                                name,
                                ln,
                                c,
                                format!(
                                    "expected a vertex index 1..{n} (or -1..-{n}), found '{}'",
                                    t.escape_ascii()
                                ),
                            ));
                        }
                    }
                }
                if face.len() < 3 {
                    return Err(ReadError::at(
                        name,
                        ln,
                        1,
                        format!(
                            "expected a face with at least 3 vertices, found {}",
                            face.len()
                        ),
                    ));
                }
                faces.push(face);
            }
            _ => {}
        }
    }
    if faces.is_empty() {
        return Err(ReadError::inn(
            name,
            "OBJ",
            "expected at least one face ('f' line), found none",
        ));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for f in &faces {
        for &v in f {
            let p = verts[v as usize];
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    crate::raster::grow_margin(&mut lo, &mut hi, cs);
    let (origin, w, h) = crate::raster::frame_of_box(name, lo, hi, cs, "footprint")?;
    let mut grid = Grid::new_free(w, h, cs, origin);
    for f in &faces {
        let ring: Vec<Point> = f
            .iter()
            .map(|&v| {
                let p = verts[v as usize];
                [(p[0] - origin[0]) / cs, (p[1] - origin[1]) / cs]
            })
            .collect();
        fill_centres(core::slice::from_ref(&ring), w, h, &mut grid.blocked);
        let mut dedup = ring.clone();
        dedup.dedup();
        if dedup.len() > 1 {
            mark_edges(&dedup, w, h, &mut grid.blocked);
        }
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_box_blocks_its_footprint() {
        let src = b"v 1 0 1\nv 3 0 1\nv 3 0 3\nv 1 0 3\nv 1 5 1\nf 1 2 3 4\nf 1/1 2//2 -4\n";
        let g = super::parse("b.obj", src, 1.0).unwrap();
        assert_eq!((g.width, g.height, g.origin), (4, 4, [0.0, 0.0]));
        let inner: Vec<bool> = (0..16)
            .map(|i| (1..3).contains(&(i % 4)) && (1..3).contains(&(i / 4)))
            .collect();
        assert_eq!(g.blocked, inner);
        let e = super::parse("b.obj", b"v 1 0 x\n", 1.0)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "b.obj:1:7: expected coordinate z of a vertex as a finite number, found 'x'"
        );
    }
}

//! Polyanya navigation meshes (`.mesh`, versions 2 and 3).
//!
//! A mesh is a set of convex faces covering the free space. Version 2
//! (M. Cui and D. Harabor): `mesh`, `2`, `V P`, then V vertex lines
//! `x y n p1 … pn` (n neighbouring faces) and P face lines
//! `n v1 … vn p1 … pn` with 0-based vertex ids; every face is traversable.
//! Version 3 (vleue/polyanya): `mesh`, `3`, `V F`, then V lines `x y` and F
//! lines `trav n v1 … vn k1 … kn` with 1-based vertex ids, `trav` 1 for a
//! traversable face, and `kj` the neighbour across the edge from vertex j−1
//! to vertex j (positive: open; negative: a wall; 0: the mesh's edge).
//!
//! Free space is the union of the traversable faces; its walls are the face
//! edges that no other traversable face shares (v2) or that are not open (v3).
//! Rasterization follows [`crate::raster`]: a cell is free iff its centre is
//! inside a traversable face and no wall passes through it, i.e. iff all of
//! it is free space. The grid covers the traversable faces' bounding box;
//! `y` is the file's own (v3 documents it as pointing up). No polygons are
//! kept (a union of faces is not a list of rings), so downstream a mesh map
//! behaves like a bitmap map.
use super::text::{Cursor, Tok};
use crate::error::ReadError;
use crate::map::{Grid, Point};
use crate::raster::{fill_centres, frame_of_box, mark_segment};
use std::collections::HashMap;

/// Parses a v2 or v3 mesh into a grid at cell size `cs`.
pub fn parse(name: &str, bytes: &[u8], cs: f64) -> Result<Grid, ReadError> {
    let mut cur = Cursor::new(name, bytes);
    let t = cur.expect("'mesh'")?;
    if t.text != b"mesh" {
        return Err(cur.err_at(&t, format!("expected 'mesh', found {}", t.show())));
    }
    let vt = cur.expect("the mesh version (2 or 3)")?;
    let version = match vt.text {
        b"2" => 2,
        b"3" => 3,
        _ => {
            return Err(cur.err_at(
                &vt,
                format!("expected the mesh version 2 or 3, found {}", vt.show()),
            ));
        }
    };
    let nv = cur.uint("the number of vertices", u32::MAX as u64)?;
    let nf = cur.uint("the number of faces", u32::MAX as u64)?;
    let mut verts: Vec<Point> = Vec::new();
    for i in 0..nv {
        let x = cur.float(&format!("x of vertex {i}"))?;
        let y = cur.float(&format!("y of vertex {i}"))?;
        verts.push([x, y]);
        if version == 2 {
            let n = cur.uint(
                &format!("the neighbour count of vertex {i}"),
                u32::MAX as u64,
            )?;
            for _ in 0..n {
                int(&mut cur, &format!("a neighbour of vertex {i}"))?;
            }
        }
    }
    // Traversable faces: vertex ids (0-based) and, for v3, the neighbour codes.
    let mut faces: Vec<(Vec<u32>, Vec<i64>)> = Vec::new();
    for f in 0..nf {
        let what = format!("face {f}");
        let trav = if version == 3 {
            let t = cur.expect(&format!("the traversable flag (0 or 1) of {what}"))?;
            match t.text {
                b"0" => false,
                b"1" => true,
                _ => {
                    return Err(cur.err_at(
                        &t,
                        format!(
                            "expected the traversable flag (0 or 1) of {what}, found {}",
                            t.show()
                        ),
                    ));
                }
            }
        } else {
            true
        };
        cur.skip_ws();
        let at = Tok {
            text: b"",
            line: cur.line,
            col: cur.col,
        };
        let n = cur.uint(&format!("the vertex count of {what}"), u32::MAX as u64)?;
        if n < 3 {
            return Err(cur.err_at(
                &at,
                format!("expected at least 3 vertices in {what}, found {n}"),
            ));
        }
        let mut ids = Vec::new();
        for _ in 0..n {
            cur.skip_ws();
            let t = Tok {
                text: b"",
                line: cur.line,
                col: cur.col,
            };
            let v = int(&mut cur, &format!("a vertex id of {what}"))?;
            let id = if version == 3 { v - 1 } else { v };
            if id < 0 || id >= nv as i64 {
                let range = if version == 3 {
                    format!("1..{nv}")
                } else {
                    format!("0..{}", nv as i64 - 1)
                };
                return Err(cur.err_at(
                    &t,
                    format!("expected a vertex id {range} in {what}, found {v}"),
                ));
            }
            ids.push(id as u32);
        }
        let mut nbrs = Vec::new();
        for _ in 0..n {
            nbrs.push(int(&mut cur, &format!("a neighbour of {what}"))?);
        }
        if trav {
            faces.push((ids, nbrs));
        }
    }
    if let Some(t) = cur.next() {
        return Err(cur.err_at(
            &t,
            format!("expected end of file after {nf} faces, found {}", t.show()),
        ));
    }
    if faces.is_empty() {
        return Err(cur.err_here("expected at least one traversable face, found none"));
    }
    // Walls.
    let mut walls: Vec<(u32, u32)> = Vec::new();
    if version == 2 {
        let mut count: HashMap<(u32, u32), u32> = HashMap::new();
        for (ids, _) in &faces {
            for k in 0..ids.len() {
                let (a, b) = (ids[k], ids[(k + 1) % ids.len()]);
                *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let mut w: Vec<(u32, u32)> = count
            .into_iter()
            .filter(|(_, c)| *c == 1)
            .map(|(e, _)| e)
            .collect();
        w.sort_unstable();
        walls = w;
    } else {
        for (ids, nbrs) in &faces {
            let n = ids.len();
            for k in 0..n {
                if nbrs[k] <= 0 {
                    walls.push((ids[(k + n - 1) % n], ids[k]));
                }
            }
        }
    }
    // Frame over the traversable faces.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (ids, _) in &faces {
        for &v in ids {
            let p = verts[v as usize];
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    let (origin, w, h) = frame_of_box(name, lo, hi, cs, "bounding box")?;
    let g = |v: u32| {
        let p = verts[v as usize];
        [(p[0] - origin[0]) / cs, (p[1] - origin[1]) / cs]
    };
    let mut free = vec![false; w as usize * h as usize];
    for (ids, _) in &faces {
        let ring: Vec<Point> = ids.iter().map(|&v| g(v)).collect();
        fill_centres(core::slice::from_ref(&ring), w, h, &mut free);
    }
    let mut grid = Grid::new_free(w, h, cs, origin);
    for (b, f) in grid.blocked.iter_mut().zip(&free) {
        *b = !*f;
    }
    for (a, b) in walls {
        if a != b {
            mark_segment(g(a), g(b), w, h, &mut grid.blocked);
        }
    }
    Ok(grid)
}

fn int(cur: &mut Cursor<'_>, what: &str) -> Result<i64, ReadError> {
    let t = cur.expect(what)?;
    match core::str::from_utf8(t.text)
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
    {
        Some(v) => Ok(v),
        None => Err(cur.err_at(
            &t,
            format!("expected {what} (a whole number), found {}", t.show()),
        )),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn v3_example_from_the_format_description() {
        // A 10 x 10 square of 4 triangles around (5, 5); face 1 is not
        // traversable, so the triangle (4, 1, 5) = (10,0), (0,0), (5,5) is blocked.
        let src = b"mesh\n3\n5 4\n0 0\n0 10\n10 10\n10 0\n5 5\n0 3 4 1 5 -4 0 -2\n1 3 1 2 5 -1 0 3\n1 3 2 3 5 2 0 4\n1 3 3 4 5 3 0 -1\n";
        let g = super::parse("m.mesh", src, 1.0).unwrap();
        assert_eq!((g.width, g.height), (10, 10));
        // Row 0 (y in [0, 1]) is in the blocked triangle; row 9 is free in the middle.
        assert!(g.blocked[g.index(5, 0)]);
        assert!(!g.blocked[g.index(5, 9)]);
        // Walls along the blocked triangle block the cells they cross.
        assert!(g.blocked[g.index(2, 2)] && g.blocked[g.index(7, 2)]);
        assert!(!g.blocked[g.index(1, 5)]);
    }

    #[test]
    fn v2_square_of_two_triangles_is_all_free() {
        let src = b"mesh\n2\n4 2\n0 0 1 0\n4 0 1 0\n4 4 2 0 1\n0 4 1 1\n3 0 1 2 -1 -1 1\n3 0 2 3 0 -1 -1\n";
        let g = super::parse("s.mesh", src, 1.0).unwrap();
        assert_eq!((g.width, g.height), (4, 4));
        assert!(
            g.blocked.iter().all(|b| !*b),
            "the shared diagonal is not a wall"
        );
        let e = super::parse("s.mesh", b"mesh\n2\n4 1\n0 0 0\n", 1.0)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "s.mesh:5:1: expected x of vertex 1, found end of file");
    }
}

//! `.poly` polygon maps, two dialects told apart by the first token.
//!
//! * **Polyanya** (eggeek/Nav-Mesh-OkNN): `poly`, version `1`, polygon count
//!   N, then N polygons `k x1 y1 … xk yk` (one per line by convention; any
//!   whitespace is accepted). The first polygon is the outer boundary, the
//!   rest are obstacles.
//! * **acd2d** (jmlien/acd2d `POLY_FORMAT.txt`): chain count C, then per
//!   chain `k out|in`, k lines `x y`, and one line of k vertex indices
//!   (1-based) giving the vertex order. The `out` chain is the boundary
//!   (at most one); `in` chains are holes in it, i.e. obstacles. Without an
//!   `out` chain the `in` chains are plain obstacles.
//!
//! Every ring goes through [`crate::raster::clean_ring`]; errors give the
//! line and column of the ring's vertex count.
use super::text::{Cursor, Tok};
use crate::error::ReadError;
use crate::map::{Point, Polygon, PolygonMap};
use crate::raster::clean_ring;

fn ring_err(cur: &Cursor<'_>, at: &Tok<'_>, what: &str, msg: String) -> ReadError {
    cur.err_at(at, format!("{what}: {msg}"))
}

/// Parses the Polyanya dialect.
pub fn parse_polyanya(name: &str, bytes: &[u8]) -> Result<PolygonMap, ReadError> {
    let mut cur = Cursor::new(name, bytes);
    let t = cur.expect("'poly'")?;
    if t.text != b"poly" {
        return Err(cur.err_at(&t, format!("expected 'poly', found {}", t.show())));
    }
    let t = cur.expect("version '1'")?;
    if t.text != b"1" {
        return Err(cur.err_at(&t, format!("expected version '1', found {}", t.show())));
    }
    let n = cur.uint("the number of polygons", u32::MAX as u64)?;
    let mut pm = PolygonMap::default();
    for i in 0..n {
        let what = if i == 0 {
            "polygon 0 (the boundary)".to_string()
        } else {
            format!("polygon {i} (obstacle)")
        };
        cur.skip_ws();
        let (line, col) = (cur.line, cur.col);
        let k = cur.uint(&format!("the vertex count of {what}"), u32::MAX as u64)?;
        let at = Tok {
            text: b"",
            line,
            col,
        };
        let mut raw: Vec<Point> = Vec::new();
        for v in 0..k {
            let x = cur.float(&format!("x of vertex {v} of {what}"))?;
            let y = cur.float(&format!("y of vertex {v} of {what}"))?;
            raw.push([x, y]);
        }
        let ring = clean_ring(&raw).map_err(|m| ring_err(&cur, &at, &what, m))?;
        let poly = Polygon {
            outer: ring,
            holes: vec![],
        };
        if i == 0 {
            pm.boundary = Some(poly);
        } else {
            pm.obstacles.push(poly);
        }
    }
    if let Some(t) = cur.next() {
        return Err(cur.err_at(
            &t,
            format!(
                "expected end of file after {n} polygons, found {}",
                t.show()
            ),
        ));
    }
    if n == 0 {
        return Err(cur.err_here("expected at least one polygon (the boundary), found 0"));
    }
    Ok(pm)
}

/// Parses the acd2d dialect.
pub fn parse_acd2d(name: &str, bytes: &[u8]) -> Result<PolygonMap, ReadError> {
    let mut cur = Cursor::new(name, bytes);
    let n = cur.uint("the number of chains", u32::MAX as u64)?;
    let mut outer: Option<(Vec<Point>, Tok<'_>)> = None;
    let mut holes: Vec<Vec<Point>> = Vec::new();
    for i in 0..n {
        let what = format!("chain {i}");
        cur.skip_ws();
        let (line, col) = (cur.line, cur.col);
        let at = Tok {
            text: b"",
            line,
            col,
        };
        let k = cur.uint(&format!("the vertex count of {what}"), u32::MAX as u64)?;
        let kind = cur.expect(&format!("'out' or 'in' for {what}"))?;
        let is_out = match kind.text {
            b"out" => true,
            b"in" => false,
            _ => {
                return Err(cur.err_at(
                    &kind,
                    format!("expected 'out' or 'in' for {what}, found {}", kind.show()),
                ));
            }
        };
        let mut pts: Vec<Point> = Vec::new();
        for v in 0..k {
            let x = cur.float(&format!("x of vertex {v} of {what}"))?;
            let y = cur.float(&format!("y of vertex {v} of {what}"))?;
            pts.push([x, y]);
        }
        let mut raw = Vec::with_capacity(pts.len());
        for _ in 0..k {
            cur.skip_ws();
            let t = Tok {
                text: b"",
                line: cur.line,
                col: cur.col,
            };
            let idx = cur.uint(
                &format!("a vertex index 1..{k} in the order line of {what}"),
                u32::MAX as u64,
            )?;
            if idx == 0 || idx > k {
                return Err(cur.err_at(
                    &t,
                    format!(
                        "expected a vertex index 1..{k} in the order line of {what}, found {idx}"
                    ),
                ));
            }
            raw.push(pts[idx as usize - 1]);
        }
        let ring = clean_ring(&raw).map_err(|m| ring_err(&cur, &at, &what, m))?;
        if is_out {
            if outer.is_some() {
                return Err(cur.err_at(
                    &at,
                    format!("expected at most one 'out' chain, found a second one ({what})"),
                ));
            }
            outer = Some((ring, at));
        } else {
            holes.push(ring);
        }
    }
    if let Some(t) = cur.next() {
        return Err(cur.err_at(
            &t,
            format!("expected end of file after {n} chains, found {}", t.show()),
        ));
    }
    if n == 0 {
        return Err(cur.err_here("expected at least one chain, found 0"));
    }
    Ok(match outer {
        Some((o, _)) => PolygonMap {
            boundary: Some(Polygon { outer: o, holes }),
            obstacles: vec![],
        },
        None => PolygonMap {
            boundary: None,
            obstacles: holes
                .into_iter()
                .map(|h| Polygon {
                    outer: h,
                    holes: vec![],
                })
                .collect(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyanya_square_with_obstacle() {
        let pm = parse_polyanya(
            "s.poly",
            b"poly\n1\n2\n4 0 0 10 0 10 10 0 10\n3 2 2 4 2 3 4\n",
        )
        .unwrap();
        assert_eq!(pm.boundary.unwrap().outer.len(), 4);
        assert_eq!(pm.obstacles.len(), 1);
    }

    #[test]
    fn polyanya_errors() {
        let e = parse_polyanya("s.poly", b"poly\n1\n1\n4 0 0 10 0 NaN 10 0 10\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.poly:4:12: expected x of vertex 2 of polygon 0 (the boundary) as a finite number, found 'NaN'"
        );
        let e = parse_polyanya("s.poly", b"poly\n1\n1\n4 0 0 10 10 10 0 0 10\n").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.poly:4:1: polygon 0 (the boundary): self-intersecting ring"),
            "{e}"
        );
        let e = parse_polyanya("s.poly", b"poly\n1\n1\n3 0 0 1 1 0 0\n").unwrap_err();
        assert!(e.to_string().contains("open or degenerate ring"), "{e}");
        let e = parse_polyanya("s.poly", b"poly\n1\n2\n3 0 0 1 0 0 1\n").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.poly:5:1: expected the vertex count of polygon 1"),
            "{e}"
        );
    }

    #[test]
    fn acd2d_order_line_is_used() {
        let src = b"2\n4 out\n0 0\n10 10\n10 0\n0 10\n1 3 2 4\n3 in\n2 2\n4 2\n3 4\n1 2 3\n";
        let pm = parse_acd2d("h.poly", src).unwrap();
        let b = pm.boundary.unwrap();
        assert_eq!(
            b.outer,
            vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]
        );
        assert_eq!(b.holes.len(), 1);
    }
}

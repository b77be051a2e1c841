//! earcut test fixtures: a JSON array of rings `[[[x, y], ...], ...]`.
//!
//! Ring 0 is the outer boundary of the region (free space is inside it);
//! rings 1.. are holes in it, which we treat as obstacles. (For the
//! `water*.json` fixtures the free space is the water and the holes are
//! islands.) Errors name the ring. Unlike every other format, rings may
//! cross themselves: the fixtures are triangulation stress tests and some
//! (`water-huge.json`) have small deliberate self-intersections; such a ring
//! is filled by the even–odd rule, and holes with fewer than 3 distinct
//! vertices (128 of them there) are skipped, since they enclose nothing.
//! Non-finite coordinates, and an outer ring with fewer than 3 distinct
//! vertices, are still errors.
use super::geojson::{Ctx, points, ring_with};
use crate::error::ReadError;
use crate::map::{Polygon, PolygonMap};
use crate::raster::clean_ring_with;

/// Parses an earcut ring array.
pub fn parse(name: &str, bytes: &[u8]) -> Result<PolygonMap, ReadError> {
    let cx = Ctx { name, bytes };
    let v = super::json::parse(name, bytes)?;
    let rings = v.as_array().ok_or_else(|| {
        cx.err(
            &v,
            "top level",
            "expected an array of rings [[[x, y], ...], ...]",
        )
    })?;
    if rings.is_empty() {
        return Err(cx.err(
            &v,
            "top level",
            "expected at least one ring (the outer boundary), found none",
        ));
    }
    let outer = ring_with(cx, "ring 0 (outer boundary)", &rings[0], true)?;
    let mut holes = Vec::new();
    for (k, r) in rings[1..].iter().enumerate() {
        let place = format!("ring {} (hole)", k + 1);
        let pts = points(cx, &place, r)?;
        let finite = pts.iter().all(|p| p[0].is_finite() && p[1].is_finite());
        match clean_ring_with(&pts, true) {
            Ok(ring) => holes.push(ring),
            // With crossings allowed, a finite ring fails only when it
            // encloses nothing: skip it.
            Err(_) if finite => {}
            Err(m) => return Err(cx.err(r, &place, m)),
        }
    }
    Ok(PolygonMap {
        boundary: Some(Polygon { outer, holes }),
        obstacles: vec![],
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn outer_and_hole() {
        let pm =
            super::parse("w.json", b"[[[0,0],[8,0],[8,8],[0,8]],[[2,2],[4,2],[4,4]]]").unwrap();
        assert_eq!(pm.boundary.unwrap().holes.len(), 1);
        let e = super::parse("w.json", b"[[[0,0],[8,0]]]")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("w.json:1:2: ring 0 (outer boundary): open or degenerate ring"),
            "{e}"
        );
    }
}

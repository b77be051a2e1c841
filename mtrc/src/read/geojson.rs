//! GeoJSON polygon maps.
//!
//! Accepted: a `FeatureCollection`, a single `Feature`, or a bare `Polygon` /
//! `MultiPolygon` geometry. A map needs a boundary feature: without one it
//! is refused (the message names `"properties": {"role": "boundary"}`)
//! unless [`Boundary::Bbox`] asks for the obstacles' box grown by a margin,
//! which the command line accepts with a `warning:`. Every polygon is an obstacle (its holes are free
//! again), except a feature whose `properties.role` is `"boundary"`: that
//! one polygon (with holes, which are obstacles) is the outer boundary, and
//! free space is inside it. At most one boundary. `properties.role` may also
//! be `"obstacle"`; any other value, and any geometry other than Polygon or
//! MultiPolygon, is an error. Coordinates are `[x, y]` (a third value is
//! ignored), in world units, `y` as in the file. Rings may be closed
//! (GeoJSON style) or not. Every error gives the line and column of the
//! offending JSON value (parsed by our own `read/json.rs`, which keeps positions);
//! geometry errors also name the feature, polygon and ring.
use super::json::{J, Node, err_at};
use crate::error::ReadError;
use crate::map::{Point, Polygon, PolygonMap};
use crate::raster::clean_ring_with;
use crate::read::Boundary;

/// Where we are: the file, its bytes (for line:col) and the place named in messages.
#[derive(Clone, Copy)]
pub(crate) struct Ctx<'a> {
    pub name: &'a str,
    pub bytes: &'a [u8],
}

impl Ctx<'_> {
    /// An error at `node`, prefixed by the place (`feature 3, ring 1`).
    pub fn err(&self, node: &Node, place: &str, msg: impl core::fmt::Display) -> ReadError {
        err_at(self.name, self.bytes, node.pos, format!("{place}: {msg}"))
    }
}

/// Reads the positions `[[x, y], ...]` of a ring, unchecked.
pub(crate) fn points(cx: Ctx<'_>, place: &str, v: &Node) -> Result<Vec<Point>, ReadError> {
    let arr = v.as_array().ok_or_else(|| {
        cx.err(
            v,
            place,
            format!("expected an array of [x, y] positions, found {}", v.kind()),
        )
    })?;
    let mut out = Vec::with_capacity(arr.len());
    for (i, p) in arr.iter().enumerate() {
        let xy = p
            .as_array()
            .filter(|a| a.len() >= 2)
            .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]));
        match xy {
            Some(xy) => out.push(xy),
            None => return Err(cx.err(p, place, format!("position {i}: expected [x, y] numbers"))),
        }
    }
    Ok(out)
}

/// A checked ring (see [`crate::raster::clean_ring_with`]); errors point at the ring.
pub(crate) fn ring_with(
    cx: Ctx<'_>,
    place: &str,
    v: &Node,
    allow_crossings: bool,
) -> Result<Vec<Point>, ReadError> {
    clean_ring_with(&points(cx, place, v)?, allow_crossings).map_err(|m| cx.err(v, place, m))
}

fn polygon(cx: Ctx<'_>, place: &str, v: &Node) -> Result<Polygon, ReadError> {
    let rings = v
        .as_array()
        .ok_or_else(|| cx.err(v, place, "expected an array of rings"))?;
    if rings.is_empty() {
        return Err(cx.err(v, place, "expected at least one ring, found none"));
    }
    let outer = ring_with(cx, &format!("{place}, ring 0"), &rings[0], false)?;
    let holes = rings[1..]
        .iter()
        .enumerate()
        .map(|(k, r)| ring_with(cx, &format!("{place}, ring {}", k + 1), r, false))
        .collect::<Result<_, _>>()?;
    Ok(Polygon { outer, holes })
}

fn geometry(cx: Ctx<'_>, place: &str, g: &Node) -> Result<Vec<Polygon>, ReadError> {
    let ty = g.get("type").and_then(Node::as_str).unwrap_or("");
    match (ty, g.get("coordinates")) {
        ("Polygon", Some(c)) => Ok(vec![polygon(cx, place, c)?]),
        ("MultiPolygon", Some(c)) => {
            let parts = c
                .as_array()
                .ok_or_else(|| cx.err(c, place, "expected an array of polygons"))?;
            parts
                .iter()
                .enumerate()
                .map(|(j, p)| polygon(cx, &format!("{place}, polygon {j}"), p))
                .collect()
        }
        ("Polygon" | "MultiPolygon", None) => Err(cx.err(g, place, "expected 'coordinates'")),
        _ => {
            let found = g
                .get("type")
                .map(Node::kind)
                .unwrap_or_else(|| "none".into());
            Err(cx.err(
                g,
                place,
                format!("expected a Polygon or MultiPolygon geometry, found type {found}"),
            ))
        }
    }
}

/// The message for a map without a boundary feature.
const NO_BOUNDARY: &str = "expected a boundary feature: add a Polygon feature with \"properties\": {\"role\": \"boundary\"} around the free space, or pass --boundary bbox to bound the map by the obstacles' box plus a margin";

/// Parses a GeoJSON polygon map.
pub fn parse(name: &str, bytes: &[u8], boundary: Boundary) -> Result<PolygonMap, ReadError> {
    let cx = Ctx { name, bytes };
    let v = super::json::parse(name, bytes)?;
    let ty = v.get("type").and_then(Node::as_str).unwrap_or("");
    let features: Vec<&Node> = match ty {
        "FeatureCollection" => v
            .get("features")
            .and_then(Node::as_array)
            .ok_or_else(|| cx.err(&v, "FeatureCollection", "expected a 'features' array"))?
            .iter()
            .collect(),
        "Feature" => vec![&v],
        "Polygon" | "MultiPolygon" => {
            let obstacles = geometry(cx, "geometry", &v)?;
            if boundary == Boundary::Required {
                return Err(cx.err(&v, "top level", NO_BOUNDARY));
            }
            return Ok(PolygonMap {
                boundary: None,
                obstacles,
            });
        }
        _ => {
            return Err(cx.err(
                &v,
                "top level",
                "expected a GeoJSON object of type FeatureCollection, Feature, Polygon or MultiPolygon",
            ));
        }
    };
    let mut pm = PolygonMap::default();
    for (i, f) in features.iter().enumerate() {
        let place = format!("feature {i}");
        if f.get("type").and_then(Node::as_str) != Some("Feature") {
            return Err(cx.err(f, &place, "expected an object of type Feature"));
        }
        let role = match f.get("properties").and_then(|p| p.get("role")) {
            None => "obstacle",
            Some(Node { v: J::Null, .. }) => "obstacle",
            Some(Node { v: J::Str(s), .. }) if s == "boundary" || s == "obstacle" => s.as_str(),
            Some(other) => {
                return Err(cx.err(
                    other,
                    &place,
                    format!(
                        "expected role \"boundary\" or \"obstacle\", found {}",
                        other.kind()
                    ),
                ));
            }
        };
        let g = f
            .get("geometry")
            .ok_or_else(|| cx.err(f, &place, "expected a 'geometry'"))?;
        let polys = geometry(cx, &place, g)?;
        if role == "boundary" {
            if pm.boundary.is_some() {
                return Err(cx.err(
                    f,
                    &place,
                    "expected one boundary feature, found a second one",
                ));
            }
            let mut it = polys.into_iter();
            match (it.next(), it.next()) {
                (Some(p), None) => pm.boundary = Some(p),
                _ => return Err(cx.err(g, &place, "expected the boundary to be a single polygon")),
            }
        } else {
            pm.obstacles.extend(polys);
        }
    }
    if pm.boundary.is_none() && pm.obstacles.is_empty() {
        return Err(cx.err(
            &v,
            "top level",
            "expected at least one polygon feature, found none",
        ));
    }
    if pm.boundary.is_none() && boundary == Boundary::Required {
        return Err(cx.err(&v, "top level", NO_BOUNDARY));
    }
    Ok(pm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_and_obstacles() {
        let src = br#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{"role":"boundary"},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,10],[0,10],[0,0]]]}},
          {"type":"Feature","properties":{},"geometry":{"type":"MultiPolygon","coordinates":[[[[1,1],[2,1],[2,2],[1,1]]],[[[5,5],[7,5],[7,7],[5,7]],[[5.5,5.5],[6.5,5.5],[6,6.5]]]]}}]}"#;
        let pm = parse("g.geojson", src, Boundary::Required).unwrap();
        assert_eq!(pm.boundary.as_ref().unwrap().outer.len(), 4);
        assert_eq!(pm.obstacles.len(), 2);
        assert_eq!(pm.obstacles[1].holes.len(), 1);
    }

    #[test]
    fn errors_name_line_column_feature_and_ring() {
        let src = b"{\"type\":\"Feature\",\"properties\":null,\n \"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[[0,0],[1,1],[1,0],[0,1]]]}}";
        let e = parse("g.geojson", src, Boundary::Bbox)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.geojson:2:46: feature 0, ring 0: self-intersecting ring"),
            "{e}"
        );
        let e = parse("g.geojson", b"{\"type\":\n  \"Feature\",,}", Boundary::Bbox)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.geojson:2:13: expected a member name in quotes"),
            "{e}"
        );
    }

    #[test]
    fn a_map_without_boundary_is_refused_unless_bbox_is_asked_for() {
        let src = br#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[1,1],[2,1],[2,2],[1,1]]]}}]}"#;
        let e = parse("g.geojson", src, Boundary::Required)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.geojson:1:1: top level: expected a boundary feature"),
            "{e}"
        );
        assert!(
            e.contains(r#""role": "boundary""#) && e.contains("--boundary bbox"),
            "{e}"
        );
        let pm = parse("g.geojson", src, Boundary::Bbox).unwrap();
        assert!(pm.boundary.is_none());
        assert_eq!(pm.obstacles.len(), 1);
        let bare = br#"{"type":"Polygon","coordinates":[[[1,1],[2,1],[2,2],[1,1]]]}"#;
        assert!(parse("g.geojson", bare, Boundary::Required).is_err());
        assert!(parse("g.geojson", bare, Boundary::Bbox).is_ok());
    }
}

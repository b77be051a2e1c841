//! GeoJSON polygon maps.
//!
//! Accepted: a `FeatureCollection`, a single `Feature`, or a bare `Polygon` /
//! `MultiPolygon` geometry. Every polygon is an obstacle (its holes are free
//! again), except a feature whose `properties.role` is `"boundary"`: that
//! one polygon (with holes, which are obstacles) is the outer boundary, and
//! free space is inside it. At most one boundary. `properties.role` may also
//! be `"obstacle"`; any other value, and any geometry other than Polygon or
//! MultiPolygon, is an error. Coordinates are `[x, y]` (a third value is
//! ignored), in world units, `y` as in the file. Rings may be closed
//! (GeoJSON style) or not. JSON syntax errors give line and column; errors in
//! the geometry name the feature, polygon and ring.
use crate::error::ReadError;
use crate::map::{Point, Polygon, PolygonMap};
use crate::raster::clean_ring_with;
use serde_json::Value;

/// Parses JSON, turning syntax errors into positioned [`ReadError`]s.
pub(crate) fn parse_json(name: &str, bytes: &[u8]) -> Result<Value, ReadError> {
    serde_json::from_slice(bytes).map_err(|e| {
        let msg = format!("expected valid JSON: {e}");
        // serde_json appends " at line L column C"; keep only the reason.
        let msg = match msg.rfind(" at line ") {
            Some(i) => msg[..i].to_string(),
            None => msg,
        };
        ReadError::at(name, e.line().max(1) as u32, e.column().max(1) as u32, msg)
    })
}

/// Reads a ring `[[x, y], ...]`.
pub(crate) fn ring(name: &str, place: &str, v: &Value) -> Result<Vec<Point>, ReadError> {
    ring_with(name, place, v, false)
}

/// [`ring`], optionally tolerating crossing edges (see [`crate::raster::clean_ring_with`]).
pub(crate) fn ring_with(
    name: &str,
    place: &str,
    v: &Value,
    allow_crossings: bool,
) -> Result<Vec<Point>, ReadError> {
    clean_ring_with(&points(name, place, v)?, allow_crossings)
        .map_err(|m| ReadError::inn(name, place, m))
}

/// Reads the positions `[[x, y], ...]` of a ring, unchecked.
pub(crate) fn points(name: &str, place: &str, v: &Value) -> Result<Vec<Point>, ReadError> {
    let arr = v
        .as_array()
        .ok_or_else(|| ReadError::inn(name, place, "expected an array of [x, y] positions"))?;
    let mut out = Vec::with_capacity(arr.len());
    for (i, p) in arr.iter().enumerate() {
        let xy = p
            .as_array()
            .filter(|a| a.len() >= 2)
            .and_then(|a| Some([a[0].as_f64()?, a[1].as_f64()?]));
        match xy {
            Some(xy) => out.push(xy),
            None => {
                return Err(ReadError::inn(
                    name,
                    place,
                    format!("position {i}: expected [x, y] numbers, found {p}"),
                ));
            }
        }
    }
    Ok(out)
}

fn polygon(name: &str, place: &str, v: &Value) -> Result<Polygon, ReadError> {
    let rings = v
        .as_array()
        .ok_or_else(|| ReadError::inn(name, place, "expected an array of rings"))?;
    if rings.is_empty() {
        return Err(ReadError::inn(
            name,
            place,
            "expected at least one ring, found none",
        ));
    }
    let outer = ring(name, &format!("{place}, ring 0"), &rings[0])?;
    let holes = rings[1..]
        .iter()
        .enumerate()
        .map(|(k, r)| ring(name, &format!("{place}, ring {}", k + 1), r))
        .collect::<Result<_, _>>()?;
    Ok(Polygon { outer, holes })
}

fn geometry(name: &str, place: &str, g: &Value) -> Result<Vec<Polygon>, ReadError> {
    let ty = g.get("type").and_then(Value::as_str).unwrap_or("");
    let coords = g.get("coordinates");
    match (ty, coords) {
        ("Polygon", Some(c)) => Ok(vec![polygon(name, place, c)?]),
        ("MultiPolygon", Some(c)) => {
            let parts = c
                .as_array()
                .ok_or_else(|| ReadError::inn(name, place, "expected an array of polygons"))?;
            parts
                .iter()
                .enumerate()
                .map(|(j, p)| polygon(name, &format!("{place}, polygon {j}"), p))
                .collect()
        }
        ("Polygon" | "MultiPolygon", None) => {
            Err(ReadError::inn(name, place, "expected 'coordinates'"))
        }
        _ => Err(ReadError::inn(
            name,
            place,
            format!(
                "expected a Polygon or MultiPolygon geometry, found type {}",
                g.get("type").unwrap_or(&Value::Null)
            ),
        )),
    }
}

/// Parses a GeoJSON polygon map.
pub fn parse(name: &str, bytes: &[u8]) -> Result<PolygonMap, ReadError> {
    let v = parse_json(name, bytes)?;
    let ty = v.get("type").and_then(Value::as_str).unwrap_or("");
    let features: Vec<&Value> = match ty {
        "FeatureCollection" => v
            .get("features")
            .and_then(Value::as_array)
            .ok_or_else(|| {
                ReadError::inn(name, "FeatureCollection", "expected a 'features' array")
            })?
            .iter()
            .collect(),
        "Feature" => vec![&v],
        "Polygon" | "MultiPolygon" => {
            let obstacles = geometry(name, "geometry", &v)?;
            return Ok(PolygonMap {
                boundary: None,
                obstacles,
            });
        }
        _ => {
            return Err(ReadError::inn(
                name,
                "top level",
                "expected a GeoJSON object of type FeatureCollection, Feature, Polygon or MultiPolygon",
            ));
        }
    };
    let mut pm = PolygonMap::default();
    for (i, f) in features.iter().enumerate() {
        let place = format!("feature {i}");
        if f.get("type").and_then(Value::as_str) != Some("Feature") {
            return Err(ReadError::inn(
                name,
                &place,
                "expected an object of type Feature",
            ));
        }
        let role = match f.get("properties").and_then(|p| p.get("role")) {
            None | Some(Value::Null) => "obstacle",
            Some(Value::String(s)) if s == "boundary" || s == "obstacle" => s.as_str(),
            Some(other) => {
                return Err(ReadError::inn(
                    name,
                    &place,
                    format!("expected role \"boundary\" or \"obstacle\", found {other}"),
                ));
            }
        };
        let g = f
            .get("geometry")
            .ok_or_else(|| ReadError::inn(name, &place, "expected a 'geometry'"))?;
        let polys = geometry(name, &place, g)?;
        if role == "boundary" {
            if pm.boundary.is_some() {
                return Err(ReadError::inn(
                    name,
                    &place,
                    "expected one boundary feature, found a second one",
                ));
            }
            let mut it = polys.into_iter();
            match (it.next(), it.next()) {
                (Some(p), None) => pm.boundary = Some(p),
                _ => {
                    return Err(ReadError::inn(
                        name,
                        &place,
                        "expected the boundary to be a single polygon",
                    ));
                }
            }
        } else {
            pm.obstacles.extend(polys);
        }
    }
    if pm.boundary.is_none() && pm.obstacles.is_empty() {
        return Err(ReadError::inn(
            name,
            "top level",
            "expected at least one polygon feature, found none",
        ));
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
        let pm = parse("g.geojson", src).unwrap();
        assert_eq!(pm.boundary.as_ref().unwrap().outer.len(), 4);
        assert_eq!(pm.obstacles.len(), 2);
        assert_eq!(pm.obstacles[1].holes.len(), 1);
    }

    #[test]
    fn errors_name_feature_and_ring() {
        let src = br#"{"type":"Feature","properties":null,"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,1],[1,0],[0,1]]]}}"#;
        let e = parse("g.geojson", src).unwrap_err().to_string();
        assert!(
            e.starts_with("g.geojson: feature 0, ring 0: self-intersecting ring"),
            "{e}"
        );
        let e = parse("g.geojson", b"{\"type\":\n  \"Feature\",,}")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("g.geojson:2:13: expected valid JSON"), "{e}");
    }
}

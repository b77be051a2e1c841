//! Tile layer data as Tiled stores it: text in, global tile ids out.
//!
//! Encodings (Tiled's map format reference): `csv` (decimal ids separated
//! by commas, whitespace allowed), `base64` of little-endian `u32` ids,
//! optionally compressed with `zlib`, `gzip` or `zstd`. The decoded id
//! count must equal the layer's or chunk's `width·height`; the caller checks
//! that. Decompression stops after `max_bytes`, so a small file cannot
//! expand into an unbounded allocation.
use std::io::Read;

/// Decodes standard base64 (RFC 4648 §4, `=` padding optional), ignoring
/// ASCII whitespace. `Err` gives the offset in `text` of the first
/// offending byte and a message.
pub(crate) fn base64(text: &[u8]) -> Result<Vec<u8>, (usize, String)> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut nbits) = (0u32, 0u32);
    let mut pad = 0usize;
    for (i, &c) in text.iter().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            b'=' => {
                pad += 1;
                continue;
            }
            c if c.is_ascii_whitespace() => continue,
            _ => {
                let shown = if c.is_ascii_graphic() {
                    format!("'{}'", c as char)
                } else {
                    format!("byte 0x{c:02x}")
                };
                return Err((i, format!("expected a base64 character, found {shown}")));
            }
        };
        if pad > 0 {
            return Err((
                i,
                "expected the end of the base64 data after '=' padding".into(),
            ));
        }
        acc = (acc << 6) | v as u32;
        nbits += 6;
        if nbits >= 8 {
            nbits -= 8;
            out.push((acc >> nbits) as u8);
            acc &= (1 << nbits) - 1;
        }
    }
    if nbits >= 6 || pad > 2 {
        return Err((
            text.len(),
            "expected a whole base64 group at the end, found a truncated one".into(),
        ));
    }
    Ok(out)
}

/// Decompresses `bytes` (`None` = not compressed), at most `max_bytes` out.
pub(crate) fn decompress(
    bytes: Vec<u8>,
    compression: Option<&str>,
    max_bytes: usize,
) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let limit = max_bytes as u64 + 1;
    let r = match compression {
        None | Some("") => return Ok(bytes),
        Some("zlib") => flate2::read::ZlibDecoder::new(&bytes[..])
            .take(limit)
            .read_to_end(&mut out),
        Some("gzip") => flate2::read::MultiGzDecoder::new(&bytes[..])
            .take(limit)
            .read_to_end(&mut out),
        Some("zstd") => match ruzstd::decoding::StreamingDecoder::new(&bytes[..]) {
            Ok(d) => d.take(limit).read_to_end(&mut out),
            Err(e) => return Err(format!("expected valid zstd data: {e}")),
        },
        Some(other) => {
            return Err(format!(
                "expected compression zlib, gzip or zstd (or none), found {other:?}"
            ));
        }
    };
    let name = compression.unwrap_or_default();
    r.map_err(|e| format!("expected valid {name} data: {e}"))?;
    if out.len() > max_bytes {
        return Err(format!(
            "expected at most {max_bytes} bytes (the layer size) from the {name} data, found more"
        ));
    }
    Ok(out)
}

/// Little-endian `u32` ids from decoded bytes.
pub(crate) fn le_u32s(bytes: &[u8]) -> Result<Vec<u32>, String> {
    if !bytes.len().is_multiple_of(4) {
        return Err(format!(
            "expected a whole number of 4-byte tile ids, found {} bytes",
            bytes.len()
        ));
    }
    Ok(bytes
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect())
}

/// Comma-separated decimal ids. `Err` gives the byte offset in `text` and a message.
pub(crate) fn csv(text: &str) -> Result<Vec<u32>, (usize, String)> {
    let mut out = Vec::new();
    let mut off = 0usize;
    let body = text.trim_end();
    if body.trim().is_empty() {
        return Ok(out);
    }
    for part in body.split(',') {
        let t = part.trim();
        let lead = part.len() - part.trim_start().len();
        match t.parse::<u32>() {
            Ok(v) => out.push(v),
            Err(_) => {
                return Err((
                    off + lead,
                    format!("expected a tile id (an integer 0..2^32), found {t:?}"),
                ));
            }
        }
        off += part.len() + 1;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_rfc4648_vectors() {
        // RFC 4648 §10 test vectors.
        for (plain, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(enc.as_bytes()).unwrap(), plain.as_bytes(), "{enc}");
        }
        assert_eq!(base64(b"  Zm9v\n YmFy \n").unwrap(), b"foobar");
        assert_eq!(base64(b"Zm9v!").unwrap_err().0, 4);
        assert!(base64(b"Zg==Zg").is_err());
        assert!(base64(b"Z").is_err());
    }

    #[test]
    fn decompression_round_trips_and_is_bounded() {
        use std::io::Write;
        let plain: Vec<u8> = (0..4000u32).flat_map(|i| (i % 7).to_le_bytes()).collect();
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&plain).unwrap();
        let z = z.finish().unwrap();
        assert_eq!(
            decompress(z.clone(), Some("zlib"), plain.len()).unwrap(),
            plain
        );
        assert!(
            decompress(z, Some("zlib"), plain.len() - 1)
                .unwrap_err()
                .contains("expected at most")
        );
        let mut g = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        g.write_all(&plain).unwrap();
        assert_eq!(
            decompress(g.finish().unwrap(), Some("gzip"), plain.len()).unwrap(),
            plain
        );
        assert!(decompress(vec![1, 2, 3], Some("zlib"), 100).is_err());
        assert!(decompress(vec![1, 2, 3], Some("zstd"), 100).is_err());
        assert!(decompress(vec![1, 2, 3], Some("lz4"), 100).is_err());
    }

    #[test]
    fn csv_ids_and_errors() {
        assert_eq!(csv("1,2,\n3 , 4\n").unwrap(), vec![1, 2, 3, 4]);
        assert_eq!(csv("\n").unwrap(), Vec::<u32>::new());
        let (off, msg) = csv("1,2,x,4").unwrap_err();
        assert_eq!(off, 4);
        assert!(msg.contains("\"x\""), "{msg}");
    }
}

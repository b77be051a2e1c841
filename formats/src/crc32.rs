//! CRC-32/ISO-HDLC (the zlib / PNG / Ethernet CRC: reflected polynomial
//! `0xEDB88320`, initial value and final XOR `0xFFFFFFFF`), table-driven with
//! a table built at compile time. `crc32(b"123456789") == 0xCBF43926`.

const TABLE: [u32; 256] = make_table();

#[allow(clippy::indexing_slicing, clippy::arithmetic_side_effects)] // const evaluation: any fault is a compile error
const fn make_table() -> [u32; 256] {
    let mut t = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
}

/// Continues a CRC: `update(update(!0, a), b)` then `!` equals `crc32(a ++ b)`.
#[inline]
pub fn update(mut crc: u32, bytes: &[u8]) -> u32 {
    for &b in bytes {
        // `(crc ^ b) & 0xFF` is < 256, so `get` always succeeds.
        let idx = usize::from((crc as u8) ^ b);
        crc = TABLE.get(idx).copied().unwrap_or(0) ^ (crc >> 8);
    }
    crc
}

/// CRC-32/ISO-HDLC of `bytes`.
#[inline]
pub fn crc32(bytes: &[u8]) -> u32 {
    !update(!0, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
        assert_eq!(!update(update(!0, b"1234"), b"56789"), 0xCBF4_3926);
    }
    /// Independent bitwise implementation as the oracle.
    #[test]
    fn matches_bitwise() {
        let data: [u8; 300] = core::array::from_fn(|i| (i * 7 + 3) as u8);
        let mut c = !0u32;
        for &b in &data {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        assert_eq!(crc32(&data), !c);
    }
}

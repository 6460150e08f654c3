//! Compact binary encoding of the logged columns embedded in `replay.html`.
//!
//! Every column is packed as little-endian IEEE-754 values and then
//! base64-encoded (standard alphabet, `=` padding):
//!
//! * time `t` as **float64**, so long runs keep exact sample times;
//! * every other column as **float32**, interleaved per frame
//!   (`x0 y0 z0 x1 y1 z1 …` for positions, `qw qx qy qz …` for attitudes,
//!   `ω1 ω2 ω3 ω4 …` for rotor speeds). A desired position that does
//!   not exist at a sample (an attitude schedule flies) is NaN in all three
//!   components.
//!
//! Precision: a float32 round trip keeps a relative error of at most 2⁻²⁴
//! (≈ 6·10⁻⁸) for every value in the normal float32 range, i.e. 0.6 µm at
//! 10 m, 6 µm at 100 m, 0.03 mrad/s at 500 rad/s; values below ≈ 1.2·10⁻³⁸
//! in magnitude are flushed towards zero by at most that amount. The
//! renderer decodes with a `DataView` in little-endian order, so the
//! result does not depend on the browser's byte order.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Base64-encodes `bytes` with the standard alphabet and `=` padding.
pub fn base64_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let sextet = |shift: u32| char::from(ALPHABET[((n >> shift) & 0x3f) as usize]);
        out.push(sextet(18));
        out.push(sextet(12));
        out.push(if chunk.len() > 1 { sextet(6) } else { '=' });
        out.push(if chunk.len() > 2 { sextet(0) } else { '=' });
    }
    out
}

/// Decodes standard base64 (the inverse of [`base64_encode`]).
///
/// Returns `None` on a character outside the alphabet or a bad length.
pub fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    if !bytes.len().is_multiple_of(4) {
        return None;
    }
    let value = |c: u8| ALPHABET.iter().position(|&a| a == c).map(|v| v as u32);
    let mut out = Vec::with_capacity(bytes.len() / 4 * 3);
    for quad in bytes.chunks(4) {
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 {
            return None;
        }
        let mut n = 0u32;
        for (i, &c) in quad.iter().enumerate() {
            let v = if i >= 4 - pad { 0 } else { value(c)? };
            n = (n << 6) | v;
        }
        let decoded = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&decoded[..3 - pad]);
    }
    Some(out)
}

/// Packs `values` as little-endian float64 and base64-encodes them.
pub fn encode_f64(values: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values.into_iter().flat_map(f64::to_le_bytes).collect();
    base64_encode(&bytes)
}

/// Packs `values` as little-endian float32 (round to nearest) and
/// base64-encodes them.
pub fn encode_f32(values: impl IntoIterator<Item = f64>) -> String {
    let bytes: Vec<u8> = values
        .into_iter()
        .flat_map(|v| (v as f32).to_le_bytes())
        .collect();
    base64_encode(&bytes)
}

/// Packs fixed-size rows (e.g. `[x, y, z]`) interleaved as float32.
pub fn encode_rows_f32<const N: usize>(rows: &[[f64; N]]) -> String {
    encode_f32(rows.iter().flat_map(|r| r.iter().copied()))
}

/// Decodes a float64 column written by [`encode_f64`].
pub fn decode_f64(text: &str) -> Option<Vec<f64>> {
    let bytes = base64_decode(text)?;
    if !bytes.len().is_multiple_of(8) {
        return None;
    }
    Some(
        bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunk of 8")))
            .collect(),
    )
}

/// Decodes a float32 column written by [`encode_f32`], widened to f64.
pub fn decode_f32(text: &str) -> Option<Vec<f64>> {
    let bytes = base64_decode(text)?;
    if !bytes.len().is_multiple_of(4) {
        return None;
    }
    Some(
        bytes
            .chunks_exact(4)
            .map(|c| f64::from(f32::from_le_bytes(c.try_into().expect("chunk of 4"))))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_known_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64_encode(plain.as_bytes()), encoded);
            assert_eq!(base64_decode(encoded).unwrap(), plain.as_bytes());
        }
        assert!(base64_decode("abc").is_none());
        assert!(base64_decode("ab!d").is_none());
    }

    #[test]
    fn f64_round_trip_is_exact() {
        let v = vec![0.0, 0.01, 1.0 / 3.0, 59.99, 1e-300, -7.25e12];
        assert_eq!(decode_f64(&encode_f64(v.iter().copied())).unwrap(), v);
    }

    #[test]
    fn f32_round_trip_within_documented_precision() {
        let mut v = Vec::new();
        for i in 0..2000 {
            let x = (i as f64 * 0.7311).sin() * 10f64.powi(i % 7 - 2);
            v.push(x);
        }
        let back = decode_f32(&encode_f32(v.iter().copied())).unwrap();
        assert_eq!(back.len(), v.len());
        for (a, b) in v.iter().zip(&back) {
            let tol = a.abs() * 2f64.powi(-24) + 1e-38;
            assert!((a - b).abs() <= tol, "{a} -> {b}");
        }
    }
}

//! How the samples travel inside the page: compact, and every sample kept.
//!
//! Each channel (time, q1..qn, qd1.., qdd1.., jerk1.., tcp_x, tcp_y, tcp_z) is quantized to
//! `QUANTUM_STEPS` steps of its own range, `k_i = round((x_i - base) / quantum)` with
//! `base = min x` and `quantum = (max x - min x) / QUANTUM_STEPS` (1 for a constant channel),
//! so the value the page reads back, `base + k_i quantum`, is within `quantum / 2` of the
//! sample (a relative error of 3e-8 of the channel's range, the precision of a 32-bit float).
//! The integers are stored as second differences `d_i = k_i - 2 k_(i-1) + k_(i-2)` (smooth
//! motion makes them small), zigzag-mapped to unsigned, split into four byte planes (all low
//! bytes of a channel, then the next...), the channels one after the other, and the whole is
//! compressed with zlib and written in base64. The page inflates it with the browser's own
//! `DecompressionStream`.
//!
//! A 10-minute, 6-joint trajectory at 2 ms (300 001 samples, 28 channels) takes a few MB
//! instead of the 47 MB of its 64-bit floats.

use flate2::write::ZlibEncoder;
use flate2::Compression;
use serde::Serialize;
use std::io::Write;

/// Steps of a channel's range (2^24, the mantissa of a 32-bit float).
pub const QUANTUM_STEPS: f64 = 16_777_216.0;

/// A channel's header: the page rebuilds `base + k quantum`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelHeader {
    /// `time`, `q1`, ..., `tcp_z`.
    pub name: String,
    /// Lowest value.
    pub base: f64,
    /// Step.
    pub quantum: f64,
}

/// A column of a row-major array: `data[offset + i * stride]` for sample `i`.
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// The array.
    pub data: &'a [f64],
    /// First element.
    pub offset: usize,
    /// Distance between samples.
    pub stride: usize,
}

impl Column<'_> {
    fn get(&self, i: usize) -> f64 {
        self.data[self.offset + i * self.stride]
    }
}

/// Encodes `n` samples of each named column; returns the headers and the zlib stream.
/// `tick` is called after each channel.
#[must_use]
pub fn encode(
    n: usize,
    columns: &[(String, Column<'_>)],
    tick: &mut dyn FnMut(),
) -> (Vec<ChannelHeader>, Vec<u8>) {
    let mut z = ZlibEncoder::new(Vec::new(), Compression::new(3));
    let mut headers = Vec::with_capacity(columns.len());
    let mut planes = vec![0u8; 4 * n];
    for (name, c) in columns {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            let v = c.get(i);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        let range = hi - lo;
        let quantum = if range > 0.0 && range.is_finite() {
            range / QUANTUM_STEPS
        } else {
            1.0
        };
        let base = if lo.is_finite() { lo } else { 0.0 };
        let (mut k1, mut k2) = (0i64, 0i64);
        for i in 0..n {
            let k = ((c.get(i) - base) / quantum).round() as i64;
            let d = k - 2 * k1 + k2;
            k2 = k1;
            k1 = k;
            // |d| <= 4 * 2^24, so the zigzag value fits 32 bits
            let u = ((d << 1) ^ (d >> 63)) as u32;
            planes[i] = u as u8;
            planes[n + i] = (u >> 8) as u8;
            planes[2 * n + i] = (u >> 16) as u8;
            planes[3 * n + i] = (u >> 24) as u8;
        }
        z.write_all(&planes).expect("writing to a Vec cannot fail");
        headers.push(ChannelHeader {
            name: name.clone(),
            base,
            quantum,
        });
        tick();
    }
    (headers, z.finish().expect("writing to a Vec cannot fail"))
}

/// zlib-compresses `bytes` (meshes).
#[must_use]
pub fn deflate(bytes: &[u8]) -> Vec<u8> {
    let mut z = ZlibEncoder::new(Vec::with_capacity(bytes.len() / 2), Compression::new(6));
    z.write_all(bytes).expect("writing to a Vec cannot fail");
    z.finish().expect("writing to a Vec cannot fail")
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with padding, appended to `out`.
pub fn base64_into(bytes: &[u8], out: &mut String) {
    out.reserve(bytes.len().div_ceil(3) * 4);
    let mut chunks = bytes.chunks_exact(3);
    for c in &mut chunks {
        let v = (u32::from(c[0]) << 16) | (u32::from(c[1]) << 8) | u32::from(c[2]);
        for s in [18, 12, 6, 0] {
            out.push(ALPHABET[((v >> s) & 63) as usize] as char);
        }
    }
    let r = chunks.remainder();
    if !r.is_empty() {
        let v = (u32::from(r[0]) << 16) | (r.get(1).map_or(0, |&b| u32::from(b)) << 8);
        out.push(ALPHABET[((v >> 18) & 63) as usize] as char);
        out.push(ALPHABET[((v >> 12) & 63) as usize] as char);
        out.push(if r.len() == 2 {
            ALPHABET[((v >> 6) & 63) as usize] as char
        } else {
            '='
        });
        out.push('=');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::read::ZlibDecoder;
    use std::io::Read;

    /// The decoder the page runs, written again here: every value comes back within
    /// quantum / 2.
    fn decode(n: usize, headers: &[ChannelHeader], z: &[u8]) -> Vec<Vec<f64>> {
        let mut raw = Vec::new();
        ZlibDecoder::new(z).read_to_end(&mut raw).unwrap();
        assert_eq!(raw.len(), 4 * n * headers.len());
        headers
            .iter()
            .enumerate()
            .map(|(c, h)| {
                let p = &raw[4 * n * c..4 * n * (c + 1)];
                let (mut k1, mut k2) = (0i64, 0i64);
                (0..n)
                    .map(|i| {
                        let u = u32::from(p[i])
                            | u32::from(p[n + i]) << 8
                            | u32::from(p[2 * n + i]) << 16
                            | u32::from(p[3 * n + i]) << 24;
                        let d = i64::from((u >> 1) as i32 ^ -((u & 1) as i32));
                        let k = d + 2 * k1 - k2;
                        k2 = k1;
                        k1 = k;
                        h.base + k as f64 * h.quantum
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn round_trip_within_half_a_quantum() {
        let n = 5001;
        // two interleaved channels: a smooth one and one with a jump and a constant stretch
        let mut data = Vec::with_capacity(2 * n);
        for i in 0..n {
            let t = i as f64 * 0.002;
            data.push((3.0 * t).sin() * 2.5);
            data.push(if i < 2000 { -40.0 } else { 1e3 * t });
        }
        let cols = vec![
            (
                "a".to_string(),
                Column {
                    data: &data,
                    offset: 0,
                    stride: 2,
                },
            ),
            (
                "b".to_string(),
                Column {
                    data: &data,
                    offset: 1,
                    stride: 2,
                },
            ),
            (
                "c".to_string(),
                Column {
                    data: &[7.25; 5001],
                    offset: 0,
                    stride: 1,
                },
            ),
        ];
        let mut ticks = 0;
        let (h, z) = encode(n, &cols, &mut || ticks += 1);
        assert_eq!(ticks, 3);
        let back = decode(n, &h, &z);
        for (c, (_, col)) in cols.iter().enumerate() {
            for i in 0..n {
                let err = (back[c][i] - col.get(i)).abs();
                assert!(
                    err <= h[c].quantum * 0.5 + 1e-12 * col.get(i).abs(),
                    "channel {c} sample {i}: {err}"
                );
            }
        }
        assert_eq!(back[2][17], 7.25);
        // the smooth channel compresses to well under its 4 bytes a sample
        assert!(z.len() < 3 * 4 * n, "{} bytes", z.len());
    }

    #[test]
    fn base64_matches_the_standard_alphabet_and_padding() {
        let mut s = String::new();
        base64_into(b"soave!", &mut s);
        assert_eq!(s, "c29hdmUh");
        s.clear();
        base64_into(b"ab", &mut s);
        assert_eq!(s, "YWI=");
        s.clear();
        base64_into(b"a", &mut s);
        assert_eq!(s, "YQ==");
    }
}

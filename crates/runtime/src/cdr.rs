//! ROS 2 messages in CDR, the payloads of the runtime: a predicted
//! trajectory is a `nav_msgs/msg/Path`, a position a
//! `geometry_msgs/msg/PoseStamped`, encoded as the ROS 2 middlewares do
//! (OMG XCDR version 1, little endian: the encapsulation header
//! `00 01 00 00`, then each primitive aligned to its size, counted from the
//! end of the header; strings as a `uint32` length including the closing NUL).
//!
//! ```text
//! PoseStamped = Header header, Pose pose
//! Header      = int32 stamp.sec, uint32 stamp.nanosec, string frame_id
//! Pose        = float64 position.{x, y, z}, float64 orientation.{x, y, z, w}
//! Path        = Header header, uint32 n, PoseStamped poses[n]
//! ```
//!
//! Positions of dimension 1 to 3 fill `x`, `y`, `z` (the rest zero); the
//! orientation is the identity quaternion. A trajectory computed at
//! `t_k = k h` is stamped `t_k`, its pose `s` stamped `t_k + s h`.

use crate::error::RuntimeError;

/// The `frame_id` of every message.
pub const FRAME: &str = "world";

/// The ROS 2 type name of a predicted trajectory.
pub const PATH_TYPE: &str = "nav_msgs/msg/Path";
/// The ROS 2 type name of a position.
pub const POSE_TYPE: &str = "geometry_msgs/msg/PoseStamped";

const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A time as `builtin_interfaces/msg/Time`, from seconds (non-negative).
fn stamp(t: f64) -> (i32, u32) {
    let ns = (t.max(0.0) * 1e9).round() as i64;
    ((ns / 1_000_000_000) as i32, (ns % 1_000_000_000) as u32)
}

/// Seconds of a `builtin_interfaces/msg/Time`.
fn seconds(sec: i32, nanosec: u32) -> f64 {
    f64::from(sec) + f64::from(nanosec) * 1e-9
}

/// Appends CDR primitives, aligned from the end of the encapsulation header.
struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    fn new() -> Writer {
        Writer {
            buf: HEADER.to_vec(),
        }
    }
    fn align(&mut self, n: usize) {
        while !(self.buf.len() - HEADER.len()).is_multiple_of(n) {
            self.buf.push(0);
        }
    }
    fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
    fn header(&mut self, t: f64) {
        let (sec, nanosec) = stamp(t);
        self.u32(sec as u32);
        self.u32(nanosec);
        self.string(FRAME);
    }
    fn pose(&mut self, t: f64, position: &[f64]) {
        self.header(t);
        for c in 0..3 {
            self.f64(position.get(c).copied().unwrap_or(0.0));
        }
        for q in [0.0, 0.0, 0.0, 1.0] {
            self.f64(q);
        }
    }
}

/// Reads CDR primitives back, failing on a short or malformed payload.
struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(buf: &'a [u8]) -> Result<Reader<'a>, RuntimeError> {
        if buf.get(..4) != Some(&HEADER[..]) {
            return Err(malformed(
                "not little-endian CDR (encapsulation 00 01 00 00)",
            ));
        }
        Ok(Reader { buf, at: 4 })
    }
    fn take(&mut self, align: usize, n: usize) -> Result<&'a [u8], RuntimeError> {
        self.at += (align - (self.at - 4) % align) % align;
        let bytes = self
            .buf
            .get(self.at..self.at + n)
            .ok_or_else(|| malformed("payload ends early"))?;
        self.at += n;
        Ok(bytes)
    }
    fn u32(&mut self) -> Result<u32, RuntimeError> {
        let b = self.take(4, 4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f64(&mut self) -> Result<f64, RuntimeError> {
        let b = self.take(8, 8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }
    fn string(&mut self) -> Result<(), RuntimeError> {
        let n = self.u32()? as usize;
        self.take(1, n).map(|_| ())
    }
    fn header(&mut self) -> Result<f64, RuntimeError> {
        let sec = self.u32()? as i32;
        let nanosec = self.u32()?;
        self.string()?;
        Ok(seconds(sec, nanosec))
    }
    fn pose(&mut self, dim: usize, out: &mut Vec<f64>) -> Result<f64, RuntimeError> {
        let t = self.header()?;
        for c in 0..7 {
            let v = self.f64()?;
            if c < dim {
                out.push(v);
            }
        }
        Ok(t)
    }
}

fn malformed(what: &str) -> RuntimeError {
    RuntimeError::Payload(what.to_string())
}

/// Checks that positions of dimension `dim` fit a `geometry_msgs/Point`.
pub fn check_dim(dim: usize) -> Result<(), RuntimeError> {
    if (1..=3).contains(&dim) {
        Ok(())
    } else {
        Err(RuntimeError::Dimension(dim))
    }
}

/// A `nav_msgs/msg/Path` of the trajectory `positions` (rows of `dim`)
/// computed at `t0`, its poses `step` apart.
pub fn encode_path(t0: f64, step: f64, dim: usize, positions: &[f64]) -> Vec<u8> {
    let mut w = Writer::new();
    w.header(t0);
    let rows = positions.chunks(dim.max(1));
    w.u32(rows.len() as u32);
    for (s, row) in rows.enumerate() {
        w.pose(t0 + s as f64 * step, row);
    }
    w.buf
}

/// The stamp of a `nav_msgs/msg/Path` and its positions of dimension `dim`.
pub fn decode_path(payload: &[u8], dim: usize) -> Result<(f64, Vec<f64>), RuntimeError> {
    let mut r = Reader::new(payload)?;
    let t0 = r.header()?;
    let n = r.u32()? as usize;
    if n.saturating_mul(64) > payload.len() {
        return Err(malformed("more poses announced than the payload holds"));
    }
    let mut positions = Vec::with_capacity(n * dim);
    for _ in 0..n {
        r.pose(dim, &mut positions)?;
    }
    Ok((t0, positions))
}

/// A `geometry_msgs/msg/PoseStamped` of `position` at `t`.
pub fn encode_pose(t: f64, position: &[f64]) -> Vec<u8> {
    let mut w = Writer::new();
    w.pose(t, position);
    w.buf
}

/// The stamp and position (dimension `dim`) of a `geometry_msgs/msg/PoseStamped`.
pub fn decode_pose(payload: &[u8], dim: usize) -> Result<(f64, Vec<f64>), RuntimeError> {
    let mut r = Reader::new(payload)?;
    let mut position = Vec::with_capacity(dim);
    let t = r.pose(dim, &mut position)?;
    Ok((t, position))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout written out by hand for one pose: header, `sec`,
    /// `nanosec`, `frame_id` ("world" + NUL = 6 bytes), padding to a
    /// multiple of 8 counted from the end of the header, then seven doubles.
    #[test]
    fn pose_layout_by_hand() {
        let bytes = encode_pose(1.5, &[2.0, -1.0]);
        let mut expected = vec![0, 1, 0, 0];
        expected.extend_from_slice(&1u32.to_le_bytes());
        expected.extend_from_slice(&500_000_000u32.to_le_bytes());
        expected.extend_from_slice(&6u32.to_le_bytes());
        expected.extend_from_slice(b"world\0");
        expected.extend_from_slice(&[0; 6]); // 18 -> 24 bytes after the header
        for v in [2.0f64, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0] {
            expected.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(bytes, expected);
        assert_eq!(
            decode_pose(&bytes, 2).expect("decodes"),
            (1.5, vec![2.0, -1.0])
        );
    }

    #[test]
    fn path_round_trip_is_exact() {
        let positions = [0.1, -3.0, 1.0 / 3.0, 2.9, f64::MIN_POSITIVE, 1e300];
        let bytes = encode_path(0.3, 0.1, 2, &positions);
        let (t0, back) = decode_path(&bytes, 2).expect("decodes");
        assert!((t0 - 0.3).abs() < 1e-9);
        assert_eq!(back, positions);
    }

    #[test]
    fn malformed_payloads_are_errors() {
        let bytes = encode_path(0.0, 0.1, 2, &[1.0, 2.0, 3.0, 4.0]);
        assert!(decode_path(&bytes[..bytes.len() - 1], 2).is_err());
        assert!(decode_path(&[1, 0, 0, 0], 2).is_err());
        let mut huge = bytes.clone();
        huge[24..28].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(decode_path(&huge, 2).is_err());
        assert!(check_dim(4).is_err() && check_dim(0).is_err() && check_dim(3).is_ok());
    }
}

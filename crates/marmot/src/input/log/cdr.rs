//! ROS 2 messages in CDR, as rosbag2 writes them to MCAP (message encoding
//! `cdr`): a 4-byte encapsulation header (`00 00` CDR_BE or `00 01` CDR_LE,
//! then 2 option bytes), then the fields in order, each primitive aligned to
//! its size counted from the end of the header; a string is a `uint32`
//! length (its NUL included) and its bytes, NUL-terminated; a `wstring` a
//! `uint32` count of 4-byte characters (as Fast DDS writes it); a sequence
//! a `uint32` count and its elements; a fixed array its elements; a type
//! without fields one byte. XCDR2 and parameter lists are refused.
//!
//! The numbers are flattened as [`super::fields`] does for the other
//! encodings; sequences of `byte`, `char` and `uint8` are bytes (an image's
//! `data`), left out as protobuf's bytes are.

use super::fields::{join, Field};
use super::ros2msg::{Element, Primitive, Schema, Shape};

/// The bytes before the first field.
const HEADER: usize = 4;

/// The numbers of the message `data` of the schema's type, appended to
/// `out`.
///
/// # Errors
/// An encapsulation other than CDR_LE or CDR_BE, bytes missing for a field
/// (naming its path, `pose.position.x`, `name[2]`), a sequence longer than
/// the bytes left or than its bound, a string not NUL-terminated or longer
/// than its bound, a `bool` neither 0 nor 1.
pub fn decode(schema: &Schema, data: &[u8], out: &mut Vec<Field>) -> Result<(), String> {
    let big = encapsulation(data)?;
    let mut decoder = Decoder {
        schema,
        reader: Reader {
            data,
            at: HEADER,
            big,
        },
        out,
    };
    decoder.message(0, "", "")
}

/// Whether the message is big-endian, from its encapsulation header.
fn encapsulation(data: &[u8]) -> Result<bool, String> {
    let kind = match data {
        [0, 0, _, _, ..] => return Ok(true),
        [0, 1, _, _, ..] => return Ok(false),
        [0, 2 | 3, _, _, ..] => "PL_CDR (a parameter list)",
        [0, 6..=11, _, _, ..] => "XCDR2",
        [a, b, _, _, ..] => return Err(format!("unknown CDR encapsulation {a:02x} {b:02x}")),
        _ => return Err(format!("{} bytes: no CDR encapsulation header", data.len())),
    };
    Err(format!(
        "encapsulation {kind} {:02x} {:02x}; classic CDR (CDR_LE, CDR_BE) is read",
        data[0], data[1]
    ))
}

/// Walks a message's fields, appending its numbers to `out`.
struct Decoder<'a> {
    schema: &'a Schema,
    reader: Reader<'a>,
    out: &'a mut Vec<Field>,
}

impl Decoder<'_> {
    /// The message of type `ty`, its columns named after `flat`, its
    /// fields after `path`.
    fn message(&mut self, ty: usize, flat: &str, path: &str) -> Result<(), String> {
        let fields = &self.schema.types[ty].1;
        if fields.is_empty() {
            // A type without fields is one byte on the wire.
            let at = |e| located(path, e);
            return self.reader.take(1, 1).map(drop).map_err(at);
        }
        for field in fields {
            let path = if path.is_empty() {
                field.name.clone()
            } else {
                format!("{path}.{}", field.name)
            };
            let flat = join(flat, &field.name);
            match field.shape {
                Shape::Single => self.element(&field.element, &flat, &path)?,
                Shape::Array(n) => self.elements(&field.element, n, &flat, &path)?,
                Shape::Sequence(bound) => self.sequence(&field.element, bound, &flat, &path)?,
            }
        }
        Ok(())
    }

    /// A sequence: its length, then its elements (or its bytes, skipped).
    fn sequence(
        &mut self,
        element: &Element,
        bound: Option<usize>,
        flat: &str,
        path: &str,
    ) -> Result<(), String> {
        let at = |e| located(path, e);
        let n = self.reader.length().map_err(at)?;
        if let Some(bound) = bound.filter(|&b| n > b) {
            return Err(at(format!("{n} elements, more than its bound {bound}")));
        }
        // Every element takes at least one byte: a longer sequence is
        // refused before it is walked.
        let left = self.reader.left();
        if n > left {
            return Err(at(format!("{n} elements, more than the {left} bytes left")));
        }
        match element {
            Element::Number(Primitive::Byte | Primitive::Char | Primitive::U8) => {
                self.reader.take(n, 1).map(drop).map_err(at)
            }
            _ => self.elements(element, n, flat, path),
        }
    }

    /// `n` elements, by index.
    fn elements(
        &mut self,
        element: &Element,
        n: usize,
        flat: &str,
        path: &str,
    ) -> Result<(), String> {
        for k in 0..n {
            let name = join(flat, &k.to_string());
            self.element(element, &name, &format!("{path}[{k}]"))?;
        }
        Ok(())
    }

    /// One value: a number (kept), a string (skipped) or a message.
    fn element(&mut self, element: &Element, flat: &str, path: &str) -> Result<(), String> {
        let at = |e| located(path, e);
        match element {
            Element::Number(p) => {
                let value = self.reader.number(*p).map_err(at)?;
                self.out.push((flat.to_string(), value));
                Ok(())
            }
            Element::Text { wide, bound } => self.reader.text(*wide, *bound).map_err(at),
            Element::Message(ty) => self.message(*ty, flat, path),
        }
    }
}

/// `error` at the field `path`.
fn located(path: &str, error: String) -> String {
    format!("field `{path}`: {error}")
}

/// The bytes of a message, read in order.
struct Reader<'a> {
    data: &'a [u8],
    /// The next byte.
    at: usize,
    big: bool,
}

impl<'a> Reader<'a> {
    /// The bytes not read yet.
    fn left(&self) -> usize {
        self.data.len() - self.at
    }

    /// `size` bytes after padding to `align` (counted from the header).
    fn take(&mut self, size: usize, align: usize) -> Result<&'a [u8], String> {
        let start = self.at + (align - (self.at - HEADER) % align) % align;
        let end = start.checked_add(size).filter(|&e| e <= self.data.len());
        let Some(end) = end else {
            return Err(format!(
                "truncated: {size} bytes needed at byte {start}, the message has {}",
                self.data.len()
            ));
        };
        self.at = end;
        Ok(&self.data[start..end])
    }

    /// `N` bytes in the message's byte order, as little-endian.
    fn bytes<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut b: [u8; N] = self.take(N, N)?.try_into().expect("N bytes");
        if self.big {
            b.reverse();
        }
        Ok(b)
    }

    /// A number of type `p`, as `f64`.
    fn number(&mut self, p: Primitive) -> Result<f64, String> {
        use Primitive::*;
        Ok(match p {
            Bool => match self.bytes::<1>()? {
                [b @ (0 | 1)] => f64::from(b),
                [b] => return Err(format!("a bool of byte {b}, neither 0 nor 1")),
            },
            Byte | Char | U8 => f64::from(self.bytes::<1>()?[0]),
            I8 => f64::from(i8::from_le_bytes(self.bytes()?)),
            I16 => f64::from(i16::from_le_bytes(self.bytes()?)),
            U16 => f64::from(u16::from_le_bytes(self.bytes()?)),
            I32 => f64::from(i32::from_le_bytes(self.bytes()?)),
            U32 => f64::from(u32::from_le_bytes(self.bytes()?)),
            I64 => i64::from_le_bytes(self.bytes()?) as f64,
            U64 => u64::from_le_bytes(self.bytes()?) as f64,
            F32 => f64::from(f32::from_le_bytes(self.bytes()?)),
            F64 => f64::from_le_bytes(self.bytes()?),
        })
    }

    /// A sequence's or string's `uint32` length.
    fn length(&mut self) -> Result<usize, String> {
        let n = u32::from_le_bytes(self.bytes()?);
        usize::try_from(n).map_err(|_| format!("length {n} out of range"))
    }

    /// A string, skipped once its length, end and bound are checked.
    fn text(&mut self, wide: bool, bound: Option<usize>) -> Result<(), String> {
        let n = self.length()?;
        let chars = if wide {
            let size = n.checked_mul(4).ok_or("wstring length out of range")?;
            self.take(size, 4)?;
            n
        } else {
            match self.take(n, 1)? {
                [] => 0,
                [.., 0] => n - 1,
                _ => return Err(format!("a string of {n} bytes not NUL-terminated")),
            }
        };
        match bound {
            Some(b) if chars > b => Err(format!(
                "a string of {chars} characters, more than its bound {b}"
            )),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `geometry_msgs/msg/PoseStamped` as rosbags 0.11 writes its schema.
    const POSE: &str = "\
std_msgs/Header header
geometry_msgs/Pose pose
===
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
===
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
===
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
===
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
";

    /// A pose at (0.5, 1, 2), stamped 1 s 5 ns, in frame `map`, written by
    /// rosbags' `serialize_cdr` (CDR_LE).
    const POSE_DATA: &str = "000100000100000005000000040000006d617000000000000000e03f\
        000000000000f03f000000000000004000000000000000000000000000000000\
        0000000000000000000000000000f03f";

    /// `sensor_msgs/msg/JointState`: names `a`, `bb`, positions 1 and 2,
    /// no velocity, effort 3, written by rosbags.
    const JOINTS: &str = "\
std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
===
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
";
    const JOINTS_DATA: &str = "0001000001000000000000000500000062617365000000000200000002000000\
        6100000003000000626200000200000000000000000000000000f03f00000000\
        0000004000000000010000000000000000000840";

    fn hex(text: &str) -> Vec<u8> {
        let digits: Vec<u8> = text.bytes().filter(u8::is_ascii_hexdigit).collect();
        digits
            .chunks(2)
            .map(|d| u8::from_str_radix(std::str::from_utf8(d).expect("ascii"), 16).expect("hex"))
            .collect()
    }

    fn fields(schema: &str, data: &[u8]) -> Result<Vec<Field>, String> {
        let schema = Schema::parse("p/msg/T", schema).expect("schema");
        let mut out = Vec::new();
        decode(&schema, data, &mut out).map(|()| out)
    }

    #[test]
    fn a_pose_reads_as_the_protobuf_pose_does() {
        let f = fields(POSE, &hex(POSE_DATA)).expect("decodes");
        let names: Vec<&str> = f.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "header_stamp_sec",
                "header_stamp_nanosec",
                "pose_position_x",
                "pose_position_y",
                "pose_position_z",
                "pose_orientation_x",
                "pose_orientation_y",
                "pose_orientation_z",
                "pose_orientation_w",
            ]
        );
        let values: Vec<f64> = f.iter().map(|(_, v)| *v).collect();
        assert_eq!(values, [1.0, 5.0, 0.5, 1.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn sequences_read_by_index_and_strings_are_skipped() {
        let f = fields(JOINTS, &hex(JOINTS_DATA)).expect("decodes");
        let tail: Vec<(&str, f64)> = f[2..].iter().map(|(n, v)| (n.as_str(), *v)).collect();
        assert_eq!(
            tail,
            [("position_0", 1.0), ("position_1", 2.0), ("effort_0", 3.0)]
        );
    }

    #[test]
    fn big_endian_aligns_from_the_header() {
        // int16 0x0102 at 0, padding to 8, float64 -1.5 at 8, bool, int8[2]
        // -1 2, then a byte sequence skipped.
        let data = hex("00000000 0102 000000000000 bff8000000000000 01 ff02 00 00000003 070809");
        let schema = "int16 a\nfloat64 b\nbool c\nint8[2] d\nuint8[] e\n";
        let f = fields(schema, &data).expect("decodes");
        let values: Vec<f64> = f.iter().map(|(_, v)| *v).collect();
        assert_eq!(values, [258.0, -1.5, 1.0, -1.0, 2.0]);
        assert_eq!(f[4].0, "d_1");
    }

    #[test]
    fn malformed_messages_are_refused_with_their_field() {
        let pose = hex(POSE_DATA);
        let e = fields(POSE, &pose[..pose.len() - 1]).expect_err("truncated");
        assert!(
            e.contains("field `pose.orientation.w`: truncated: 8 bytes needed at byte 68, the message has 75"),
            "{e}"
        );
        let mut joints = hex(JOINTS_DATA);
        joints[24..28].copy_from_slice(&u32::MAX.to_le_bytes());
        let e = fields(JOINTS, &joints).expect_err("huge");
        assert!(
            e.contains("field `name`: 4294967295 elements, more than the 56 bytes left"),
            "{e}"
        );
        let mut joints = hex(JOINTS_DATA);
        joints[42] = b'x';
        let e = fields(JOINTS, &joints).expect_err("no NUL");
        assert!(
            e.contains("field `name[1]`: a string of 3 bytes not NUL-terminated"),
            "{e}"
        );
        let e = fields("string<=1 s\n", &hex("00010000 03000000 626200")).expect_err("bound");
        assert!(
            e.contains("field `s`: a string of 2 characters, more than its bound 1"),
            "{e}"
        );
        let e = fields("int8[<=1] s\n", &hex("00010000 02000000 0102")).expect_err("bound");
        assert!(
            e.contains("field `s`: 2 elements, more than its bound 1"),
            "{e}"
        );
        let e = fields("bool b\n", &hex("00010000 02")).expect_err("bool");
        assert!(e.contains("field `b`: a bool of byte 2"), "{e}");
        let e = fields("bool b\n", &hex("00070000 01")).expect_err("XCDR2");
        assert!(e.contains("encapsulation XCDR2 00 07; classic CDR"), "{e}");
        let e = fields("bool b\n", &hex("0001")).expect_err("short");
        assert!(e.contains("2 bytes: no CDR encapsulation header"), "{e}");
    }

    #[test]
    fn every_cut_and_every_byte_changed_is_an_error_or_a_message() {
        for (schema, data) in [(POSE, hex(POSE_DATA)), (JOINTS, hex(JOINTS_DATA))] {
            for end in 0..data.len() {
                assert!(fields(schema, &data[..end]).is_err(), "cut at {end}");
            }
            for at in 0..data.len() {
                for byte in [0x00, 0x01, 0x7f, 0x80, 0xff] {
                    let mut changed = data.clone();
                    changed[at] = byte;
                    // Any outcome but a panic.
                    let _ = fields(schema, &changed);
                }
            }
        }
    }

    #[test]
    fn an_empty_type_is_one_byte() {
        let schema = "E e\nint8 x\n===\nMSG: p/E\n# nothing\nint32 N=3\n";
        let f = fields(schema, &hex("00010000 00 05")).expect("decodes");
        assert_eq!(f, [("x".to_string(), 5.0)]);
    }
}

//! A logged message's numbers as named fields: nested messages and objects
//! flattened, their names joined by `_` (`pose.position.x` reads
//! `pose_position_x`), list elements by their index (`points_0_x`),
//! booleans as `0` and `1`, enumerations as their number; text, bytes and
//! maps are not numbers and are left out. A null or absent number reads as
//! NaN.

use super::{cdr, ros2msg::Schema};
use prost_reflect::{DynamicMessage, MessageDescriptor, ReflectMessage, Value as Proto};
use serde_json::Value as Json;

/// One flattened field: its name and its number (NaN when null).
pub type Field = (String, f64);

/// How the messages of a channel are decoded.
pub enum Decoder {
    /// JSON objects (`message_encoding = "json"`).
    Json,
    /// Protobuf messages of one type, described by the channel's schema
    /// (`message_encoding = "protobuf"`, schema encoding `protobuf`: a
    /// `FileDescriptorSet`), as Foxglove's schemas are written.
    Protobuf(MessageDescriptor),
    /// ROS 2 messages of one type in CDR ([`cdr`]), described by the
    /// channel's schema (`message_encoding = "cdr"`, schema encoding
    /// `ros2msg`: [`super::ros2msg`]), as rosbag2 writes them.
    Ros2(Schema),
}

impl Decoder {
    /// The decoder of a channel with `message_encoding` and its schema
    /// (`name`, `encoding`, `data`), if it has one.
    ///
    /// # Errors
    /// An encoding other than JSON, protobuf or CDR, a protobuf schema that
    /// does not describe its message type, a `ros2msg` schema that does not
    /// parse ([`Schema::parse`]).
    pub fn new(
        message_encoding: &str,
        schema: Option<(&str, &str, &[u8])>,
    ) -> Result<Decoder, String> {
        match message_encoding {
            "json" => Ok(Decoder::Json),
            "protobuf" => {
                let Some((name, "protobuf", data)) = schema else {
                    return Err("a protobuf topic without a protobuf schema".into());
                };
                let pool = prost_reflect::DescriptorPool::decode(data)
                    .map_err(|e| format!("its schema `{name}` is no FileDescriptorSet: {e}"))?;
                pool.get_message_by_name(name)
                    .map(Decoder::Protobuf)
                    .ok_or_else(|| format!("its schema does not describe the message `{name}`"))
            }
            "cdr" => match schema {
                Some((name, "ros2msg", data)) => {
                    let text = std::str::from_utf8(data)
                        .map_err(|e| format!("its schema `{name}` is not UTF-8: {e}"))?;
                    Schema::parse(name, text)
                        .map(Decoder::Ros2)
                        .map_err(|e| format!("its schema `{name}`: {e}"))
                }
                Some((_, other, _)) => Err(format!(
                    "a CDR topic with a `{other}` schema; ROS 2 `.msg` schemas (`ros2msg`) are read"
                )),
                None => Err("a CDR topic without a schema".into()),
            },
            other => Err(format!(
                "topic is `{other}`-encoded; JSON, protobuf and CDR (ROS 2) topics are read"
            )),
        }
    }

    /// The fields of one message.
    ///
    /// # Errors
    /// A message that does not decode, or JSON that is not an object.
    pub fn fields(&self, data: &[u8]) -> Result<Vec<Field>, String> {
        let mut out = Vec::new();
        match self {
            Decoder::Json => {
                let value: Json =
                    serde_json::from_slice(data).map_err(|e| format!("not JSON: {e}"))?;
                if !value.is_object() {
                    return Err("not a JSON object".into());
                }
                json(&mut out, "", &value);
            }
            Decoder::Protobuf(descriptor) => {
                let message = DynamicMessage::decode(descriptor.clone(), data)
                    .map_err(|e| format!("not a `{}`: {e}", descriptor.full_name()))?;
                protobuf(&mut out, "", &message);
            }
            Decoder::Ros2(schema) => cdr::decode(schema, data, &mut out)?,
        }
        Ok(out)
    }
}

/// `prefix` and `name` joined by `_` (just `name` at the top).
pub(super) fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}_{name}")
    }
}

fn json(out: &mut Vec<Field>, name: &str, value: &Json) {
    match value {
        Json::Null => out.push((name.to_string(), f64::NAN)),
        Json::Bool(b) => out.push((name.to_string(), f64::from(u8::from(*b)))),
        Json::Number(n) => out.push((name.to_string(), n.as_f64().unwrap_or(f64::NAN))),
        Json::String(_) => {}
        Json::Array(items) => {
            for (k, item) in items.iter().enumerate() {
                json(out, &join(name, &k.to_string()), item);
            }
        }
        Json::Object(map) => {
            for (k, v) in map {
                json(out, &join(name, k), v);
            }
        }
    }
}

fn protobuf(out: &mut Vec<Field>, prefix: &str, message: &DynamicMessage) {
    for field in message.descriptor().fields() {
        let value = message.get_field(&field);
        proto_value(out, &join(prefix, field.name()), &value);
    }
}

fn proto_value(out: &mut Vec<Field>, name: &str, value: &Proto) {
    let number = match value {
        Proto::Bool(b) => f64::from(u8::from(*b)),
        Proto::I32(v) | Proto::EnumNumber(v) => f64::from(*v),
        Proto::I64(v) => *v as f64,
        Proto::U32(v) => f64::from(*v),
        Proto::U64(v) => *v as f64,
        Proto::F32(v) => f64::from(*v),
        Proto::F64(v) => *v,
        Proto::Message(m) => return protobuf(out, name, m),
        Proto::List(items) => {
            for (k, item) in items.iter().enumerate() {
                proto_value(out, &join(name, &k.to_string()), item);
            }
            return;
        }
        Proto::String(_) | Proto::Bytes(_) | Proto::Map(_) => return,
    };
    out.push((name.to_string(), number));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_objects_flatten_with_their_paths() {
        let d = Decoder::Json;
        let data =
            br#"{"t": 1, "pose": {"x": 2.5, "ok": true}, "p": [{"y": 3}], "s": "a", "n": null}"#;
        let fields = d.fields(data).expect("decodes");
        let names: Vec<&str> = fields.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["t", "pose_x", "pose_ok", "p_0_y", "n"]);
        assert_eq!(fields[1].1, 2.5);
        assert_eq!(fields[2].1, 1.0);
        assert!(fields[4].1.is_nan());
        assert!(d.fields(b"[1]").is_err());
    }

    #[test]
    fn other_encodings_are_refused_by_name() {
        let e = Decoder::new("cbor", None).err().expect("refused");
        assert!(e.contains("`cbor`-encoded"), "{e}");
        let e = Decoder::new("protobuf", None).err().expect("refused");
        assert!(e.contains("without a protobuf schema"), "{e}");
        let idl = Some(("p/msg/T", "ros2idl", &b"module p {};"[..]));
        let e = Decoder::new("cdr", idl).err().expect("refused");
        assert!(
            e.contains("a `ros2idl` schema; ROS 2 `.msg` schemas"),
            "{e}"
        );
        let bad = Some(("p/msg/T", "ros2msg", &b"q/U u\n"[..]));
        let e = Decoder::new("cdr", bad).err().expect("refused");
        let undefined = "its schema `p/msg/T`: field `u` of `p/T` (schema line 1): the type `q/U` is not defined in the schema";
        assert!(e.contains(undefined), "{e}");
    }
}

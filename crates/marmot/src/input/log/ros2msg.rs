//! ROS 2 message types from an MCAP `ros2msg` schema: the `.msg` text of the
//! channel's type, then each type it uses, every one after a line of `=`
//! and a line `MSG: pkg/Type`. A line is a field `TYPE NAME [DEFAULT]` or a
//! constant `TYPE NAME=VALUE` (not a field); `#` starts a comment. A type is
//! a builtin (`bool`, `byte`, `char`, `int8` .. `uint64`, `float32`,
//! `float64`, `string`, `wstring`, `string<=N`), or a message named
//! `pkg/Type`, `pkg/msg/Type` (`srv`, `action` too) or `Type` (of the same
//! package; `Header` is `std_msgs/Header`), followed by `[N]` (a fixed
//! array), `[<=N]` (a bounded sequence) or `[]` (a sequence). `builtin_interfaces/Time` and `Duration`
//! are known when the schema does not define them. A type that contains
//! itself, one nested deeper than [`MAX_DEPTH`], or one that is not defined,
//! is refused.

use std::collections::HashMap;

/// A number as the wire holds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    /// `bool`: one byte, 0 or 1.
    Bool,
    /// `byte`: an unsigned byte.
    Byte,
    /// `char`: an unsigned byte (ROS 2).
    Char,
    /// `int8`.
    I8,
    /// `uint8`.
    U8,
    /// `int16`.
    I16,
    /// `uint16`.
    U16,
    /// `int32`.
    I32,
    /// `uint32`.
    U32,
    /// `int64`.
    I64,
    /// `uint64`.
    U64,
    /// `float32`.
    F32,
    /// `float64`.
    F64,
}

impl Primitive {
    /// The primitive named `name`, if one is.
    fn named(name: &str) -> Option<Primitive> {
        use Primitive::*;
        Some(match name {
            "bool" => Bool,
            "byte" => Byte,
            "char" => Char,
            "int8" => I8,
            "uint8" => U8,
            "int16" => I16,
            "uint16" => U16,
            "int32" => I32,
            "uint32" => U32,
            "int64" => I64,
            "uint64" => U64,
            "float32" => F32,
            "float64" => F64,
            _ => return None,
        })
    }

    /// Its size in bytes, which is also its alignment in CDR.
    pub fn size(self) -> usize {
        use Primitive::*;
        match self {
            Bool | Byte | Char | I8 | U8 => 1,
            I16 | U16 => 2,
            I32 | U32 | F32 => 4,
            I64 | U64 | F64 => 8,
        }
    }
}

/// What one value of a field is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Element {
    /// A number.
    Number(Primitive),
    /// A string.
    Text {
        /// A `wstring`.
        wide: bool,
        /// The most characters it may have (`string<=N`).
        bound: Option<usize>,
    },
    /// A message: its index in [`Schema::types`].
    Message(usize),
}

/// How many values a field holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One value.
    Single,
    /// `T[N]`: exactly `N` (at least 1), no length on the wire.
    Array(usize),
    /// `T[]` or `T[<=N]`: a length on the wire, then that many.
    Sequence(Option<usize>),
}

/// A field of a message type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    /// Its name, as written.
    pub name: String,
    /// What each of its values is.
    pub element: Element,
    /// How many values it holds.
    pub shape: Shape,
}

/// A message type and the types it uses, resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Schema {
    /// Each type's name (`pkg/Type`) and fields; the channel's type first.
    pub types: Vec<(String, Vec<Field>)>,
}

/// A field as written: its type still a name.
struct Written {
    line: usize,
    name: String,
    base: String,
    shape: Shape,
}

/// A section of the schema: a type's name and its written fields.
type Section = (String, Vec<Written>);

/// The deepest types may nest (ROS 2's own nest a few deep): it bounds the
/// recursion of resolving and of decoding.
pub const MAX_DEPTH: usize = 64;

/// `builtin_interfaces/Time` and `Duration`, used when a schema omits them.
const BUILTIN: [&str; 2] = ["builtin_interfaces/Time", "builtin_interfaces/Duration"];

impl Schema {
    /// Parses the schema `text` of the type `name` (`pkg/msg/Type`).
    ///
    /// # Errors
    /// A line that is no field, constant or comment (with its line number),
    /// a type not defined, a type that contains itself.
    pub fn parse(name: &str, text: &str) -> Result<Schema, String> {
        let root = canonical(name, "").map_err(|e| format!("schema name: {e}"))?;
        let sections = sections(&root, text)?;
        let mut written = HashMap::new();
        for (name, fields) in &sections {
            if written.insert(name.as_str(), fields).is_some() {
                return Err(format!("the type `{name}` is defined twice in the schema"));
            }
        }
        let mut resolver = Resolver {
            written,
            index: HashMap::new(),
            open: Vec::new(),
            types: Vec::new(),
        };
        resolver.resolve(&root)?;
        Ok(Schema {
            types: resolver.types,
        })
    }
}

/// The schema's sections, the first one named `root`.
fn sections(root: &str, text: &str) -> Result<Vec<Section>, String> {
    let mut out: Vec<Section> = vec![(root.to_string(), Vec::new())];
    let mut expect_name = false;
    for (k, line) in text.lines().enumerate() {
        let at = |e: String| format!("schema line {}: {e}", k + 1);
        let trimmed = line.trim();
        if !trimmed.is_empty() && trimmed.chars().all(|c| c == '=') {
            expect_name = true;
        } else if expect_name && !trimmed.is_empty() {
            let name = trimmed
                .strip_prefix("MSG:")
                .ok_or_else(|| at("expected `MSG: pkg/Type` after a line of `=`".into()))?;
            out.push((canonical(name.trim(), "").map_err(at)?, Vec::new()));
            expect_name = false;
        } else if let Some(field) = written(line, k + 1).map_err(at)? {
            out.last_mut().expect("a section").1.push(field);
        }
    }
    if expect_name {
        return Err("schema ends after a line of `=`, without `MSG: pkg/Type`".into());
    }
    Ok(out)
}

/// The field that `line` (number `number`) writes: `None` for a blank
/// line, a comment or a constant.
fn written(line: &str, number: usize) -> Result<Option<Written>, String> {
    let code = line.split('#').next().unwrap_or("").trim();
    let Some((ty, rest)) = code.split_once(char::is_whitespace) else {
        return match code {
            "" => Ok(None),
            _ => Err(format!("`{code}` has a type and no field name")),
        };
    };
    let rest = rest.trim_start();
    let end = rest
        .find(|c: char| c.is_whitespace() || c == '=')
        .unwrap_or(rest.len());
    let name = identifier(&rest[..end])?;
    let (base, shape) = shape(ty)?;
    if rest[end..].trim_start().starts_with('=') {
        // A constant: a builtin type, not a field.
        return match (shape, builtin(&base)?) {
            (Shape::Single, Some(_)) => Ok(None),
            _ => Err(format!("the constant `{name}` is not of a builtin type")),
        };
    }
    Ok(Some(Written {
        line: number,
        name: name.to_string(),
        base,
        shape,
    }))
}

/// `name` if it is an identifier: a letter, then letters, digits and `_`.
fn identifier(name: &str) -> Result<&str, String> {
    let mut chars = name.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(name)
    } else {
        Err(format!("`{name}` is no field name"))
    }
}

/// A type's base (without its array suffix) and its shape.
fn shape(ty: &str) -> Result<(String, Shape), String> {
    let Some(open) = ty.strip_suffix(']') else {
        return Ok((ty.to_string(), Shape::Single));
    };
    let (base, inside) = open
        .rsplit_once('[')
        .ok_or_else(|| format!("`{ty}` has a `]` without `[`"))?;
    let shape = if inside.is_empty() {
        Shape::Sequence(None)
    } else if let Some(bound) = inside.strip_prefix("<=") {
        Shape::Sequence(Some(count(bound, ty)?))
    } else {
        match count(inside, ty)? {
            0 => return Err(format!("`{ty}`: an array of no element")),
            n => Shape::Array(n),
        }
    };
    Ok((base.to_string(), shape))
}

/// The number `text` in the type `ty`.
fn count(text: &str, ty: &str) -> Result<usize, String> {
    text.parse()
        .map_err(|_| format!("`{ty}`: `{text}` is not a count"))
}

/// The builtin type `base` names, or `None` for a message type.
fn builtin(base: &str) -> Result<Option<Element>, String> {
    if let Some(p) = Primitive::named(base) {
        return Ok(Some(Element::Number(p)));
    }
    let (text, bound) = match base.split_once("<=") {
        Some((text, bound)) => (text, Some(count(bound, base)?)),
        None => (base, None),
    };
    Ok(match text {
        "string" => Some(Element::Text { wide: false, bound }),
        "wstring" => Some(Element::Text { wide: true, bound }),
        _ if bound.is_some() => return Err(format!("`{base}`: only strings are bounded")),
        _ => None,
    })
}

/// The full name (`pkg/Type`) of the message type `name` used in `package`.
fn canonical(name: &str, package: &str) -> Result<String, String> {
    let parts: Vec<&str> = name.split('/').collect();
    let (pkg, ty) = match parts.as_slice() {
        ["Header"] => ("std_msgs", "Header"),
        [ty] if !package.is_empty() => (package, *ty),
        [pkg, ty] | [pkg, "msg" | "srv" | "action", ty] => (*pkg, *ty),
        _ => return Err(format!("`{name}` is no message type name")),
    };
    identifier(pkg)
        .and(identifier(ty))
        .map_err(|_| format!("`{name}` is no message type name"))?;
    Ok(format!("{pkg}/{ty}"))
}

/// Resolves type names to indices, from the channel's type down.
struct Resolver<'s> {
    written: HashMap<&'s str, &'s Vec<Written>>,
    index: HashMap<String, usize>,
    /// The types being resolved, outermost first (a type met again
    /// among them contains itself).
    open: Vec<String>,
    types: Vec<(String, Vec<Field>)>,
}

impl Resolver<'_> {
    /// The index of the type `name`, resolving it and what it uses.
    fn resolve(&mut self, name: &str) -> Result<usize, String> {
        if let Some(&k) = self.index.get(name) {
            return Ok(k);
        }
        if self.open.iter().any(|o| o == name) {
            return Err(format!(
                "the type `{name}` contains itself ({} -> {name})",
                self.open.join(" -> ")
            ));
        }
        if self.open.len() == MAX_DEPTH {
            return Err(format!(
                "the type `{name}` is nested more than {MAX_DEPTH} types deep"
            ));
        }
        let k = self.types.len();
        self.types.push((name.to_string(), Vec::new()));
        self.open.push(name.to_string());
        let fields = match self.written.get(name) {
            Some(written) => {
                let package = name.split('/').next().unwrap_or("");
                let mut fields = Vec::new();
                for w in written.iter() {
                    fields.push(self.field(w, name, package)?);
                }
                fields
            }
            None if BUILTIN.contains(&name) => time_fields(),
            None => return Err(format!("the type `{name}` is not defined in the schema")),
        };
        self.open.pop();
        self.types[k].1 = fields;
        self.index.insert(name.to_string(), k);
        Ok(k)
    }

    /// The field `w` of the type `owner` (in `package`), resolved.
    fn field(&mut self, w: &Written, owner: &str, package: &str) -> Result<Field, String> {
        let at = |e: String| {
            format!(
                "field `{}` of `{owner}` (schema line {}): {e}",
                w.name, w.line
            )
        };
        let element = match builtin(&w.base).map_err(at)? {
            Some(element) => element,
            None => {
                let name = canonical(&w.base, package).map_err(at)?;
                if !self.written.contains_key(name.as_str()) && !BUILTIN.contains(&name.as_str()) {
                    return Err(at(format!(
                        "the type `{name}` is not defined in the schema"
                    )));
                }
                Element::Message(self.resolve(&name)?)
            }
        };
        Ok(Field {
            name: w.name.clone(),
            element,
            shape: w.shape,
        })
    }
}

/// The fields of `builtin_interfaces/Time` and `Duration`.
fn time_fields() -> Vec<Field> {
    let field = |name: &str, p| Field {
        name: name.into(),
        element: Element::Number(p),
        shape: Shape::Single,
    };
    vec![
        field("sec", Primitive::I32),
        field("nanosec", Primitive::U32),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const POSE: &str = "\
# A pose with a header
Header header
geometry_msgs/Pose pose
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: geometry_msgs/Pose
Point position  # same package
geometry_msgs/msg/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y 0.5
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w 1.0
";

    fn names(schema: &Schema, k: usize) -> Vec<&str> {
        schema.types[k].1.iter().map(|f| f.name.as_str()).collect()
    }

    #[test]
    fn types_resolve_across_sections_and_packages() {
        let s = Schema::parse("geometry_msgs/msg/PoseStamped", POSE).expect("parses");
        let found: Vec<&str> = s.types.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            found,
            [
                "geometry_msgs/PoseStamped",
                "std_msgs/Header",
                "builtin_interfaces/Time",
                "geometry_msgs/Pose",
                "geometry_msgs/Point",
                "geometry_msgs/Quaternion",
            ]
        );
        assert_eq!(names(&s, 2), ["sec", "nanosec"]);
        assert_eq!(names(&s, 4), ["x", "y", "z"]);
        assert_eq!(s.types[0].1[1].element, Element::Message(3));
        let service = Schema::parse("p/srv/Get_Event", "int8 x\n").expect("parses");
        assert_eq!(service.types[0].0, "p/Get_Event");
    }

    #[test]
    fn shapes_bounds_constants_and_defaults() {
        let text = "\
int32 A=1
string S = \"x=#y\"
uint8[3] rgb
float64[] ranges
string<=8[<=2] names [\"a\", \"b\"]
wstring w
bool ok true # a comment
";
        let s = Schema::parse("p/T", text).expect("parses");
        let fields = &s.types[0].1;
        assert_eq!(names(&s, 0), ["rgb", "ranges", "names", "w", "ok"]);
        assert_eq!(fields[0].shape, Shape::Array(3));
        assert_eq!(fields[1].shape, Shape::Sequence(None));
        assert_eq!(fields[2].shape, Shape::Sequence(Some(2)));
        let bounded = Element::Text {
            wide: false,
            bound: Some(8),
        };
        assert_eq!(fields[2].element, bounded);
        assert_eq!(fields[4].element, Element::Number(Primitive::Bool));
    }

    #[test]
    fn bad_schemas_are_refused_with_their_place() {
        let e = |name, text| Schema::parse(name, text).expect_err("refused");
        let m = e("p/T", "float64 x\nfloat64\n");
        assert!(
            m.contains("schema line 2: `float64` has a type and no field name"),
            "{m}"
        );
        let m = e("p/T", "int8 x\nq/U u\n");
        let undefined = "field `u` of `p/T` (schema line 2): the type `q/U` is not defined";
        assert!(m.contains(undefined), "{m}");
        let m = e("p/T", "U u\n===\nMSG: p/U\nT t\n");
        assert!(
            m.contains("`p/T` contains itself (p/T -> p/U -> p/T)"),
            "{m}"
        );
        let deep: String = (0..=MAX_DEPTH)
            .map(|k| format!("T{} t\n===\nMSG: p/T{}\n", k + 1, k + 1))
            .collect();
        let m = e("p/T0", &deep);
        assert!(
            m.contains("`p/T64` is nested more than 64 types deep"),
            "{m}"
        );
        let m = e("p/T", "T[] children\n");
        assert!(m.contains("contains itself"), "{m}");
        let m = e("p/T", "int32[0] x\n");
        assert!(m.contains("an array of no element"), "{m}");
        let m = e("p/T", "int32[x] x\n");
        assert!(m.contains("`x` is not a count"), "{m}");
        let m = e("p/T", "int32 1x\n");
        assert!(m.contains("`1x` is no field name"), "{m}");
        let m = e("p/T", "int32 x\n===\nfloat64 y\n");
        assert!(m.contains("schema line 3: expected `MSG: pkg/Type`"), "{m}");
        let m = e("p/T", "int32<=3 x\n");
        assert!(m.contains("only strings are bounded"), "{m}");
        let m = e("p/T", "q/U[2] X=1\n");
        assert!(m.contains("constant `X` is not of a builtin type"), "{m}");
        let m = e("a/b/c/T", "int32 x\n");
        assert!(
            m.contains("schema name: `a/b/c/T` is no message type name"),
            "{m}"
        );
        let m = e("p/T", "int32 x\n===\nMSG: p/msg/T\nint32 y\n");
        assert!(m.contains("`p/T` is defined twice"), "{m}");
    }
}

//! A scenario entry given inline as a table, or as the path of a file holding it.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, Visitor};

use super::location::{Located, Source};

/// `key = "path/to/file"` or `[key] …` inline.
#[derive(Clone, Debug)]
pub enum FileOr<T> {
    /// A path, relative to the scenario file.
    File(String),
    /// The value itself.
    Inline(T),
}

impl<T: DeserializeOwned> FileOr<T> {
    /// The value, reading and parsing the file (JSON by `.json`, else TOML) where needed.
    pub fn load(self, from: &Source) -> Result<T, Located> {
        match self {
            FileOr::Inline(v) => Ok(v),
            FileOr::File(path) => {
                let resolved = from.resolve(&path);
                Source::read(&resolved)?.json_or_toml()
            }
        }
    }
}

impl<'de, T: DeserializeOwned> serde::Deserialize<'de> for FileOr<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<FileOr<T>, D::Error> {
        d.deserialize_any(FileOrVisitor(PhantomData))
    }
}

struct FileOrVisitor<T>(PhantomData<T>);

impl<'de, T: DeserializeOwned> Visitor<'de> for FileOrVisitor<T> {
    type Value = FileOr<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table, or the path of a file as a string")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<FileOr<T>, E> {
        Ok(FileOr::File(v.to_string()))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<FileOr<T>, A::Error> {
        T::deserialize(de::value::MapAccessDeserializer::new(map)).map(FileOr::Inline)
    }
}

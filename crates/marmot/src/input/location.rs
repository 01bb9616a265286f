//! Source texts and error messages that name the file, line and column.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A text read from a file (or standard input, or embedded in the binary).
#[derive(Clone, Debug)]
pub struct Source {
    /// The name shown in messages: the path as given, `<stdin>` or `<embedded: …>`.
    pub name: String,
    /// The directory relative paths inside the text are resolved against.
    pub dir: PathBuf,
    /// The text itself.
    pub text: String,
}

impl Source {
    /// Reads `path`, or standard input when `path` is `-`.
    pub fn read(path: &Path) -> Result<Source, Located> {
        let name = path.display().to_string();
        let text = if name == "-" {
            std::io::read_to_string(std::io::stdin())
        } else {
            std::fs::read_to_string(path)
        }
        .map_err(|e| Located::file(&name, format!("cannot read: {e}")))?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() && name != "-" => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Ok(Source { name, dir, text })
    }

    /// A text embedded in the binary; relative paths resolve against the working directory.
    pub fn embedded(name: &str, text: &str) -> Source {
        Source {
            name: format!("<embedded: {name}>"),
            dir: PathBuf::from("."),
            text: text.to_string(),
        }
    }

    /// `path` resolved against this source's directory.
    pub fn resolve(&self, path: &str) -> PathBuf {
        let p = Path::new(path);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.dir.join(p)
        }
    }

    /// The 1-based line and column (in characters) of byte `offset`.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = self.text.get(..offset).unwrap_or(&self.text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        (line, column)
    }

    /// An error at byte `span.start` of this source.
    pub fn error_at(&self, span: Range<usize>, message: impl Into<String>) -> Located {
        let (line, column) = self.line_col(span.start);
        Located {
            file: self.name.clone(),
            position: Some((line, column)),
            message: message.into(),
        }
    }

    /// An error in this source without a position.
    pub fn error(&self, message: impl Into<String>) -> Located {
        Located::file(&self.name, message)
    }

    /// Deserializes the whole text as TOML, errors located in the text.
    pub fn toml<T: serde::de::DeserializeOwned>(&self) -> Result<T, Located> {
        toml::from_str(&self.text).map_err(|e| match e.span() {
            Some(span) => self.error_at(span, e.message().to_string()),
            None => self.error(e.message().to_string()),
        })
    }

    /// Deserializes the whole text as JSON, errors located in the text.
    pub fn json<T: serde::de::DeserializeOwned>(&self) -> Result<T, Located> {
        serde_json::from_str(&self.text).map_err(|e| json_error(&self.name, &e))
    }

    /// Deserializes as JSON when the name ends in `.json`, else as TOML.
    pub fn json_or_toml<T: serde::de::DeserializeOwned>(&self) -> Result<T, Located> {
        let looks_json = self.name.ends_with(".json")
            || (self.name == "-" && self.text.trim_start().starts_with('{'));
        if looks_json {
            self.json()
        } else {
            self.toml()
        }
    }
}

/// A serde_json error as a located one.
pub fn json_error(file: &str, e: &serde_json::Error) -> Located {
    let text = e.to_string();
    let message = text
        .rsplit_once(" at line ")
        .map_or(text.as_str(), |(m, _)| m)
        .to_string();
    Located {
        file: file.to_string(),
        position: (e.line() > 0).then(|| (e.line(), e.column())),
        message,
    }
}

/// An error in a user's input: `file:line:column: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located {
    /// The file's name as shown to the user.
    pub file: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// What is wrong, possibly over several lines.
    pub message: String,
}

impl Located {
    /// An error about a whole file.
    pub fn file(file: &str, message: impl Into<String>) -> Located {
        Located {
            file: file.to_string(),
            position: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Located {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some((line, column)) => write!(f, "{}:{line}:{column}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for Located {}

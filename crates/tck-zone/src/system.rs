//! The declarations of a TChecker file, restricted to the subset Marmot
//! emits (see the crate docs): `system`, `event`, `clock:1:x`,
//! `int:1:min:max:init:v`, `process`, `location` with `initial:`,
//! `urgent:`, `invariant:` and `labels:`, and `edge` with `provided:` and
//! `do:`. Everything else (`sync`, `committed:`, arrays, unknown attributes)
//! is refused with its line and column rather than guessed at. As in
//! TChecker, every name is declared before it is used, `#` starts a comment,
//! and an attribute list is a `:`-separated list of `key:value` pairs.

use std::collections::HashMap;

use crate::expr::{parse_guard, parse_statements, Guard, Statement, Var};

/// A syntax error at a byte offset of the text being parsed.
#[derive(Debug)]
pub(crate) struct Syntax {
    offset: usize,
    message: String,
}

impl Syntax {
    /// An error at `offset`.
    pub(crate) fn at(offset: usize, message: impl Into<String>) -> Syntax {
        Syntax {
            offset,
            message: message.into(),
        }
    }
}

/// A located error in a TChecker file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, column {column}: {message}")]
pub struct ParseError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

/// A bounded integer variable `int:1:min:max:init:name`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IntVar {
    /// Its name.
    pub name: String,
    /// The least value.
    pub min: i64,
    /// The greatest value.
    pub max: i64,
    /// The initial value.
    pub init: i64,
}

/// A location of a process.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// Its name.
    pub name: String,
    /// `initial:`.
    pub initial: bool,
    /// `urgent:`: no time may elapse while a process is here.
    pub urgent: bool,
    /// `invariant:`.
    pub invariant: Guard,
    /// `labels:`.
    pub labels: Vec<String>,
}

/// An edge of a process.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    /// The target location's index in the process.
    pub target: usize,
    /// `provided:`.
    pub guard: Guard,
    /// `do:`, executed in order.
    pub statements: Vec<Statement>,
}

/// A process: its locations and, per location, the edges leaving it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Process {
    /// Its name.
    pub name: String,
    /// Its locations.
    pub locations: Vec<Location>,
    /// `edges[l]`: the edges leaving location `l`.
    pub edges: Vec<Vec<Edge>>,
}

/// A parsed system: the asynchronous product of its processes over shared
/// clocks and integer variables (no `sync`: every edge is a local action).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct System {
    /// `system:NAME`.
    pub name: String,
    /// The clocks, in order (DBM index `i + 1` for clock `i`).
    pub clocks: Vec<String>,
    /// The integer variables.
    pub ints: Vec<IntVar>,
    /// The processes.
    pub processes: Vec<Process>,
}

#[derive(Default)]
struct Builder {
    name: Option<String>,
    events: Vec<String>,
    vars: HashMap<String, Var>,
    clocks: Vec<String>,
    ints: Vec<IntVar>,
    processes: Vec<Process>,
    process_lines: Vec<usize>,
    /// `(process, location name)` → location index.
    locations: HashMap<(usize, String), usize>,
}

/// Parses a TChecker file of the subset.
///
/// # Errors
/// A [`ParseError`] at the first declaration outside the subset or ill-formed.
pub fn parse(text: &str) -> Result<System, ParseError> {
    let mut b = Builder::default();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        if line.trim().is_empty() {
            continue;
        }
        let indent = line.len() - line.trim_start().len();
        b.declaration(line.trim(), n + 1)
            .map_err(|e| located(raw, n + 1, indent + e.offset, e.message))?;
    }
    b.finish()
}

fn located(raw: &str, line: usize, offset: usize, message: String) -> ParseError {
    let column = raw[..offset.min(raw.len())].chars().count() + 1;
    ParseError {
        line,
        column,
        message,
    }
}

/// Whether `s` is a TChecker identifier.
fn is_ident(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
}

impl Builder {
    fn declaration(&mut self, line: &str, number: usize) -> Result<(), Syntax> {
        let (head, attrs) = match line.find('{') {
            Some(i) => {
                let body = &line[i + 1..];
                let Some(body) = body.strip_suffix('}') else {
                    return Err(Syntax::at(
                        line.len(),
                        "expected `}` at the end of the declaration",
                    ));
                };
                (&line[..i], Some((body, i + 1)))
            }
            None => (line, None),
        };
        let fields = split_fields(head);
        let kind = fields[0].0;
        if self.name.is_none() && kind != "system" {
            return Err(Syntax::at(0, "the first declaration must be `system:NAME`"));
        }
        if attrs.is_some() && !matches!(kind, "location" | "edge") {
            return Err(Syntax::at(
                head.len(),
                format!("`{kind}` takes no attributes"),
            ));
        }
        let attrs = match attrs {
            Some((body, at)) => split_attributes(body, at)?,
            None => Vec::new(),
        };
        match kind {
            "system" => self.system(&fields),
            "event" => self.event(&fields),
            "clock" => self.clock(&fields),
            "int" => self.int(&fields),
            "process" => self.process(&fields, number),
            "location" => self.location(&fields, &attrs),
            "edge" => self.edge(&fields, &attrs),
            "sync" => Err(Syntax::at(
                0,
                "`sync` is outside the subset (every event is asynchronous)",
            )),
            other => Err(Syntax::at(0, format!("unknown declaration `{other}`"))),
        }
    }

    fn system(&mut self, f: &[(&str, usize)]) -> Result<(), Syntax> {
        arity(f, 2, "system:NAME")?;
        if self.name.is_some() {
            return Err(Syntax::at(0, "a second `system` declaration"));
        }
        self.name = Some(ident(f[1])?.to_string());
        Ok(())
    }

    fn event(&mut self, f: &[(&str, usize)]) -> Result<(), Syntax> {
        arity(f, 2, "event:NAME")?;
        let name = ident(f[1])?;
        if self.events.iter().any(|e| e == name) {
            return Err(Syntax::at(f[1].1, format!("event `{name}` declared twice")));
        }
        self.events.push(name.to_string());
        Ok(())
    }

    fn clock(&mut self, f: &[(&str, usize)]) -> Result<(), Syntax> {
        arity(f, 3, "clock:1:NAME")?;
        size_one(f[1])?;
        let name = self.fresh_var(f[2])?;
        self.vars
            .insert(name.clone(), Var::Clock(self.clocks.len()));
        self.clocks.push(name);
        Ok(())
    }

    fn int(&mut self, f: &[(&str, usize)]) -> Result<(), Syntax> {
        arity(f, 6, "int:1:MIN:MAX:INIT:NAME")?;
        size_one(f[1])?;
        let [min, max, init] = [f[2], f[3], f[4]].map(integer);
        let (min, max, init) = (min?, max?, init?);
        if !(min <= init && init <= max) {
            return Err(Syntax::at(f[2].1, "expected MIN <= INIT <= MAX"));
        }
        let name = self.fresh_var(f[5])?;
        self.vars.insert(name.clone(), Var::Int(self.ints.len()));
        self.ints.push(IntVar {
            name,
            min,
            max,
            init,
        });
        Ok(())
    }

    fn fresh_var(&self, f: (&str, usize)) -> Result<String, Syntax> {
        let name = ident(f)?;
        if self.vars.contains_key(name) || name == "nop" {
            return Err(Syntax::at(f.1, format!("variable `{name}` declared twice")));
        }
        Ok(name.to_string())
    }

    fn process(&mut self, f: &[(&str, usize)], number: usize) -> Result<(), Syntax> {
        arity(f, 2, "process:NAME")?;
        let name = ident(f[1])?;
        if self.processes.iter().any(|p| p.name == name) {
            return Err(Syntax::at(
                f[1].1,
                format!("process `{name}` declared twice"),
            ));
        }
        self.processes.push(Process {
            name: name.to_string(),
            locations: Vec::new(),
            edges: Vec::new(),
        });
        self.process_lines.push(number);
        Ok(())
    }

    fn process_index(&self, f: (&str, usize)) -> Result<usize, Syntax> {
        self.processes
            .iter()
            .position(|p| p.name == f.0)
            .ok_or_else(|| Syntax::at(f.1, format!("undeclared process `{}`", f.0)))
    }

    fn location_index(&self, p: usize, f: (&str, usize)) -> Result<usize, Syntax> {
        self.locations
            .get(&(p, f.0.to_string()))
            .copied()
            .ok_or_else(|| {
                Syntax::at(
                    f.1,
                    format!(
                        "undeclared location `{}` of process `{}`",
                        f.0, self.processes[p].name
                    ),
                )
            })
    }

    fn location(&mut self, f: &[(&str, usize)], attrs: &[Attr]) -> Result<(), Syntax> {
        arity(f, 3, "location:PROCESS:NAME{ATTRIBUTES}")?;
        let p = self.process_index(f[1])?;
        let name = ident(f[2])?;
        if self.location_index(p, f[2]).is_ok() {
            return Err(Syntax::at(
                f[2].1,
                format!("location `{name}` declared twice"),
            ));
        }
        let mut loc = Location {
            name: name.to_string(),
            ..Location::default()
        };
        for a in unique(attrs)? {
            match a.key {
                "initial" => loc.initial = flag(a)?,
                "urgent" => loc.urgent = flag(a)?,
                "invariant" => loc.invariant = self.guard(a)?,
                "labels" => loc.labels = labels(a)?,
                "committed" => {
                    return Err(Syntax::at(a.key_at, "`committed:` is outside the subset"))
                }
                other => {
                    return Err(Syntax::at(
                        a.key_at,
                        format!("location attribute `{other}` is outside the subset"),
                    ))
                }
            }
        }
        let process = &mut self.processes[p];
        self.locations
            .insert((p, loc.name.clone()), process.locations.len());
        process.locations.push(loc);
        process.edges.push(Vec::new());
        Ok(())
    }

    fn edge(&mut self, f: &[(&str, usize)], attrs: &[Attr]) -> Result<(), Syntax> {
        arity(f, 5, "edge:PROCESS:SOURCE:TARGET:EVENT{ATTRIBUTES}")?;
        let p = self.process_index(f[1])?;
        let source = self.location_index(p, f[2])?;
        let target = self.location_index(p, f[3])?;
        if !self.events.iter().any(|e| e == f[4].0) {
            return Err(Syntax::at(f[4].1, format!("undeclared event `{}`", f[4].0)));
        }
        let mut edge = Edge {
            target,
            guard: Guard::default(),
            statements: Vec::new(),
        };
        for a in unique(attrs)? {
            match a.key {
                "provided" => edge.guard = self.guard(a)?,
                "do" => {
                    let vars = &self.vars;
                    edge.statements = parse_statements(a.value, &|n| vars.get(n).copied())
                        .map_err(|e| Syntax::at(a.value_at + e.offset, e.message))?
                }
                other => {
                    return Err(Syntax::at(
                        a.key_at,
                        format!("edge attribute `{other}` is outside the subset"),
                    ))
                }
            }
        }
        self.processes[p].edges[source].push(edge);
        Ok(())
    }

    fn guard(&self, a: &Attr) -> Result<Guard, Syntax> {
        let vars = &self.vars;
        parse_guard(a.value, &|n| vars.get(n).copied())
            .map_err(|e| Syntax::at(a.value_at + e.offset, e.message))
    }

    fn finish(self) -> Result<System, ParseError> {
        let Some(name) = self.name else {
            return Err(ParseError {
                line: 1,
                column: 1,
                message: "no `system` declaration".into(),
            });
        };
        for (p, line) in self.processes.iter().zip(&self.process_lines) {
            if !p.locations.iter().any(|l| l.initial) {
                return Err(ParseError {
                    line: *line,
                    column: 1,
                    message: format!("process `{}` has no initial location", p.name),
                });
            }
        }
        Ok(System {
            name,
            clocks: self.clocks,
            ints: self.ints,
            processes: self.processes,
        })
    }
}

/// The `:`-separated fields of a declaration head with their offsets.
fn split_fields(head: &str) -> Vec<(&str, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for part in head.split(':') {
        out.push((part.trim(), start + (part.len() - part.trim_start().len())));
        start += part.len() + 1;
    }
    out
}

fn arity(f: &[(&str, usize)], n: usize, shape: &str) -> Result<(), Syntax> {
    if f.len() != n {
        return Err(Syntax::at(0, format!("expected `{shape}`")));
    }
    Ok(())
}

fn ident(f: (&str, usize)) -> Result<&str, Syntax> {
    if is_ident(f.0) {
        Ok(f.0)
    } else {
        Err(Syntax::at(f.1, format!("`{}` is not an identifier", f.0)))
    }
}

fn integer(f: (&str, usize)) -> Result<i64, Syntax> {
    f.0.parse()
        .map_err(|_| Syntax::at(f.1, format!("`{}` is not an integer", f.0)))
}

fn size_one(f: (&str, usize)) -> Result<(), Syntax> {
    if f.0 != "1" {
        return Err(Syntax::at(
            f.1,
            "arrays (size other than 1) are outside the subset",
        ));
    }
    Ok(())
}

/// One `key:value` attribute with the offsets of its key and value in the line.
struct Attr<'a> {
    key: &'a str,
    key_at: usize,
    value: &'a str,
    value_at: usize,
}

/// `key:value : key:value …` (values may be empty, never contain `:`).
fn split_attributes(body: &str, at: usize) -> Result<Vec<Attr<'_>>, Syntax> {
    if body.trim().is_empty() {
        return Ok(Vec::new());
    }
    let parts = split_fields(body);
    if !parts.len().is_multiple_of(2) {
        return Err(Syntax::at(
            at,
            "attributes must be `key:value` pairs separated by `:`",
        ));
    }
    let mut out = Vec::new();
    for pair in parts.chunks(2) {
        let (key, key_at) = pair[0];
        if !is_ident(key) {
            return Err(Syntax::at(
                at + key_at,
                format!("`{key}` is not an attribute key"),
            ));
        }
        out.push(Attr {
            key,
            key_at: at + key_at,
            value: pair[1].0,
            value_at: at + pair[1].1,
        });
    }
    Ok(out)
}

fn unique<'a, 'b>(attrs: &'b [Attr<'a>]) -> Result<&'b [Attr<'a>], Syntax> {
    for (i, a) in attrs.iter().enumerate() {
        if attrs[..i].iter().any(|b| b.key == a.key) {
            return Err(Syntax::at(
                a.key_at,
                format!("attribute `{}` given twice", a.key),
            ));
        }
    }
    Ok(attrs)
}

/// `labels:L1,L2,…` (an empty value: no label).
fn labels(a: &Attr) -> Result<Vec<String>, Syntax> {
    if a.value.is_empty() {
        return Ok(Vec::new());
    }
    a.value
        .split(',')
        .map(|l| ident((l.trim(), a.value_at)).map(str::to_string))
        .collect()
}

fn flag(a: &Attr) -> Result<bool, Syntax> {
    if !a.value.is_empty() {
        return Err(Syntax::at(
            a.value_at,
            format!("`{}:` takes no value", a.key),
        ));
    }
    Ok(true)
}

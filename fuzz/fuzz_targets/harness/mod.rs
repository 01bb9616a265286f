//! The shared harness of the scenario fuzz targets: structured mutations of
//! the valid scenario files in `scenarios/`, run in process through the
//! `marmot` library's scenario code, as `marmot run` runs them (see
//! `docs/fuzzing.md`).
//!
//! The input bytes pick a seed file and drive 1-4 mutations of its TOML
//! tree: walk to a table entry or array element, then replace it by a
//! hostile value (zero, negative, tiny, huge, `nan`, `inf`, an empty array, a
//! malformed expression...), scale or negate a number, delete a key,
//! duplicate or drop an array element. The mutated file is printed back to
//! TOML and run. Asserts: no panic (libFuzzer reports it), no hang or
//! unbounded memory (`-timeout`, `-rss_limit_mb`), and every error has a
//! message.

use toml::{Table, Value};

use crate::{input, scenario};

/// The bytes as a stream of choices; zeros once exhausted.
pub struct Choices<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Choices<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Choices { data, at: 0 }
    }
    pub fn byte(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (usize::from(self.byte()) << 8 | usize::from(self.byte())) % n
        }
    }
}

/// Numbers worth trying in any numeric field.
const FLOATS: &[f64] = &[
    0.0, -0.0, -1.0, 1.0, 0.5, 2.0, -0.5, 1e-300, 1e-9, 1e5, 1e9, 1e15, 1e308, -1e308,
    f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 3.0, 10.0, 100.0,
];
const INTEGERS: &[i64] = &[0, -1, 1, 2, 3, 7, 100, 1_000_000, i64::MAX, i64::MIN, 1 << 40];
const STRINGS: &[&str] = &[
    "", "1/0", "x1/(x1-x1)", "2^10000", "exp(1000*x1)", "pi", "x9", "u9", "1e3", "0/0",
    "sqrt(-1)", "ln(0)", "(", "p U[10,10.5] q", "F[0,1e9] a", "G[0,0] a", "-1", "x1", "nan",
];

fn hostile(c: &mut Choices<'_>, like: &Value) -> Value {
    match c.below(8) {
        0 | 1 => Value::Float(FLOATS[c.below(FLOATS.len())]),
        2 => Value::Integer(INTEGERS[c.below(INTEGERS.len())]),
        3 => Value::String(STRINGS[c.below(STRINGS.len())].into()),
        4 => Value::Array(Vec::new()),
        5 => match like {
            // Scale or negate a number, keep its type.
            Value::Float(f) => Value::Float(f * FLOATS[c.below(FLOATS.len())]),
            Value::Integer(i) => Value::Integer(i.saturating_mul(INTEGERS[c.below(INTEGERS.len())])),
            Value::String(s) => Value::String(format!("{s}{}", ["/0", "^1e6", "*1e308", " & x", ")"][c.below(5)])),
            Value::Array(a) => {
                let mut a = a.clone();
                if let Some(first) = a.first().cloned() {
                    a.push(first);
                }
                Value::Array(a)
            }
            other => other.clone(),
        },
        6 => Value::Boolean(c.byte() % 2 == 0),
        _ => match like {
            Value::Float(f) => Value::Float(-f),
            Value::Integer(i) => Value::Integer(i.wrapping_neg()),
            _ => Value::Float(FLOATS[c.below(FLOATS.len())]),
        },
    }
}

/// One mutation somewhere in `table`.
fn mutate_table(t: &mut Table, c: &mut Choices<'_>, depth: usize) {
    let keys: Vec<String> = t.keys().filter(|k| k.as_str() != "kind").cloned().collect();
    if keys.is_empty() {
        return;
    }
    let key = &keys[c.below(keys.len())];
    let op = c.below(10);
    if op == 0 && depth > 0 {
        t.remove(key);
        return;
    }
    let v = t.get_mut(key).expect("key");
    mutate_value(v, c, depth + 1, op);
}

fn mutate_value(v: &mut Value, c: &mut Choices<'_>, depth: usize, op: usize) {
    match v {
        Value::Table(t) if op >= 3 => mutate_table(t, c, depth),
        Value::Array(a) if !a.is_empty() && op >= 3 => {
            let i = c.below(a.len());
            match c.below(8) {
                0 => {
                    a.remove(i);
                }
                1 => {
                    let e = a[i].clone();
                    a.push(e);
                }
                _ => {
                    let op = c.below(10);
                    mutate_value(&mut a[i], c, depth + 1, op);
                }
            }
        }
        _ => *v = hostile(c, v),
    }
}

/// The mutated scenario text, from one of `seeds` (file texts).
pub fn mutated(seeds: &[&str], data: &[u8]) -> Option<String> {
    let mut c = Choices::new(data);
    let seed = seeds[c.below(seeds.len())];
    let mut table: Table = toml::from_str(seed).ok()?;
    for _ in 0..1 + c.below(4) {
        mutate_table(&mut table, &mut c, 0);
    }
    Some(toml::to_string(&table).ok()?)
}

/// Runs `text` as a scenario file; `cap` may shorten long but legal runs
/// first (a fuzzer must not spend minutes on one valid input).
pub fn run(text: &str, max_states: Option<usize>) {
    let source = input::Source::embedded("fuzz.toml", text);
    let options = scenario::RunOptions {
        semantics: None,
        write_files: true,
        max_states,
        max_memory: Some(1024),
        quiet: true,
    };
    match scenario::run(&source, options) {
        Ok(report) => {
            let _ = serde_json::to_string(&report.summary).expect("summary serialises");
        }
        Err(e) => assert!(!e.message.is_empty(), "an error without a message"),
    }
}

/// The body of every scenario target: mutate one of `seeds` by `data`,
/// `shorten` the parsed result, run it with `max_states`.
pub fn fuzz(seeds: &[&str], data: &[u8], shorten: fn(&mut Table), max_states: Option<usize>) {
    let Some(text) = mutated(seeds, data) else { return };
    let Ok(mut t) = toml::from_str::<Table>(&text) else { return };
    shorten(&mut t);
    run(&toml::to_string(&t).expect("toml"), max_states);
}

/// Caps `key` (a number) of every table of the array `array`.
pub fn cap_each(t: &mut Table, array: &str, key: &str, max: f64) {
    if let Some(Value::Array(a)) = t.get_mut(array) {
        for e in a.iter_mut() {
            if let Value::Table(e) = e {
                cap_in(e, key, max);
            }
        }
    }
}

/// Sets `table.key` to `value` (creating the table), capping a larger value.
pub fn set(t: &mut Table, table: &str, key: &str, value: f64) {
    if let Value::Table(s) = t.entry(table).or_insert_with(|| Value::Table(Table::new())) {
        s.entry(key).or_insert(Value::Float(value));
        cap_in(s, key, value);
    }
}

/// Caps `table.key` (a number) at `max`.
pub fn cap(t: &mut Table, table: &str, key: &str, max: f64) {
    if let Some(Value::Table(s)) = t.get_mut(table) {
        cap_in(s, key, max);
    }
}

/// Caps `key` (a number) of `s` at `max`.
fn cap_in(s: &mut Table, key: &str, max: f64) {
    match s.get(key) {
        Some(Value::Float(f)) if *f > max => {
            s.insert(key.into(), Value::Float(max));
        }
        Some(Value::Integer(i)) if *i as f64 > max => {
            s.insert(key.into(), Value::Integer(max as i64));
        }
        _ => {}
    }
}

/// `duration` capped at `periods` times `sampling` (or `1/output_rate`).
pub fn cap_duration(t: &mut Table, step_key: &str, periods: f64, rate: bool) {
    let step = match t.get("simulation").and_then(|s| s.get(step_key)) {
        Some(Value::Float(f)) => *f,
        Some(Value::Integer(i)) => *i as f64,
        _ => if rate { 100.0 } else { return },
    };
    let step = if rate { 1.0 / step } else { step };
    if step.is_finite() && step > 0.0 {
        cap(t, "simulation", "duration", periods * step);
    }
}

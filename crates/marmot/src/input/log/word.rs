//! Propositions over a log's samples: `NAME=PREDICATE`, the predicate a
//! [`dynamics::expr::Predicate`] over the log's columns; the timed word
//! (Def. 2.10) of a log has one letter per sample, at the sample's time,
//! holding the propositions whose predicates are true there.

use dynamics::expr::Predicate;
use mitl::{Letter, TimedWord};

use super::Log;

/// A proposition defined by a predicate.
#[derive(Clone, Debug)]
pub struct Proposition {
    /// Its name in the formula.
    pub name: String,
    predicate: Predicate,
}

impl Proposition {
    /// Reads `NAME=PREDICATE` over `columns`.
    ///
    /// # Errors
    /// A message naming the definition: no `=`, a name that is no
    /// proposition of MITL (`[A-Za-z_][A-Za-z0-9_]*`), or the predicate's
    /// error with its column in `definition`.
    pub fn parse(definition: &str, columns: &[String]) -> Result<Proposition, String> {
        let (name, text) = definition
            .split_once('=')
            .ok_or_else(|| format!("`{definition}`: expected NAME=PREDICATE"))?;
        let name = name.trim();
        let is_name = name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !is_name {
            return Err(format!(
                "`{definition}`: `{name}` is not a proposition name"
            ));
        }
        let predicate = Predicate::new(text, columns).map_err(|e| {
            let column = e.column().map_or(0, |c| c + definition.len() - text.len());
            let kind = match &e {
                dynamics::expr::ExprError::At { kind, .. } => kind.to_string(),
                other => other.to_string(),
            };
            format!("`{definition}`, column {column}: {kind}")
        })?;
        Ok(Proposition {
            name: name.to_string(),
            predicate,
        })
    }
}

/// The timed word of `log` under `props`: one letter per sample.
///
/// # Errors
/// When the log has no sample.
pub fn word(log: &Log, props: &[Proposition]) -> Result<TimedWord, String> {
    let letters = log
        .times
        .iter()
        .zip(&log.rows)
        .map(|(&t, row)| {
            let holding = props.iter().filter(|p| p.predicate.holds(row));
            Letter::new(holding.map(|p| p.name.clone()), t)
        })
        .collect();
    TimedWord::finite(letters).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log() -> Log {
        Log {
            columns: vec!["t".into(), "dist".into()],
            time_column: Some(0),
            times: ["0", "0.5", "1"].map(|t| t.parse().expect("time")).to_vec(),
            rows: vec![vec![0.0, 1.0], vec![0.5, 0.2], vec![1.0, f64::NAN]],
        }
    }

    #[test]
    fn one_letter_per_sample_with_the_propositions_that_hold() {
        let l = log();
        let near = Proposition::parse("near = dist < 0.3", &l.columns).expect("valid");
        let far = Proposition::parse("far=dist>=0.3", &l.columns).expect("valid");
        let w = word(&l, &[near, far]).expect("word");
        let letters: Vec<(String, Vec<String>)> = w
            .prefix()
            .iter()
            .map(|l| (l.time.to_string(), l.props.iter().cloned().collect()))
            .collect();
        assert_eq!(
            letters,
            [
                ("0".into(), vec!["far".to_string()]),
                ("0.5".into(), vec!["near".to_string()]),
                ("1".into(), vec![]),
            ]
        );
    }

    #[test]
    fn bad_definitions_name_the_place() {
        let columns = log().columns;
        let e = |d: &str| Proposition::parse(d, &columns).expect_err("bad");
        assert_eq!(e("near"), "`near`: expected NAME=PREDICATE");
        assert_eq!(
            e("2x=dist<1"),
            "`2x=dist<1`: `2x` is not a proposition name"
        );
        let unknown = e("near=dst < 1");
        assert!(
            unknown.starts_with("`near=dst < 1`, column 6: unknown"),
            "{unknown}"
        );
    }
}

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
    /// Reads `NAME=PREDICATE` over `columns`, each read by its
    /// [`identifier`].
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
        let predicate = Predicate::new(text, &identifiers(columns)).map_err(|e| {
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

/// The name a predicate reads a column by: its own where it is an
/// identifier (`[A-Za-z_][A-Za-z0-9_]*`), else with `_` for every other
/// character and before a leading digit, so that Marmot's
/// `distances.csv` column `robot1-robot2` is `robot1_robot2`.
pub fn identifier(column: &str) -> String {
    let mut name: String = column
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
        name.insert(0, '_');
    }
    name
}

/// The [`identifier`] of every column; a column whose identifier another
/// column already has keeps its own name (so no name reads two columns).
fn identifiers(columns: &[String]) -> Vec<String> {
    let mut taken: std::collections::HashSet<String> = columns.iter().cloned().collect();
    columns
        .iter()
        .map(|c| {
            let id = identifier(c);
            if id == *c || !taken.insert(id.clone()) {
                c.clone()
            } else {
                id
            }
        })
        .collect()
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
    fn columns_that_are_no_identifiers_are_read_by_their_identifier() {
        let columns: Vec<String> = ["t", "robot1-robot2", "a_b", "a-b", "2nd"]
            .map(String::from)
            .to_vec();
        assert_eq!(
            identifiers(&columns),
            ["t", "robot1_robot2", "a_b", "a-b", "_2nd"]
        );
        let far =
            Proposition::parse("far = robot1_robot2 > 0.8 && _2nd < 1", &columns).expect("valid");
        assert!(far.predicate.holds(&[0.0, 1.0, 0.0, 0.0, 0.5]));
        assert!(!far.predicate.holds(&[0.0, 0.5, 0.0, 0.0, 0.5]));
        // `a-b` would read as `a_b`, another column's name: it is not renamed.
        let e = Proposition::parse("p = a - b > 0", &columns).expect_err("no column a");
        assert!(e.contains("unknown"), "{e}");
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

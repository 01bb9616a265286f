//! Runs of a WTS as users name them: state names, optionally with the action
//! that enters each state, and the inline syntax `s0 s1 (s2 s1)` where the
//! parenthesised tail is the cycle.

use mitl::Step;
use serde::Deserialize;

/// One step as written: `"s1"` or `{ state = "s1", action = "go" }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RawStep {
    /// A state entered by whichever transition leads there.
    State(String),
    /// A state entered by a named action.
    WithAction {
        /// The state entered.
        state: String,
        /// The action taken.
        action: String,
    },
}

impl RawStep {
    /// The library's step.
    pub fn step(&self) -> Step {
        match self {
            RawStep::State(s) => Step::to(s.clone()),
            RawStep::WithAction { state, action } => Step {
                state: state.clone(),
                action: Some(action.clone()),
            },
        }
    }
}

/// A run as written: a prefix and a cycle (empty for a finite run).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    /// Steps visited once.
    #[serde(default)]
    pub prefix: Vec<RawStep>,
    /// Steps repeated forever.
    #[serde(default)]
    pub cycle: Vec<RawStep>,
}

impl RawRun {
    /// `(prefix, cycle)` as library steps.
    pub fn steps(&self) -> (Vec<Step>, Vec<Step>) {
        (
            self.prefix.iter().map(RawStep::step).collect(),
            self.cycle.iter().map(RawStep::step).collect(),
        )
    }

    /// Parses `s0 s1 (s2 s1)`: names separated by white space, the cycle in
    /// one pair of parentheses at the end; without parentheses the run is finite.
    pub fn parse_inline(text: &str) -> Result<RawRun, String> {
        let spaced = text.replace('(', " ( ").replace(')', " ) ");
        let mut run = RawRun::default();
        let mut in_cycle = false;
        let mut closed = false;
        for token in spaced.split_whitespace() {
            match token {
                "(" if in_cycle || closed => return Err("only one `(`…`)` cycle is allowed".into()),
                "(" => in_cycle = true,
                ")" if !in_cycle => return Err("`)` without a matching `(`".into()),
                ")" => {
                    in_cycle = false;
                    closed = true;
                }
                _ if closed => {
                    return Err(format!(
                        "`{token}` after the cycle: the cycle must come last"
                    ))
                }
                name if in_cycle => run.cycle.push(RawStep::State(name.to_string())),
                name => run.prefix.push(RawStep::State(name.to_string())),
            }
        }
        if in_cycle {
            return Err("the cycle's `(` is not closed".into());
        }
        if closed && run.cycle.is_empty() {
            return Err("the cycle `()` is empty".into());
        }
        if run.prefix.is_empty() && run.cycle.is_empty() {
            return Err("the run names no state".into());
        }
        Ok(run)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_runs() {
        let r = RawRun::parse_inline("s0 (s1 s2)").expect("valid");
        let (p, c) = r.steps();
        assert_eq!(p, vec![Step::to("s0")]);
        assert_eq!(c, vec![Step::to("s1"), Step::to("s2")]);
        assert!(RawRun::parse_inline("s0 (s1) s2").is_err());
        assert!(RawRun::parse_inline("(s1").is_err());
        assert!(RawRun::parse_inline("()").is_err());
        assert!(RawRun::parse_inline("").is_err());
    }
}

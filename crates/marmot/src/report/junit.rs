//! `--junit FILE`: the run as a JUnit XML report, one test case per checked
//! formula, guarantee or constraint family, so that CI systems (GitLab,
//! GitHub, Jenkins) show them as tests.

use std::fmt::Write as _;
use std::time::Duration;

/// One checked item of a run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Case {
    /// The family it belongs to (`formulas`, `collisions`, `envelopes`,
    /// `tasks`, ...): the test case's class name.
    pub family: String,
    /// What was checked, unique within its family.
    pub name: String,
    /// Why it failed; `None` when it passed.
    pub failure: Option<String>,
}

impl Case {
    /// A case that passed when `failure` is `None`.
    pub fn new(family: &str, name: impl Into<String>, failure: Option<String>) -> Case {
        Case {
            family: family.to_string(),
            name: name.into(),
            failure,
        }
    }
}

/// The JUnit XML of `cases`, in one test suite named `suite` that took `wall`.
pub fn junit(suite: &str, cases: &[Case], wall: Duration) -> String {
    let failures = cases.iter().filter(|c| c.failure.is_some()).count();
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let head = format!(
        "name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" time=\"{:.3}\"",
        escape(suite),
        cases.len(),
        wall.as_secs_f64()
    );
    let _ = writeln!(xml, "<testsuites {head}>");
    let _ = writeln!(xml, "  <testsuite {head}>");
    for case in cases {
        let attributes = format!(
            "classname=\"{}\" name=\"{}\"",
            escape(&case.family),
            escape(&case.name)
        );
        match &case.failure {
            None => {
                let _ = writeln!(xml, "    <testcase {attributes}/>");
            }
            Some(why) => {
                let _ = writeln!(xml, "    <testcase {attributes}>");
                let _ = writeln!(
                    xml,
                    "      <failure message=\"{}\">{}</failure>",
                    escape(first_line(why)),
                    escape(why)
                );
                let _ = writeln!(xml, "    </testcase>");
            }
        }
    }
    xml.push_str("  </testsuite>\n</testsuites>\n");
    xml
}

fn first_line(text: &str) -> &str {
    text.lines().next().unwrap_or("")
}

/// `text` as XML character data or attribute value; characters XML 1.0 cannot
/// carry (controls other than tab and newline) become `?`.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' => out.push_str("&#9;"),
            c if c.is_control() => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_in_names_and_messages_is_escaped() {
        let cases = [
            Case::new("formulas", "G (a -> F[0,2] b) & \"c\"", None),
            Case::new("tasks", "robot<1>", Some("violated\nat t = 3".into())),
        ];
        let xml = junit("monitor", &cases, Duration::from_millis(20));
        assert!(xml.contains("tests=\"2\" failures=\"1\""));
        assert!(xml.contains("name=\"G (a -&gt; F[0,2] b) &amp; &quot;c&quot;\""));
        assert!(xml.contains("<failure message=\"violated\">violated&#10;at t = 3</failure>"));
        assert!(!xml.contains("robot<1>"));
    }
}

//! The command line every bench binary that prints progress shares.

use crate::Printer;

/// A bench binary's arguments: `--quiet` (no progress lines) taken out,
/// and cargo's own `--bench` flag dropped; the rest, in order, is the
/// bench's to read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BenchArgs {
    /// `--quiet` was given.
    pub quiet: bool,
    /// The other arguments.
    pub rest: Vec<String>,
}

impl BenchArgs {
    /// Splits `args` (without the program's name).
    pub fn parse(args: impl IntoIterator<Item = String>) -> BenchArgs {
        let (quiet, rest): (Vec<String>, Vec<String>) = args
            .into_iter()
            .filter(|a| a != "--bench")
            .partition(|a| a == "--quiet");
        BenchArgs {
            quiet: !quiet.is_empty(),
            rest,
        }
    }

    /// This process's arguments.
    pub fn from_env() -> BenchArgs {
        BenchArgs::parse(std::env::args().skip(1))
    }

    /// Whether `flag` is among the other arguments.
    pub fn has(&self, flag: &str) -> bool {
        self.rest.iter().any(|a| a == flag)
    }

    /// The progress printer of the bench `title`: silent with `--quiet`.
    pub fn printer(&self, title: &str) -> Printer {
        Printer::start(title.to_string(), self.quiet)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> BenchArgs {
        BenchArgs::parse(args.iter().map(|a| a.to_string()))
    }

    #[test]
    fn quiet_is_taken_out_wherever_it_stands_and_cargo_s_flag_dropped() {
        let a = parse(&["4", "--quiet", "--bench", "--out", "f.json"]);
        assert!(a.quiet);
        assert_eq!(a.rest, ["4", "--out", "f.json"]);
        assert!(a.has("--out") && !a.has("--quiet") && !a.has("--bench"));
        let a = parse(&["--bench", "--no-explicit"]);
        assert!(!a.quiet);
        assert_eq!(a.rest, ["--no-explicit"]);
    }
}

//! Snapshots of what a user sees on bad input: every message names the file,
//! line and column where it applies, and the reason. Exit code 2, no panic.

mod common;

use common::{marmot_in, scratch, stderr};

/// Files of one bad scenario each, run from their own directory so that
/// messages show relative names.
const CASES: &[(&str, &str)] = &[
    ("unknown_key.toml", "kind = \"monitor\"\nsemantic = \"weak\"\n"),
    ("no_kind.toml", "name = \"x\"\n[[checks]]\nformula = \"p\"\n"),
    ("unknown_kind.toml", "kind = \"teleport\"\n"),
    ("not_toml.toml", "kind = \"monitor\n"),
    (
        "bad_formula.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 0 }]\n[[checks]]\nformula = \"G (p && F[0,5) q\"\nword = \"w\"\n",
    ),
    (
        "punctual.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 0 }]\n[[checks]]\nname = \"deadline\"\nformula = \"F[3,3] goal\"\nword = \"w\"\n",
    ),
    (
        "time_not_increasing.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 0 }, { time = 2 }, { time = 1.5 }]\n[[checks]]\nformula = \"p\"\nword = \"w\"\n",
    ),
    (
        "bad_time.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = \"3/0\" }]\n[[checks]]\nformula = \"p\"\nword = \"w\"\n",
    ),
    (
        "short_period.toml",
        "kind = \"monitor\"\n[words.w]\ncycle = [{ time = 0 }, { time = 2 }]\nperiod = 2\n[[checks]]\nformula = \"p\"\nword = \"w\"\n",
    ),
    (
        "bad_run.toml",
        "kind = \"monitor\"\n[wts.T]\ninitial = [\"a\"]\nstates = { a = [], b = [] }\ntransitions = [{ from = \"a\", to = \"b\", weight = 1 }]\n[[checks]]\nformula = \"p\"\nwts = \"T\"\nrun = \"a (b)\"\n",
    ),
    (
        "zero_weight.toml",
        "kind = \"monitor\"\n[wts.T]\ninitial = [\"a\"]\nstates = { a = [] }\ntransitions = [{ from = \"a\", to = \"a\", weight = 0 }]\n[[checks]]\nformula = \"p\"\nwts = \"T\"\nrun = \"(a)\"\n",
    ),
    (
        "no_target.toml",
        "kind = \"monitor\"\n[[checks]]\nformula = \"p\"\n",
    ),
    (
        "bad_expect.toml",
        "kind = \"monitor\"\n[words.w]\nprefix = [{ time = 0 }]\n[[checks]]\nformula = \"p\"\nword = \"w\"\nexpect = \"true\"\n",
    ),
    (
        "missing_file.toml",
        "kind = \"monitor\"\nwords.w = \"nowhere.json\"\n[[checks]]\nformula = \"p\"\nword = \"w\"\n",
    ),
];

#[test]
fn scenario_error_messages() {
    let dir = scratch("error_snapshots");
    let mut all = String::new();
    for (name, text) in CASES {
        std::fs::write(dir.join(name), text).expect("write case");
        let out = marmot_in(&dir, &["run", name], None);
        let stderr = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        all += &format!("--- {name}\n{stderr}");
    }
    insta::assert_snapshot!(all);
}

//! Small hand-written TChecker files whose verdicts follow from TChecker's
//! semantics by hand (each argued in its comment), and the located errors
//! for input outside the subset.

use tck_zone::{check, CheckError, Verdict};

fn verdict(text: &str, labels: &[&str]) -> Verdict {
    let labels: Vec<String> = labels.iter().map(|s| s.to_string()).collect();
    check(text, &labels, 100_000)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .verdict
}

fn error(text: &str) -> (usize, usize, String) {
    match check(text, &[], 1000) {
        Err(CheckError::Parse(e)) => (e.line, e.column, e.message),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

/// One process `P` with the given locations and edges, clocks `x`, `y`.
fn one(body: &str) -> String {
    format!("system:s\nevent:a\nclock:1:x\nclock:1:y\nprocess:P\n{body}")
}

#[test]
fn a_timed_loop_is_non_empty() {
    let t = one("location:P:l0{initial: : labels:acc}\nedge:P:l0:l0:a{provided:x>=1 : do:x=0}\n");
    assert_eq!(verdict(&t, &["acc"]), Verdict::NonEmpty);
    // No label asked: any reachable cycle.
    assert_eq!(verdict(&t, &[]), Verdict::NonEmpty);
}

#[test]
fn an_invariant_blocks_a_later_guard() {
    // x ≤ 2 in l0, so x ≥ 3 is never enabled and l1 is unreachable.
    let blocked = one(
        "location:P:l0{initial: : invariant:x<=2}\nlocation:P:l1{labels:acc}\n\
         edge:P:l0:l1:a{provided:x>=3}\nedge:P:l1:l1:a\n",
    );
    assert_eq!(verdict(&blocked, &["acc"]), Verdict::Empty);
    let open = blocked.replace("x>=3", "x>=2");
    assert_eq!(verdict(&open, &["acc"]), Verdict::NonEmpty);
}

#[test]
fn a_strict_invariant_excludes_its_bound() {
    // x < 2 in l0: x ≥ 2 is never enabled; x > 1 is (at x = 1.5).
    let t = one(
        "location:P:l0{initial: : invariant:x<2}\nlocation:P:l1{labels:acc}\n\
         edge:P:l0:l1:a{provided:x>=2}\nedge:P:l1:l1:a\n",
    );
    assert_eq!(verdict(&t, &["acc"]), Verdict::Empty);
    assert_eq!(
        verdict(&t.replace("x>=2", "x>1"), &["acc"]),
        Verdict::NonEmpty
    );
    // x > 1 and x < 2 together, after an exact x == 1: empty.
    let t = one("location:P:l0{initial:}\nlocation:P:l1{labels:acc}\n\
         edge:P:l0:l1:a{provided:x==1&&x>1}\nedge:P:l1:l1:a\n");
    assert_eq!(verdict(&t, &["acc"]), Verdict::Empty);
}

#[test]
fn no_time_passes_in_an_urgent_location() {
    // x stays 0 in the urgent l0.
    let t = one(
        "location:P:l0{initial: : urgent:}\nlocation:P:l1{labels:acc}\n\
         edge:P:l0:l1:a{provided:x>0}\nedge:P:l1:l1:a\n",
    );
    assert_eq!(verdict(&t, &["acc"]), Verdict::Empty);
    assert_eq!(
        verdict(&t.replace("x>0", "x>=0"), &["acc"]),
        Verdict::NonEmpty
    );
}

#[test]
fn an_urgent_process_stops_time_for_all() {
    // U stays urgent forever (with a self-loop): Q never sees x ≥ 1.
    let t = "system:s\nevent:a\nclock:1:x\n\
             process:U\nlocation:U:u0{initial: : urgent:}\nlocation:U:u1\nedge:U:u0:u0:a\n\
             process:Q\nlocation:Q:q0{initial:}\nlocation:Q:q1{labels:acc}\n\
             edge:Q:q0:q1:a{provided:x>=1}\nedge:Q:q1:q1:a{provided:x>=1 : do:x=0}\n";
    assert_eq!(verdict(t, &["acc"]), Verdict::Empty);
    // Once U may leave its urgent location, time flows.
    let t = t.replace("edge:U:u0:u0:a", "edge:U:u0:u1:a");
    assert_eq!(verdict(&t, &["acc"]), Verdict::NonEmpty);
}

#[test]
fn a_cycle_after_more_time_than_any_constant() {
    // y is never reset: l1 is reached after three 1-unit loops, and its loop
    // keeps y growing beyond every constant (the extrapolation folds it).
    let t = one("location:P:l0{initial:}\nlocation:P:l1{labels:acc}\n\
         edge:P:l0:l0:a{provided:x==1 : do:x=0}\nedge:P:l0:l1:a{provided:y>=3}\n\
         edge:P:l1:l1:a{provided:x==1 : do:x=0}\n");
    assert_eq!(verdict(&t, &["acc"]), Verdict::NonEmpty);
    // The same loop bounded by y ≤ 5 runs at most a few times.
    let bounded = t.replace(
        "edge:P:l1:l1:a{provided:x==1 : do:x=0}",
        "edge:P:l1:l1:a{provided:x==1&&y<=5 : do:x=0}",
    );
    assert_eq!(verdict(&bounded, &["acc"]), Verdict::Empty);
}

#[test]
fn zeno_cycles_count_as_couvscc_counts_them() {
    // Each loop needs x ≥ 1 since its last reset and y ≤ 2 overall: at most
    // two loops, empty. Without the lower bound an infinite Zeno run
    // (all at time 0) loops forever: non-empty, as couvscc says.
    let t =
        one("location:P:l0{initial: : labels:acc}\nedge:P:l0:l0:a{provided:x>=1&&y<=2 : do:x=0}\n");
    assert_eq!(verdict(&t, &["acc"]), Verdict::Empty);
    assert_eq!(
        verdict(&t.replace("x>=1&&", ""), &["acc"]),
        Verdict::NonEmpty
    );
}

#[test]
fn every_label_is_needed_on_one_cycle() {
    let t = "system:s\nevent:a\n\
             process:P\nlocation:P:p0{initial: : labels:a}\nedge:P:p0:p0:a\n\
             process:Q\nlocation:Q:q0{initial:}\nlocation:Q:q1{labels:b}\nedge:Q:q0:q1:a\n";
    // Q reaches b but never cycles through it: only P's cycle remains, without b.
    assert_eq!(verdict(t, &["a"]), Verdict::NonEmpty);
    assert_eq!(
        verdict(t, &["a", "b"]),
        Verdict::NonEmpty,
        "P loops while Q sits in q1"
    );
    // A label no location carries is never visited.
    assert_eq!(verdict(t, &["a", "never"]), Verdict::Empty);
    // b only on a transient location of a cycle-free process, a only before it.
    let t = "system:s\nevent:a\nprocess:P\nlocation:P:p0{initial: : labels:a}\n\
             location:P:p1{labels:b}\nlocation:P:p2\nedge:P:p0:p1:a\nedge:P:p1:p2:a\nedge:P:p2:p2:a\n";
    assert_eq!(verdict(t, &["b"]), Verdict::Empty);
    assert_eq!(verdict(t, &[]), Verdict::NonEmpty);
}

#[test]
fn bounded_integers_guard_and_block() {
    // i = i + 1 beyond max is not executable: three states, no cycle.
    let t = "system:s\nevent:a\nint:1:0:2:0:i\nprocess:P\n\
             location:P:l0{initial: : labels:acc}\nedge:P:l0:l0:a{do:i=i+1}\n";
    assert_eq!(verdict(t, &["acc"]), Verdict::Empty);
    let t = t.replace(
        "edge:P:l0:l0:a{do:i=i+1}",
        "edge:P:l0:l0:a{provided:i<2 : do:i=i+1}\nedge:P:l0:l0:a{provided:i==2&&!(i!=2) : do:i=0;nop}",
    );
    assert_eq!(verdict(&t, &["acc"]), Verdict::NonEmpty);
    // An invariant on the integers closes the location.
    let t = "system:s\nevent:a\nint:1:0:3:0:i\nprocess:P\n\
             location:P:l0{initial:}\nlocation:P:l1{labels:acc : invariant:i==1}\n\
             edge:P:l0:l1:a{do:i=2}\nedge:P:l1:l1:a\n";
    assert_eq!(verdict(t, &["acc"]), Verdict::Empty);
    assert_eq!(
        verdict(&t.replace("do:i=2", "do:i=3-2"), &["acc"]),
        Verdict::NonEmpty
    );
}

#[test]
fn input_outside_the_subset_is_refused_where_it_is() {
    let base = "system:s\nevent:a\nclock:1:x\nclock:1:y\nint:1:0:1:0:i\nprocess:P\nlocation:P:l0{initial:}\n";
    let (line, column, message) = error(&format!("{base}edge:P:l0:l0:a{{provided:i==0||i==1}}\n"));
    assert_eq!((line, column), (8, 29), "{message}");
    assert!(message.contains("disjunction"), "{message}");
    let (line, column, message) = error(&format!("{base}edge:P:l0:l0:a{{provided:x-y<1}}\n"));
    assert_eq!((line, column), (8, 28), "{message}");
    assert!(message.contains("diagonal"), "{message}");
    let (line, _, message) = error(&format!("{base}sync:P@a:P@a\n"));
    assert_eq!(line, 8);
    assert!(message.contains("sync"), "{message}");
    let (line, column, message) = error(&format!("{base}location:P:l1{{committed:}}\n"));
    assert_eq!((line, column), (8, 15), "{message}");
    let (line, column, message) = error(&format!("{base}edge:P:l0:l9:a\n"));
    assert_eq!((line, column), (8, 11), "{message}");
    assert!(message.contains("undeclared location"), "{message}");
    let (_, column, message) = error(&format!("{base}edge:P:l0:l0:a{{do:z=0}}\n"));
    assert_eq!(column, 19, "{message}");
    let (_, _, message) = error(&format!("{base}edge:P:l0:l0:a{{do:x=i}}\n"));
    assert!(message.contains("non-negative constant"), "{message}");
    let (_, _, message) = error("system:s\nclock:2:x\n");
    assert!(message.contains("arrays"), "{message}");
    let (line, _, message) = error("system:s\nevent:a\nprocess:P\nlocation:P:l0\n");
    assert_eq!(line, 3);
    assert!(message.contains("no initial location"), "{message}");
    let (line, _, _) = error("event:a\n");
    assert_eq!(line, 1);
    let (_, _, message) = error(&format!(
        "{base}edge:P:l0:l0:a{{provided:x<1 : provided:x<2}}\n"
    ));
    assert!(message.contains("twice"), "{message}");
}

#[test]
fn comments_blank_lines_and_spaces_are_ignored() {
    let t = "# a comment\nsystem:s # trailing\n\nevent:a\nclock:1:x\nprocess:P\n\
             location:P:l0{initial: : labels:acc}\n  edge:P:l0:l0:a{ provided: x >= 1 : do: x = 0 }\n";
    assert_eq!(verdict(t, &["acc"]), Verdict::NonEmpty);
}

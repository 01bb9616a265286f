//! The navigation kind's refusals (Section 7.2's assumptions and careless
//! input): each ends with exit 2 and a message at the table at fault.

mod common;

use common::{bad, scratch, write};

/// The Section 7.4 scenario with `from` replaced by `to` (once).
fn variant(name: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(common::root().join("scenarios/thesis/ch7-nexus.toml"))
        .expect("the thesis scenario");
    assert!(text.contains(from), "{from} is not in the scenario");
    write(&scratch(name), "s.toml", &text.replacen(from, to, 1))
}

/// Runs the variant and returns stderr, checking it names `line` and says `what`.
fn refused(name: &str, from: &str, to: &str, line: usize, what: &str) {
    let file = variant(name, from, to);
    let err = bad(&["run", &file]);
    assert!(err.contains(&format!("s.toml:{line}:")), "{name}: {err}");
    assert!(err.contains(what), "{name}: {err}");
}

fn line_of(needle: &str) -> usize {
    let text = std::fs::read_to_string(common::root().join("scenarios/thesis/ch7-nexus.toml"))
        .expect("the thesis scenario");
    let at = text.find(needle).expect("needle");
    text[..at].matches('\n').count() + 1
}

#[test]
fn overlapping_rois_are_refused_at_the_roi() {
    let at = line_of("[[rois]]\nname = \"R1\"");
    refused(
        "overlap",
        "centre = [1.35, -1.6]",
        "centre = [1.6, 0.0]",
        at,
        "overlaps RoI R2",
    );
}

#[test]
fn a_roi_outside_the_workspace_or_with_a_negative_radius_is_refused() {
    let at = line_of("[[rois]]\nname = \"R4\"");
    refused(
        "outside",
        "centre = [-1.9, 1.25]",
        "centre = [-2.3, 1.25]",
        at,
        "not inside the workspace",
    );
    refused(
        "negative",
        "centre = [-1.9, 1.25]\nradius = 0.6",
        "centre = [-1.9, 1.25]\nradius = -0.6",
        at,
        "not positive",
    );
}

#[test]
fn assumption_7_2_is_checked() {
    let file = variant("assumption", "radius = 0.4", "radius = 0.55");
    let err = bad(&["run", &file]);
    assert!(err.contains("s.toml: Assumption 7.2 (7.7)"), "{err}");
    assert!(err.contains("RoI R5 has radius 0.5"), "{err}");
}

#[test]
fn sensing_radius_7_2_is_checked() {
    let at = line_of("[[robots]]\nname = \"robot2\"");
    refused(
        "sensing",
        "name = \"robot2\"\nstart = \"R2\"\nsensing = 2.0",
        "name = \"robot2\"\nstart = \"R2\"\nsensing = 0.7",
        at,
        "(7.2)",
    );
}

#[test]
fn a_robot_outside_every_roi_or_overlapping_another_is_refused() {
    let at = line_of("[[robots]]\nname = \"robot3\"");
    refused(
        "outside every",
        "start = \"R3\"",
        "position = [0.0, 0.0]",
        at,
        "not inside any RoI",
    );
    refused(
        "overlapping",
        "start = \"R3\"",
        "position = [1.8, 0.45]",
        line_of("[[robots]]\nname = \"robot1\""),
        "overlaps robot robot3",
    );
}

#[test]
fn unknown_names_and_bad_numbers_are_located() {
    refused(
        "no roi",
        "start = \"R3\"",
        "start = \"R9\"",
        line_of("start = \"R3\""),
        "no RoI `R9`",
    );
    refused(
        "labels",
        "R3 = [\"mission13\"]",
        "R7 = [\"mission13\"]",
        line_of("labels = { R1 = [\"mission11\"]"),
        "labels: no RoI `R7`",
    );
    refused(
        "horizon",
        "horizon = 20",
        "horizon = 0",
        line_of("horizon = 20"),
        "between 1 and",
    );
    refused(
        "huge horizon",
        "horizon = 20",
        "horizon = 100000000",
        line_of("horizon = 20"),
        "between 1 and",
    );
    refused(
        "sampling",
        "sampling = 0.1",
        "sampling = 0",
        line_of("sampling = 0.1"),
        "h must be positive",
    );
    refused(
        "input",
        "input = { bound = 0.15 }",
        "input = { bound = -0.15 }",
        line_of("input = { bound"),
        "positive `bound`",
    );
    refused(
        "formula",
        "F[10,25] mission13",
        "F[25,10] mission13",
        line_of("F[10,25] mission13"),
        "formula",
    );
    refused(
        "unknown key",
        "semantics = \"weak\"",
        "semantic = \"weak\"",
        line_of("semantics = \"weak\""),
        "unknown field",
    );
    refused(
        "duration",
        "\n[thesis]\n",
        "\n[execution]\nduration = -5\n\n[thesis]\n",
        line_of("\n[thesis]\n") + 1,
        "positive number of seconds",
    );
}

#[test]
fn tube_keys_are_validated() {
    let at = line_of("\n[thesis]\n") + 1;
    refused(
        "tube gain",
        "\n[thesis]\n",
        "\n[execution]\ntube = { gain = -1 }\n\n[thesis]\n",
        at,
        "tube: gain = -1: a positive number",
    );
    refused(
        "tube radius",
        "\n[thesis]\n",
        "\n[execution]\ntube = { gain = 2, radius = -0.1 }\n\n[thesis]\n",
        at,
        "tube: radius = -0.1",
    );
    // The thesis robots take body-frame inputs: their radius δ̃ / (k − L)
    // needs k > L = 0.15 √2 (4.13).
    refused(
        "tube body frame",
        "\n[thesis]\n",
        "\n[execution]\ndisturbance = { bound = 0.01 }\ntube = { gain = 0.2 }\n\n[thesis]\n",
        at,
        "(4.13)",
    );
}

#[test]
fn a_random_workspace_too_small_for_its_rois_is_refused() {
    let text = r#"kind = "navigation"
[workspace]
lower = [-1, -1]
upper = [1, 1]
[[classes]]
name = "c"
model = { builtin = "omnidirectional" }
position = [1, 2]
radius = 0.1
input = { bound = 0.5 }
sampling = 0.1
horizon = 10
q = 1
r = 1
[random]
seed = 1
robots = 2
rois = 30
roi_radius = [0.3, 0.4]
sensing = 1.0
horizon = 60
"#;
    let file = write(&scratch("random small"), "s.toml", text);
    let err = bad(&["run", &file]);
    assert!(err.contains("s.toml:15:"), "{err}");
    assert!(err.contains("could not place 30 RoI"), "{err}");
}

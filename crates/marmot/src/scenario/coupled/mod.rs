//! `kind = "coupled-abstraction"`: agents coupled by consensus dynamics
//! (6.2), abstracted into WTSs (thesis Chapter 6, Def. 6.2), consistent
//! runs synthesised for their MITL tasks (Section 6.5.4) and realised by
//! feedback laws in the continuous closed loop, which is verified. See
//! `docs/scenarios.md` and `docs/coupled-synthesis.md`; in short:
//!
//! ```toml
//! kind = "coupled-abstraction"
//! semantics = "weak"
//! [graph]
//! edges = [[1, 2], [2, 3]]                  # 1-based, undirected, connected
//! [abstraction]
//! v_max = 1e4                              # free-input bound
//! lambda = 0.1                             # design parameter of (6.8)-(6.9)
//! d_max = 0.25                             # cell diameter (6.8)
//! dt = 1e-4                                # time step (6.9); default τ+
//! lo = [-4, -7]                            # region of interest
//! hi = [8, 7]
//! [synthesis]                              # selections (R_selec), seed, max_states, max_memory,
//! selections = 10                          # product_steps, max_product_states, samples_per_step
//! [[regions]]
//! name = "goal"
//! lo = [0, 0]
//! hi = [1, 1]
//! services = { 1 = ["goal1"] }             # per agent number
//! [[agents]]
//! position = [0.5, 2]
//! formula = "F[0.001,0.002] goal1"
//! ```
//!
//! Exit 0 when runs are found and the closed loop verifies, 1 when the
//! centralised product proves the tasks unsatisfiable on the abstraction,
//! 2 for invalid files (located), for a state limit that stops the search
//! (satisfiability then undecided) and for internal errors.

mod animation;
mod build;
mod figures;
mod raw;
mod summary;

use std::time::Instant;

use abstraction::synthesis::{
    self, explore_layers, ClosedLoop, Options, Problem, ProductWts, Synthesis,
};

use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::Report;
use build::Built;
use raw::RawScenario;

/// Everything a run produced, for the summary and the figures.
struct Outcome<'a> {
    built: &'a Built,
    layers: synthesis::Layers,
    explored: Vec<(usize, usize)>,
    synthesis: Synthesis,
    closed_loop: Option<ClosedLoop>,
    samples: usize,
    semantics: mitl::Semantics,
    wall: f64,
}

/// Reads, validates, explores, synthesises, simulates and reports.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let built = build::build(source, &raw)?;
    let started = Instant::now();
    let settings = raw.synthesis.get_ref();
    let bug = |e: synthesis::SynthesisError| source.error(e.to_string());
    let mut product = ProductWts::new(&built.abstraction);
    let product_limit = options
        .max_states
        .or(settings.max_product_states)
        .unwrap_or(1_000_000);
    progress::stage("exploring the product T_p (Table 6.1)");
    let layers = explore_layers(
        &mut product,
        &built.initial,
        settings.product_steps,
        product_limit,
    );
    let agents = built.initial.len();
    let explored = (0..agents).map(|i| product.explored(i)).collect();
    let problem = Problem {
        abstraction: &built.abstraction,
        initial: built.initial.clone(),
        formulas: built.formulas.clone(),
        semantics: options.semantics.unwrap_or_else(|| raw.semantics.into()),
    };
    let search = Options {
        selections: settings.selections,
        seed: settings.seed,
        max_states: options
            .max_states
            .or(settings.max_states)
            .unwrap_or(Options::default().max_states),
        max_bytes: options
            .max_memory
            .or(settings.max_memory)
            .map_or(Options::default().max_bytes, |mib| {
                mib.saturating_mul(1 << 20)
            }),
        max_transitions: settings.max_transitions,
    };
    progress::stage("synthesis (Section 6.5.4)");
    let result = synthesis::synthesize(&problem, &search).map_err(|e| match e {
        synthesis::SynthesisError::TooManyTransitions { .. } => {
            source.error_at(raw.abstraction.span(), state_limit(e, settings.selections))
        }
        e => source.error(state_limit(e, settings.selections)),
    })?;
    let samples = settings.samples_per_step.max(1);
    progress::stage("closed loop and verification");
    let closed_loop = match &result.runs {
        Some((runs, _)) => {
            let x0: Vec<f64> = built.positions.iter().flatten().copied().collect();
            let lp = synthesis::simulate(&built.abstraction, &x0, runs, samples).map_err(bug)?;
            synthesis::verify(&lp, &problem.formulas, problem.semantics).map_err(bug)?;
            Some(lp)
        }
        None => None,
    };
    let outcome = Outcome {
        built: &built,
        layers,
        explored,
        synthesis: result,
        closed_loop,
        samples,
        semantics: problem.semantics,
        wall: started.elapsed().as_secs_f64(),
    };
    let mut report = summary::report(&raw, &outcome);
    if options.write_files {
        report.files = figures::files(&outcome).map_err(|e| source.error(e.to_string()))?;
        report.animation = animation::animation(&outcome);
        report.words = animation::words(&outcome);
    }
    Ok(report)
}

/// The message of a synthesis error, saying for a state limit which limit
/// it was and how to raise it; when the centralised product `T_p ⊗ A_p`
/// (Step 4, run after every selection failed) outgrows it, the tasks are
/// neither shown satisfiable nor unsatisfiable, and the message says so.
fn state_limit(e: synthesis::SynthesisError, selections: usize) -> String {
    if let synthesis::SynthesisError::TooManyBytes { what, .. } = &e {
        let raise = "raise `max_memory` (MiB) in [synthesis] or pass `--max-memory`";
        let undecided = if what.contains("T_p ⊗ A_p") {
            format!("satisfiability undecided: {selections} selection(s) found no consistent runs, and ")
        } else {
            String::new()
        };
        return format!("{undecided}{e}; {raise}");
    }
    if let synthesis::SynthesisError::TooManyTransitions { .. } = &e {
        return format!("{e}; synthesis.max_transitions raises it (default {}), or a smaller v_max or d_max gives fewer successors per cell", Options::DEFAULT_TRANSITIONS);
    }
    let synthesis::SynthesisError::TooManyStates { what, limit } = &e else {
        return e.to_string();
    };
    let raise = "raise `max_states` in [synthesis] or pass `--max-states`";
    if what.contains("T_p ⊗ A_p") {
        format!(
            "satisfiability undecided: {selections} selection(s) found no consistent runs, and the centralised product T_p ⊗ A_p (Step 4) could not be explored within the state limit of {limit} states, so whether the tasks are satisfiable on the abstraction is not known; {raise}"
        )
    } else {
        format!("the {what} exceeds the state limit of {limit} states; {raise}")
    }
}

//! `kind = "navigation"`: scalable time-constrained planning between regions
//! of interest with NMPC-realised transitions (thesis Chapter 7).

mod build;
mod generate;
mod raw;

use self::generate::{generate, Body};
use self::raw::RawScenario;
use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::Report;

/// Reads, validates, plans, executes and checks a navigation scenario.
pub fn run(source: &Source, _options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let generated = match &raw.random {
        Some(random) => {
            if !raw.rois.is_empty() || !raw.robots.is_empty() {
                return Err(source.error_at(
                    random.span(),
                    "`[random]` draws the RoI and robots: remove `[[rois]]` and `[[robots]]`",
                ));
            }
            let class = raw
                .classes
                .first()
                .ok_or_else(|| source.error("the scenario has no `[[classes]]`"))?;
            let body = Body {
                class: class.get_ref().name.get_ref().clone(),
                radius: class.get_ref().radius,
            };
            let ws = raw.workspace.get_ref();
            Some(generate(source, random, &ws.lower, &ws.upper, &body)?)
        }
        None => None,
    };
    let (rois, robots) = match &generated {
        Some(g) => (&g.rois[..], &g.robots[..]),
        None => (&raw.rois[..], &raw.robots[..]),
    };
    let built = build::build(source, &raw, rois, robots)?;
    let _ = built;
    todo!()
}

//! A run in the plane as the report page animates it: the robots' positions
//! at a bounded number of instants, with their balls (body radius) or tubes
//! (the ball of radius `r` around the nominal state, (4.11)), predicted
//! trajectories where the run records them, the regions, and the links
//! between neighbours. The timed words the formulas were checked on are
//! drawn below it, their marks under the same time cursor
//! ([`super::word_timeline::Word`]).
//!
//! The data go into the page as JSON; the page's script draws them. A kind
//! builds an [`Animation`] with [`Animation::sampled`], which shows at
//! most [`MAX_FRAMES`] frames whatever the length of the run, and keeps
//! every sample for the log (`run.mcap`, [`super::mcap`]).

use serde::Serialize;

use super::plane::agent_colour;

/// The most frames an animation holds: a few per second of playback over
/// a minute is plenty, and it bounds the page's size on long runs.
pub const MAX_FRAMES: usize = 400;

/// A run in the plane, downsampled.
#[derive(Clone, Debug, Serialize)]
pub struct Animation {
    /// The shown part of the plane: `[[x0, x1], [y0, y1]]`.
    pub view: [[f64; 2]; 2],
    /// Drawn under the robots.
    pub regions: Vec<Region>,
    /// One per robot, in the order of the frames' entries.
    pub robots: Vec<Robot>,
    /// In time order; at most [`MAX_FRAMES`].
    pub frames: Vec<Frame>,
    /// Every sample of the run, in time order: what `run.mcap` logs.
    #[serde(skip)]
    pub recorded: Vec<Frame>,
    /// How many samples the run had (frames were picked among them).
    pub samples: usize,
}

/// A region: a disc (a RoI, (7.1)) or a box (a workspace, a state set).
#[derive(Clone, Debug, Serialize)]
pub struct Region {
    /// Written at its centre; empty for none.
    pub name: String,
    /// The shape.
    pub shape: Shape,
    /// A region to avoid (drawn in the danger fill).
    pub unsafe_region: bool,
}

/// The shape of a [`Region`].
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `{p : ‖p − centre‖ ≤ radius}`.
    Disc {
        /// The centre.
        centre: [f64; 2],
        /// The radius.
        radius: f64,
    },
    /// `[lo, hi]`, outlined only.
    Box {
        /// The lower corner.
        lo: [f64; 2],
        /// The upper corner.
        hi: [f64; 2],
    },
}

/// What is drawn around each robot's position.
#[derive(Clone, Debug, Serialize)]
pub struct Robot {
    /// Its name, shown in the legend.
    pub name: String,
    /// Its colour as `#rrggbb`: the colour of its track on the maps.
    pub colour: String,
    /// Its body's radius (the ball around its position); 0 for a point.
    pub radius: f64,
    /// The tube's radius around the nominal position, when it has one.
    pub tube: Option<f64>,
    /// Its target, marked with an ×.
    pub target: Option<[f64; 2]>,
}

impl Robot {
    /// Robot `k` of a team, coloured as on the maps.
    pub fn new(k: usize, name: impl Into<String>, radius: f64) -> Robot {
        let c = agent_colour(k);
        Robot {
            name: name.into(),
            colour: format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2),
            radius,
            tube: None,
            target: None,
        }
    }
}

/// The team at one instant.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Frame {
    /// The time.
    pub t: f64,
    /// Each robot's position.
    pub positions: Vec<[f64; 2]>,
    /// Each robot's nominal position (the tube's centre); empty without tubes.
    pub nominal: Vec<[f64; 2]>,
    /// Each robot's predicted trajectory, where this sample has one (empty
    /// when the run records none, or records them at sampling instants
    /// only: a shown frame then holds the latest, [`Animation::sampled`]).
    pub predicted: Vec<Vec<[f64; 2]>>,
    /// Pairs of robots linked as neighbours at this instant.
    pub links: Vec<[usize; 2]>,
}

impl Animation {
    /// An animation of a run of `samples` samples, asking `frame` for each:
    /// all are recorded, the at most [`MAX_FRAMES`] shown are evenly
    /// spaced, the first and the last among them, each with the latest
    /// predicted trajectories recorded up to it.
    pub fn sampled(
        view: [[f64; 2]; 2],
        regions: Vec<Region>,
        robots: Vec<Robot>,
        samples: usize,
        frame: impl FnMut(usize) -> Frame,
    ) -> Animation {
        let recorded: Vec<Frame> = (0..samples).map(frame).collect();
        Animation {
            view,
            regions,
            robots,
            frames: shown(&recorded),
            recorded,
            samples,
        }
    }
}

/// The frames shown of `recorded` ([`picked`]), each robot's predicted
/// trajectory the latest one recorded up to the frame: a prediction made at
/// a sampling instant holds until the next one, whichever samples are shown.
fn shown(recorded: &[Frame]) -> Vec<Frame> {
    let mut picks = picked(recorded.len()).peekable();
    let mut latest: Vec<Option<usize>> = Vec::new();
    let mut frames = Vec::new();
    for (k, f) in recorded.iter().enumerate() {
        if latest.len() < f.predicted.len() {
            latest.resize(f.predicted.len(), None);
        }
        for (i, path) in f.predicted.iter().enumerate() {
            if !path.is_empty() {
                latest[i] = Some(k);
            }
        }
        if picks.peek() == Some(&k) {
            picks.next();
            let predicted = latest
                .iter()
                .enumerate()
                .map(|(i, j)| j.map_or_else(Vec::new, |j| recorded[j].predicted[i].clone()))
                .collect();
            frames.push(Frame {
                predicted,
                ..f.clone()
            });
        }
    }
    frames
}

/// `value` as JSON that can sit inside a `<script>` element (`</`
/// written `<\/`).
pub fn script_json(value: &impl Serialize) -> String {
    serde_json::to_string(value)
        .unwrap_or_else(|_| "null".into())
        .replace("</", "<\\/")
}

/// The sample indices shown of `samples`: all when at most [`MAX_FRAMES`],
/// else [`MAX_FRAMES`] evenly spaced from the first to the last.
fn picked(samples: usize) -> impl Iterator<Item = usize> {
    let shown = samples.min(MAX_FRAMES);
    (0..shown).map(move |k| {
        if shown < 2 {
            k
        } else {
            (k * (samples - 1) + (shown - 1) / 2) / (shown - 1)
        }
    })
}

/// The pairs `(i, j)`, `i < j`, of `positions` within `reach(i)` of each other
/// (Def. 3.1's sensing: either robot sensing the other links them).
pub fn links_within(positions: &[[f64; 2]], reach: impl Fn(usize) -> f64) -> Vec<[usize; 2]> {
    let mut out = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            let d = (positions[i][0] - positions[j][0]).hypot(positions[i][1] - positions[j][1]);
            if d <= reach(i).max(reach(j)) {
                out.push([i, j]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_runs_are_cut_to_the_frame_limit_keeping_both_ends() {
        let shown: Vec<usize> = picked(100_000).collect();
        assert_eq!(shown.len(), MAX_FRAMES);
        assert_eq!((shown[0], *shown.last().expect("frames")), (0, 99_999));
        assert!(shown.windows(2).all(|w| w[0] < w[1]), "increasing");
        assert_eq!(picked(3).collect::<Vec<_>>(), [0, 1, 2]);
        assert_eq!(picked(0).count(), 0);
    }

    #[test]
    fn every_sample_is_recorded_and_the_picked_ones_shown() {
        let a = Animation::sampled([[0.0, 1.0]; 2], Vec::new(), Vec::new(), 10_000, |k| Frame {
            t: k as f64,
            ..Frame::default()
        });
        assert_eq!(a.frames.len(), MAX_FRAMES);
        assert_eq!(a.frames.last().map(|f| f.t), Some(9_999.0));
        let times: Vec<f64> = a.recorded.iter().map(|f| f.t).collect();
        assert_eq!(times, (0..10_000).map(f64::from).collect::<Vec<_>>());
        assert!(!script_json(&a).contains("recorded"), "not on the page");
    }

    #[test]
    fn a_shown_frame_holds_the_latest_prediction_recorded() {
        let a = Animation::sampled([[0.0, 1.0]; 2], Vec::new(), Vec::new(), 1_000, |k| Frame {
            t: k as f64,
            predicted: if k % 7 == 0 {
                vec![vec![[k as f64, 0.0]]]
            } else {
                vec![Vec::new()]
            },
            ..Frame::default()
        });
        for f in &a.frames {
            let made = (f.t as usize / 7 * 7) as f64;
            assert_eq!(f.predicted, [vec![[made, 0.0]]], "t = {}", f.t);
        }
        assert_eq!(a.recorded[1].predicted, [Vec::<[f64; 2]>::new()]);
    }

    #[test]
    fn neighbours_are_linked_within_the_larger_sensing_radius() {
        let p = [[0.0, 0.0], [1.0, 0.0], [5.0, 0.0]];
        assert_eq!(links_within(&p, |_| 1.5), [[0, 1]]);
        assert_eq!(
            links_within(&p, |i| if i == 2 { 4.5 } else { 0.5 }),
            [[1, 2]]
        );
    }

    #[test]
    fn script_json_cannot_close_its_element() {
        let mut a = Animation::sampled([[0.0, 1.0]; 2], Vec::new(), Vec::new(), 0, |_| {
            Frame::default()
        });
        a.robots.push(Robot::new(0, "</script><b>", 0.1));
        let json = script_json(&a);
        assert!(
            !json.contains("</") && json.contains("<\\/script>"),
            "{json}"
        );
        assert_eq!(a.robots[0].colour, "#1f77b4");
    }
}

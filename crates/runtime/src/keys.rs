//! The key expressions of a deployed team:
//! `marmot/<scenario>/<robot>/{state,prediction,status}`.
//!
//! * `prediction`: the nominal positions predicted over the horizon after
//!   each period's solve (`nav_msgs/msg/Path`, Section 4.3.2);
//! * `state`: the nominal position at the start of the period, the first
//!   pose of the prediction (`geometry_msgs/msg/PoseStamped`);
//! * `status`: a liveliness token, present while the robot's agent runs.

/// The keys of one robot of one scenario.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Keys {
    root: String,
}

impl Keys {
    /// The keys of `robot` in `scenario` (both made key-safe: characters
    /// other than ASCII letters, digits, `-` and `_` become `_`).
    pub fn new(scenario: &str, robot: &str) -> Keys {
        Keys {
            root: format!("marmot/{}/{}", chunk(scenario), chunk(robot)),
        }
    }

    /// `…/prediction`.
    pub fn prediction(&self) -> String {
        format!("{}/prediction", self.root)
    }

    /// `…/state`.
    pub fn state(&self) -> String {
        format!("{}/state", self.root)
    }

    /// `…/status`.
    pub fn status(&self) -> String {
        format!("{}/status", self.root)
    }

    /// The liveliness keys of every robot of `scenario`.
    pub fn all_status(scenario: &str) -> String {
        format!("marmot/{}/*/status", chunk(scenario))
    }
}

/// `s` as one key-expression chunk.
pub fn chunk(s: &str) -> String {
    let c: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if c.is_empty() {
        "_".into()
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_follow_the_layout() {
        let k = Keys::new("ch4-tube-nmpc", "robot 1");
        assert_eq!(k.prediction(), "marmot/ch4-tube-nmpc/robot_1/prediction");
        assert_eq!(k.state(), "marmot/ch4-tube-nmpc/robot_1/state");
        assert_eq!(k.status(), "marmot/ch4-tube-nmpc/robot_1/status");
        assert_eq!(Keys::all_status("a/b*"), "marmot/a_b_/*/status");
    }
}

//! `run.mcap`: the run as a log that Foxglove (and every MCAP reader) opens,
//! written with the `foxglove` crate's published schemas, protobuf-encoded;
//! log time = simulation time (nanoseconds from `t = 0`).
//!
//! Topics (`<robot>` is the robot's name with every character other than a
//! letter, digit, `-` or `_` written `_`):
//! - `/tf` (`foxglove.FrameTransforms`), every sample: `world` → `<robot>`;
//! - `/<robot>/pose` (`foxglove.PoseInFrame`), every sample, in `world`;
//! - `/<robot>/predicted` (`foxglove.PosesInFrame`), the predicted
//!   trajectory, at the samples that have one;
//! - `/scene/regions` (`foxglove.SceneUpdate`), once: the RoI (7.1) as
//!   discs, the workspace or state set as an outline;
//! - `/scene/robots` (`foxglove.SceneUpdate`), every sample: each robot's
//!   ball (its body), its tube (the ball of radius `r` around the nominal
//!   state, (4.11)) and target where it has them, the neighbour links;
//! - `/<trace>` (JSON, schema `marmot.<trace>`), one message per row of each
//!   CSV trace with a time column `t`, every column a numeric field: the
//!   inputs, errors and distances that Foxglove's Plot panel draws.

use std::io::Cursor;
use std::sync::Arc;

use foxglove::messages::{
    line_primitive, Color, CylinderPrimitive, FrameTransform, FrameTransforms, LinePrimitive,
    Point3, Pose, PoseInFrame, PosesInFrame, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive,
    Timestamp, Vector3,
};
use foxglove::{Channel, Context, FoxgloveError, PartialMetadata, RawChannel, Schema};
use mitl::Time;
use serde_json::{json, Map, Value};

use super::animation::{Animation, Frame, Region, Shape};
use crate::input::log::Log;

/// The frame every pose is given in.
pub const WORLD: &str = "world";

/// Why `run.mcap` could not be written.
#[derive(Debug, thiserror::Error)]
pub enum McapError {
    /// A sample's time cannot be a log time.
    #[error("sample time {0} is not a finite, non-negative number of seconds below 2^64 ns")]
    Time(f64),
    /// The writer failed.
    #[error("writing MCAP: {0}")]
    Write(#[from] FoxgloveError),
}

/// A CSV trace to log as a plot topic: its name (the file's path without
/// `.csv`) and its rows.
pub struct Trace<'a> {
    /// The topic is `/{name}`.
    pub name: &'a str,
    /// The rows, timed by their `t` column.
    pub log: &'a Log,
}

/// The MCAP file of `animation`'s samples ([`Animation::recorded`]) and `traces`.
///
/// # Errors
/// When a sample's time is negative or not finite, or the writer fails.
pub fn mcap(animation: &Animation, traces: &[Trace<'_>]) -> Result<Vec<u8>, McapError> {
    let ctx = Context::new();
    let writer = ctx.mcap_writer().create(Cursor::new(Vec::new()))?;
    let mut recorder = Recorder::new(&ctx, animation);
    for frame in &animation.recorded {
        recorder.frame(frame)?;
    }
    if let Some(first) = animation.recorded.first() {
        let channel: Channel<SceneUpdate> = ctx.channel_builder("/scene/regions").build();
        channel.log_with_time(&regions(&animation.regions), nanos(first.t)?);
    }
    for trace in traces {
        plot(&ctx, trace)?;
    }
    Ok(writer.close()?.into_inner())
}

/// The channels of the per-sample topics.
struct Recorder<'a> {
    animation: &'a Animation,
    tf: Channel<FrameTransforms>,
    scene: Channel<SceneUpdate>,
    poses: Vec<Channel<PoseInFrame>>,
    predicted: Vec<Channel<PosesInFrame>>,
}

impl<'a> Recorder<'a> {
    fn new(ctx: &Arc<Context>, animation: &'a Animation) -> Recorder<'a> {
        let names: Vec<String> = animation.robots.iter().map(|r| topic(&r.name)).collect();
        Recorder {
            animation,
            tf: ctx.channel_builder("/tf").build(),
            scene: ctx.channel_builder("/scene/robots").build(),
            poses: names
                .iter()
                .map(|n| ctx.channel_builder(format!("/{n}/pose")).build())
                .collect(),
            predicted: names
                .iter()
                .map(|n| ctx.channel_builder(format!("/{n}/predicted")).build())
                .collect(),
        }
    }

    fn frame(&mut self, frame: &Frame) -> Result<(), McapError> {
        let ns = nanos(frame.t)?;
        let stamp = Some(timestamp(ns));
        let robots = &self.animation.robots;
        let transforms = robots
            .iter()
            .zip(&frame.positions)
            .map(|(robot, &p)| FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD.into(),
                child_frame_id: topic(&robot.name),
                translation: Some(vector(p)),
                rotation: Some(identity()),
            })
            .collect();
        self.tf.log_with_time(&FrameTransforms { transforms }, ns);
        for (k, &p) in frame.positions.iter().enumerate() {
            let pose = PoseInFrame {
                timestamp: stamp,
                frame_id: WORLD.into(),
                pose: Some(pose(p)),
            };
            self.poses[k].log_with_time(&pose, ns);
        }
        for (k, path) in frame.predicted.iter().enumerate() {
            if !path.is_empty() {
                let poses = PosesInFrame {
                    timestamp: stamp,
                    frame_id: WORLD.into(),
                    poses: path.iter().map(|&p| pose(p)).collect(),
                };
                self.predicted[k].log_with_time(&poses, ns);
            }
        }
        self.scene
            .log_with_time(&robots_scene(self.animation, frame, stamp), ns);
        Ok(())
    }
}

/// The robots' balls, tubes, targets and links at `frame`.
fn robots_scene(animation: &Animation, frame: &Frame, stamp: Option<Timestamp>) -> SceneUpdate {
    let mut entities = Vec::new();
    for (k, robot) in animation.robots.iter().enumerate() {
        let colour = colour(&robot.colour, 0.8);
        let mut entity = entity(format!("robot/{}", topic(&robot.name)), stamp);
        if let Some(&p) = frame.positions.get(k) {
            if robot.radius > 0.0 {
                entity.spheres.push(ball(p, robot.radius, colour));
            }
        }
        if let (Some(r), Some(&c)) = (robot.tube, frame.nominal.get(k)) {
            entity
                .cylinders
                .push(disc(c, r, Color { a: 0.25, ..colour }));
        }
        if let Some(target) = robot.target {
            entity.spheres.push(ball(target, 0.03, colour));
        }
        entities.push(entity);
    }
    let mut links = entity("links".into(), stamp);
    if !frame.links.is_empty() {
        links.lines.push(LinePrimitive {
            r#type: line_primitive::Type::LineList as i32,
            pose: Some(pose([0.0, 0.0])),
            thickness: 0.02,
            points: frame
                .links
                .iter()
                .flat_map(|&[i, j]| [frame.positions[i], frame.positions[j]])
                .map(point)
                .collect(),
            color: Some(Color {
                r: 0.5,
                g: 0.5,
                b: 0.5,
                a: 0.8,
            }),
            ..LinePrimitive::default()
        });
    }
    entities.push(links);
    SceneUpdate {
        entities,
        ..SceneUpdate::default()
    }
}

/// The regions: discs as flat cylinders, boxes as outlines.
fn regions(regions: &[Region]) -> SceneUpdate {
    let entities = regions
        .iter()
        .enumerate()
        .map(|(k, region)| {
            let name = if region.name.is_empty() {
                format!("region/{k}")
            } else {
                format!("region/{}", region.name)
            };
            let mut e = entity(name, None);
            let colour = if region.unsafe_region {
                colour("#d62728", 0.5)
            } else {
                colour("#2ca02c", 0.3)
            };
            match region.shape {
                Shape::Disc { centre, radius } => e.cylinders.push(disc(centre, radius, colour)),
                Shape::Box { lo, hi } => e.lines.push(LinePrimitive {
                    r#type: line_primitive::Type::LineLoop as i32,
                    pose: Some(pose([0.0, 0.0])),
                    thickness: 0.02,
                    points: [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]
                        .into_iter()
                        .map(point)
                        .collect(),
                    color: Some(Color { a: 1.0, ..colour }),
                    ..LinePrimitive::default()
                }),
            }
            e
        })
        .collect();
    SceneUpdate {
        entities,
        ..SceneUpdate::default()
    }
}

/// Logs `trace` on `/{name}`: one JSON object per row, keyed by column.
fn plot(ctx: &Arc<Context>, trace: &Trace<'_>) -> Result<(), McapError> {
    let properties: Map<String, Value> = trace
        .log
        .columns
        .iter()
        .map(|c| (c.clone(), json!({"type": ["number", "null"]})))
        .collect();
    let schema = json!({"type": "object", "properties": properties});
    let channel: Arc<RawChannel> = ctx
        .channel_builder(format!("/{}", trace.name))
        .message_encoding("json")
        .schema(Schema::new(
            format!("marmot.{}", trace.name.replace('/', ".")),
            "jsonschema",
            schema.to_string().into_bytes(),
        ))
        .build_raw()?;
    for (time, row) in trace.log.times.iter().zip(&trace.log.rows) {
        let message: Map<String, Value> = trace
            .log
            .columns
            .iter()
            .zip(row)
            .map(|(c, &v)| (c.clone(), json!(v)))
            .collect();
        let bytes = Value::Object(message).to_string().into_bytes();
        channel.log_with_meta(&bytes, PartialMetadata::with_log_time(exact_nanos(time)));
    }
    Ok(())
}

/// `t` seconds in nanoseconds, rounded.
fn nanos(t: f64) -> Result<u64, McapError> {
    let ns = (t * 1e9).round();
    if ns.is_finite() && (0.0..1.8e19).contains(&ns) {
        Ok(ns as u64)
    } else {
        Err(McapError::Time(t))
    }
}

/// An exact time in nanoseconds, rounded to the nearest (times are
/// non-negative; beyond `u64` they saturate).
fn exact_nanos(t: &Time) -> u64 {
    let (n, d) = (t.numer(), t.denom());
    let ns = n
        .checked_mul(1_000_000_000)
        .map_or(n / d * 1_000_000_000, |m| (2 * m + d) / (2 * d));
    u64::try_from(ns).unwrap_or(u64::MAX)
}

fn timestamp(ns: u64) -> Timestamp {
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

/// A robot's name as a topic and frame segment.
fn topic(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn entity(id: String, timestamp: Option<Timestamp>) -> SceneEntity {
    SceneEntity {
        timestamp,
        frame_id: WORLD.into(),
        id,
        ..SceneEntity::default()
    }
}

fn ball(centre: [f64; 2], radius: f64, colour: Color) -> SpherePrimitive {
    let d = 2.0 * radius;
    SpherePrimitive {
        pose: Some(pose(centre)),
        size: Some(Vector3 { x: d, y: d, z: d }),
        color: Some(colour),
    }
}

/// A flat cylinder: a disc of `radius` around `centre`, 1 cm high.
fn disc(centre: [f64; 2], radius: f64, colour: Color) -> CylinderPrimitive {
    let d = 2.0 * radius;
    CylinderPrimitive {
        pose: Some(pose(centre)),
        size: Some(Vector3 {
            x: d,
            y: d,
            z: 0.01,
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(colour),
    }
}

fn pose(p: [f64; 2]) -> Pose {
    Pose {
        position: Some(vector(p)),
        orientation: Some(identity()),
    }
}

fn vector(p: [f64; 2]) -> Vector3 {
    Vector3 {
        x: p[0],
        y: p[1],
        z: 0.0,
    }
}

fn point(p: [f64; 2]) -> Point3 {
    Point3 {
        x: p[0],
        y: p[1],
        z: 0.0,
    }
}

fn identity() -> Quaternion {
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    }
}

/// `#rrggbb` with opacity `a`; grey for anything else.
fn colour(hex: &str, a: f64) -> Color {
    let channel = |k: usize| {
        hex.get(1 + 2 * k..3 + 2 * k)
            .and_then(|h| u8::from_str_radix(h, 16).ok())
            .map_or(0.5, |v| f64::from(v) / 255.0)
    };
    Color {
        r: channel(0),
        g: channel(1),
        b: channel(2),
        a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_times_are_the_simulation_times_in_nanoseconds() {
        assert_eq!(nanos(0.1).ok(), Some(100_000_000));
        assert_eq!(nanos(91.5).ok(), Some(91_500_000_000));
        assert!(nanos(-1.0).is_err() && nanos(f64::NAN).is_err());
        let third: Time = "1/3".parse().expect("time");
        assert_eq!(exact_nanos(&third), 333_333_333);
        let t: Time = "0.30000000000000004".parse().expect("time");
        assert_eq!(exact_nanos(&t), 300_000_000);
        assert_eq!(timestamp(1_500_000_000), Timestamp::new(1, 500_000_000));
    }

    #[test]
    fn names_become_topic_segments() {
        assert_eq!(topic("agent 1"), "agent_1");
        assert_eq!(topic("robot-2_b/x"), "robot-2_b_x");
        assert_eq!(colour("#1f77b4", 1.0).r, f64::from(0x1f_u8) / 255.0);
    }
}

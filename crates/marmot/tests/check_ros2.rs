//! `marmot check --log` on a ROS 2 bag in MCAP storage written by an
//! independent writer: `rosbags` from PyPI, in a virtual environment this
//! test creates ([`common::python::venv`]), writes
//! `geometry_msgs/msg/PoseStamped` (little- and big-endian CDR),
//! `sensor_msgs/msg/JointState` (strings and sequences of varying lengths)
//! and `nav_msgs/msg/Odometry` (fixed arrays, nested types) with its own
//! `ros2msg` schemas. Every number Python wrote is pinned by propositions
//! `FIELD == VALUE`: the word Marmot prints must hold, at each sample, the
//! proposition of that sample and no other, at the sample's log time; a
//! verdict turns on the values; a truncated message is a located exit-2
//! error.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Duration;

use common::python::{bounded, venv};
use common::{bad, marmot, scratch, stderr, stdout};
use serde_json::Value;

/// The longest the writer may take.
const WRITE: Duration = Duration::from_secs(120);

/// Writes the bag into the directory `argv[1]` (which must not exist) and
/// prints, per topic, each message's log time (ns) and some of its numbers
/// by the column names Marmot documents (`pose.position.x` is
/// `pose_position_x`, the third covariance `pose_covariance_2`).
const WRITER: &str = r#"
import json, sys
import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

ts = get_typestore(Stores.ROS2_HUMBLE)
T = ts.types
Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
Point, Quat, Pose = T["geometry_msgs/msg/Point"], T["geometry_msgs/msg/Quaternion"], T["geometry_msgs/msg/Pose"]
Vector3, Twist = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Twist"]
PoseCov, TwistCov = T["geometry_msgs/msg/PoseWithCovariance"], T["geometry_msgs/msg/TwistWithCovariance"]
PoseStamped, JointState = T["geometry_msgs/msg/PoseStamped"], T["sensor_msgs/msg/JointState"]
Odometry = T["nav_msgs/msg/Odometry"]

def header(k):
    return Header(stamp=Time(sec=100 + k, nanosec=250_000_000 * k), frame_id="m" * (k + 1))

def pose(k):
    return Pose(position=Point(x=0.3 * k - 0.1, y=1.0 / (k + 3), z=-2.5 * k),
                orientation=Quat(x=0.0, y=0.0, z=0.6, w=0.8))

def stamp(m):
    return {"header_stamp_sec": m.header.stamp.sec, "header_stamp_nanosec": m.header.stamp.nanosec}

out = {}
types = {"/pose": PoseStamped, "/pose_be": PoseStamped, "/joints": JointState,
         "/odom": Odometry, "/bad": PoseStamped}
with Writer(sys.argv[1], version=8, storage_plugin=StoragePlugin.MCAP) as w:
    conns = {t: w.add_connection(t, m.__msgtype__, typestore=ts) for t, m in types.items()}
    def write(topic, t, m, fields, little=True):
        data = bytes(ts.serialize_cdr(m, types[topic].__msgtype__, little_endian=little))
        if topic == "/bad" and len(out.get(topic, {"times": []})["times"]) == 2:
            data = data[:-3]
        w.write(conns[topic], t, data)
        entry = out.setdefault(topic, {"times": [], "fields": []})
        entry["times"].append(t)
        entry["fields"].append(fields)
    for k in range(5):
        t = 500_000_000 * k
        p = PoseStamped(header=header(k), pose=pose(k))
        pf = dict(stamp(p), pose_position_x=p.pose.position.x, pose_position_y=p.pose.position.y,
                  pose_position_z=p.pose.position.z, pose_orientation_z=p.pose.orientation.z,
                  pose_orientation_w=p.pose.orientation.w)
        for topic, little in [("/pose", True), ("/pose_be", False), ("/bad", True)]:
            write(topic, t, p, pf, little)
        j = JointState(header=header(k), name=["j" * (k + 1), "elbow"],
                       position=np.array([0.1 * k, -float(k)]), velocity=np.array([1.5 + k]),
                       effort=np.array([], dtype=np.float64))
        write("/joints", t, j, dict(stamp(j), position_0=j.position[0], position_1=j.position[1],
                                    velocity_0=j.velocity[0]))
        cov = np.array([0.01 * i * (k + 1) for i in range(36)])
        twist = Twist(linear=Vector3(x=0.2 * k, y=0.0, z=0.0), angular=Vector3(x=0.0, y=0.0, z=-0.05 * k))
        o = Odometry(header=header(k), child_frame_id="base" * k,
                     pose=PoseCov(pose=pose(k), covariance=cov),
                     twist=TwistCov(twist=twist, covariance=np.zeros(36)))
        write("/odom", t + 1, o, dict(stamp(o), pose_pose_position_x=o.pose.pose.position.x,
                                      pose_covariance_1=cov[1], pose_covariance_7=cov[7],
                                      pose_covariance_35=cov[35], twist_twist_linear_x=twist.linear.x,
                                      twist_twist_angular_z=twist.angular.z))
json.dump(out, sys.stdout)
"#;

/// The bag's MCAP file and what the writer says it wrote, or `None` when
/// the writer cannot be set up (outside CI); written once for all tests.
fn bag() -> Option<(String, Value)> {
    static BAG: OnceLock<Option<(String, Value)>> = OnceLock::new();
    BAG.get_or_init(write_bag).clone()
}

fn write_bag() -> Option<(String, Value)> {
    let python = venv("rosbags-venv", &["rosbags"])?;
    let dir = scratch("check-ros2").join("bag");
    let o = bounded(Command::new(&python).args(["-c", WRITER]).arg(&dir), WRITE)
        .expect("the writer starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written: Value = serde_json::from_slice(&o.stdout).expect("the writer prints JSON");
    Some((mcap_in(&dir).display().to_string(), written))
}

/// The one `.mcap` file rosbag2 wrote in `dir`.
fn mcap_in(dir: &Path) -> PathBuf {
    let files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("the bag directory")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    files[0].clone()
}

/// `ns` nanoseconds as Marmot prints an exact time: a finite decimal.
fn exact(ns: u64) -> String {
    let (seconds, nanos) = (ns / 1_000_000_000, ns % 1_000_000_000);
    match nanos {
        0 => seconds.to_string(),
        _ => format!("{seconds}.{}", format!("{nanos:09}").trim_end_matches('0')),
    }
}

/// `--prop sK=...`: sample `k`'s numbers as Python wrote them, each equal.
fn pinned(k: usize, fields: &serde_json::Map<String, Value>) -> String {
    let equal: Vec<String> = fields
        .iter()
        .map(|(name, v)| format!("{name} == {}", v.as_f64().expect("a number")))
        .collect();
    format!("s{k}={}", equal.join(" && "))
}

#[test]
fn a_rosbag2_reads_as_the_numbers_python_wrote() {
    let Some((file, written)) = bag() else {
        return;
    };
    for topic in ["/pose", "/pose_be", "/joints", "/odom"] {
        let t = &written[topic];
        let samples = t["fields"].as_array().expect("fields");
        let props: Vec<String> = samples
            .iter()
            .enumerate()
            .map(|(k, f)| pinned(k, f.as_object().expect("an object")))
            .collect();
        let mut args = vec!["check", "-f", "F s0", "--format", "json"];
        args.extend(["--log", &file, "--topic", topic]);
        for p in &props {
            args.extend(["--prop", p.as_str()]);
        }
        let o = marmot(&args);
        assert_eq!(o.status.code(), Some(0), "{topic}: {}", stderr(&o));
        let summary: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
        let word = summary["word"]["prefix"].as_array().expect("a word");
        assert_eq!(word.len(), samples.len(), "{topic}");
        for (k, letter) in word.iter().enumerate() {
            let ns = t["times"][k].as_u64().expect("a log time");
            assert_eq!(letter["time"], exact(ns).as_str(), "{topic} {k}");
            assert_eq!(
                letter["props"],
                serde_json::json!([format!("s{k}")]),
                "{topic} {k}"
            );
        }
    }
}

#[test]
fn a_rosbag2_verdict_turns_on_its_values() {
    let Some((file, _)) = bag() else {
        return;
    };
    // x = 0.3 k - 0.1 at t = k/2: above 0.6 from k = 3 (t = 1.5) on.
    let near = "near=pose_position_x > 0.6";
    let check = |formula: &str, topic: &str| {
        let args = [
            "check", "-f", formula, "--log", &file, "--topic", topic, "--prop", near,
        ];
        let o = marmot(&args);
        (o.status.code(), stdout(&o))
    };
    for topic in ["/pose", "/pose_be"] {
        let (code, out) = check("F[1,2] near", topic);
        assert_eq!(code, Some(0), "{out}");
        assert!(out.starts_with("satisfied"), "{out}");
        let (code, out) = check("F[0,1] near", topic);
        assert_eq!(code, Some(1), "{out}");
        assert!(out.starts_with("violated"), "{out}");
    }
    let e = bad(&[
        "check", "-f", "F near", "--log", &file, "--topic", "/bad", "--prop", near,
    ]);
    assert!(
        e.contains("topic /bad, message 3: field `pose.orientation.w`: truncated: 8 bytes needed at byte 68, the message has 73"),
        "{e}"
    );
}

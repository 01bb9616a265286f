//! Logs as an MCAP topic: the topic's messages, in log-time order, are the
//! samples; a message's log time (nanoseconds) is its time, exactly; the
//! numeric fields of the first message, flattened ([`super::fields`]), are
//! the columns (a field that is null or absent in a later message reads as
//! NaN). JSON, protobuf and CDR messages are read: Marmot's plot topics and
//! its Foxglove topics (poses, predicted trajectories) in `run.mcap`, what
//! JSON or Foxglove loggers write, and ROS 2 bags in MCAP storage (rosbag2's
//! CDR with `ros2msg` schemas).

use std::collections::HashMap;

use mitl::Time;

use super::fields::Decoder;
use super::Log;
use crate::input::location::Located;

/// Nanoseconds per second: log times are in nanoseconds.
const NANOS: u64 = 1_000_000_000;

impl Log {
    /// Reads topic `topic` of the MCAP file `bytes` (named `file` in
    /// errors), at most `max_samples` messages.
    ///
    /// # Errors
    /// A file that is not MCAP, a topic absent or not JSON-, protobuf- or
    /// CDR-encoded (or its schema bad), a message that does not decode (or is not a JSON
    /// object), two fields read as one column, log times that do not
    /// increase, more than `max_samples` messages.
    pub fn from_mcap(
        file: &str,
        bytes: &[u8],
        topic: &str,
        max_samples: usize,
    ) -> Result<Log, Located> {
        let error = |message: String| Located::file(file, message);
        let stream =
            mcap::MessageStream::new(bytes).map_err(|e| error(format!("not MCAP: {e}")))?;
        let mut log = Log {
            columns: Vec::new(),
            time_column: None,
            times: Vec::new(),
            rows: Vec::new(),
        };
        let mut topics = std::collections::BTreeSet::new();
        let mut kept = None;
        for message in stream {
            let message = message.map_err(|e| error(format!("not MCAP: {e}")))?;
            if message.channel.topic != topic {
                topics.insert(message.channel.topic.clone());
                continue;
            }
            let at = |m: String| {
                error(format!(
                    "topic {topic}, message {}: {m}",
                    log.rows.len() + 1
                ))
            };
            // Made from the topic's first message, kept for the others.
            let decoder = match kept.take() {
                Some(d) => d,
                None => decoder_of(&message.channel)
                    .map_err(|e| error(format!("topic {topic}: {e}")))?,
            };
            if log.rows.len() == max_samples {
                return Err(at(format!(
                    "more than {max_samples} samples; raise the limit with --max-samples"
                )));
            }
            let time = Time::from_fraction(message.log_time, NANOS)
                .ok_or_else(|| at("log time out of range".into()))?;
            if let Some(before) = log.times.last().filter(|&&b| b >= time) {
                return Err(at(format!(
                    "log time {time} s does not increase (the message before is at {before} s)"
                )));
            }
            let fields = decoder.fields(&message.data).map_err(at)?;
            if log.rows.is_empty() {
                log.columns = columns(&fields).map_err(at)?;
            }
            let by_name: HashMap<&str, f64> =
                fields.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            let row = log
                .columns
                .iter()
                .map(|c| by_name.get(c.as_str()).copied().unwrap_or(f64::NAN))
                .collect();
            log.times.push(time);
            log.rows.push(row);
            kept = Some(decoder);
        }
        if log.rows.is_empty() {
            let known: Vec<String> = topics.into_iter().collect();
            return Err(error(format!(
                "no message on topic {topic} (topics: {})",
                known.join(", ")
            )));
        }
        Ok(log)
    }
}

/// The decoder of `channel`'s messages, from its encoding and schema.
fn decoder_of(channel: &mcap::Channel) -> Result<Decoder, String> {
    let schema = channel
        .schema
        .as_ref()
        .map(|s| (s.name.as_str(), s.encoding.as_str(), s.data.as_ref()));
    Decoder::new(&channel.message_encoding, schema)
}

/// The columns of a log: the first message's field names, each once.
fn columns(fields: &[super::fields::Field]) -> Result<Vec<String>, String> {
    let mut seen = std::collections::HashSet::new();
    for (name, _) in fields {
        if !seen.insert(name.as_str()) {
            return Err(format!("two fields read as the column `{name}`"));
        }
    }
    Ok(fields.iter().map(|(n, _)| n.clone()).collect())
}

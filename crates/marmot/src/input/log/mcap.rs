//! Logs as an MCAP topic: the topic's messages, in log-time order, are the
//! samples; a message's log time (nanoseconds) is its time, exactly; the
//! top-level numeric fields of the first message are the columns (a field
//! that is null or absent in a later message reads as NaN). Only JSON
//! messages are read: Marmot's plot topics in `run.mcap`, and what a JSON
//! logger writes.

use mitl::Time;
use serde_json::Value;

use super::Log;
use crate::input::location::Located;

/// Nanoseconds per second: log times are in nanoseconds.
const NANOS: u64 = 1_000_000_000;

impl Log {
    /// Reads topic `topic` of the MCAP file `bytes` (named `file` in
    /// errors), at most `max_samples` messages.
    ///
    /// # Errors
    /// A file that is not MCAP, a topic absent or not JSON-encoded, a
    /// message that is not a JSON object or has a non-numeric value in a
    /// column, log times that do not increase, more than `max_samples`
    /// messages.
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
            if message.channel.message_encoding != "json" {
                return Err(error(format!(
                    "topic {topic} is `{}`-encoded; only JSON topics are read",
                    message.channel.message_encoding
                )));
            }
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
            let value: Value =
                serde_json::from_slice(&message.data).map_err(|e| at(format!("not JSON: {e}")))?;
            let Value::Object(fields) = value else {
                return Err(at("not a JSON object".into()));
            };
            if log.rows.is_empty() {
                log.columns = fields
                    .iter()
                    .filter(|(_, v)| v.is_number() || v.is_null())
                    .map(|(k, _)| k.clone())
                    .collect();
            }
            let row = log
                .columns
                .iter()
                .map(|c| match fields.get(c) {
                    None | Some(Value::Null) => Ok(f64::NAN),
                    Some(v) => v
                        .as_f64()
                        .ok_or_else(|| at(format!("field `{c}` is {v}, not a number"))),
                })
                .collect::<Result<Vec<f64>, Located>>()?;
            log.times.push(time);
            log.rows.push(row);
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

//! What the commands print: status counts and the run's own keys in one JSON object on
//! standard output.

use serde_json::{Value, json};
use std::time::Instant;
use swingtwist::evaluator::Evaluator;
use swingtwist::{Joint, Status};

/// Status counts of a stream of classifications.
#[derive(Default)]
pub struct Counts {
    statuses: [usize; 5],
    singular: usize,
}

impl Counts {
    pub fn add(&mut self, results: impl Iterator<Item = (Status, bool)>) {
        for (status, singular) in results {
            self.statuses[status as usize] += 1;
            self.singular += singular as usize;
        }
    }

    pub fn json(&self) -> Value {
        let mut summary = serde_json::Map::new();
        summary.insert("total".into(), json!(self.statuses.iter().sum::<usize>()));
        for status in Status::ALL {
            summary.insert(status.name().into(), json!(self.statuses[status as usize]));
        }
        summary.insert("singular".into(), json!(self.singular));
        Value::Object(summary)
    }
}

/// Adds what every run reports (`device`, `adapter`, `elapsed_s`) to `summary` and prints it.
pub fn print_run(mut summary: Value, evaluator: &Evaluator, started: Instant) {
    summary["device"] = json!(evaluator.device_name());
    summary["adapter"] = json!(evaluator.adapter_name());
    summary["elapsed_s"] = json!(started.elapsed().as_secs_f64());
    println!("{summary}");
}

/// A batch's summary: its counts, the joint, and the run's keys.
pub fn print_batch(mut summary: Value, joint: &Joint, evaluator: &Evaluator, started: Instant) {
    summary["joint"] = json!(joint.name);
    print_run(summary, evaluator, started);
}

//! What several test files share: a model from a JSON scenario, a scenario's problems, a
//! scenario with sections merged in, and replications as Debug text without the on-board count.
//! (Each test file compiles its own copy and uses a part of it.)
#![allow(dead_code)]

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::lane::metrics::ReplicationSummary;
use swarmsearch_core::{Model, Scenario};

pub fn model(v: &Value) -> Model {
    Model::new(Scenario::from_value(v, Path::new(".")).expect("valid scenario"))
}

/// The problems the reader reports, as (path, allowed); none for a valid scenario.
pub fn problems(v: Value) -> Vec<(String, String)> {
    match Scenario::from_value(&v, Path::new(".")) {
        Ok(_) => Vec::new(),
        Err(e) => e.problems.into_iter().map(|p| (p.path, p.allowed)).collect(),
    }
}

/// `base` with the sections of `extra` merged in, key by key.
pub fn with(base: &Value, extra: Value) -> Value {
    let mut out = base.clone();
    for (section, keys) in extra.as_object().unwrap() {
        let entry = out.as_object_mut().unwrap().entry(section.clone()).or_insert(json!({}));
        for (k, v) in keys.as_object().unwrap() {
            entry[k] = v.clone();
        }
    }
    out
}

/// Replications 0..reps of `seed`, each as Debug text (NaN estimates print alike); the on-board
/// count (an output of limited communication only) left out, to compare with today's runs.
pub fn runs(v: &Value, seed: u64, reps: u64) -> Vec<String> {
    let m = model(v);
    (0..reps)
        .map(|r| {
            let mut s: ReplicationSummary = m.replicate(seed, r);
            s.identified_onboard = None;
            s.board.onboard = None;
            format!("{s:?}")
        })
        .collect()
}

//! The names of the scenario kinds: the top-level `kind` key (absent: "lane"). Plain data at the
//! bottom layer, so that every model's reader can check a document's kind against it;
//! `crate::kind::AnyScenario` dispatches on it.

/// The scenario kinds, the default first.
pub const KINDS: [&str; 2] = ["lane", "land-puca"];

//! The JSON Schema of `report.json`, generated from the report's types.

use crate::result::RunSet;

/// The JSON Schema (draft 2020-12) of `report.json`, generated from [`RunSet`] and the
/// types under it; `crates/perform/report.schema.json` is this, pretty-printed (a test
/// fails when the committed file is stale).
///
/// ```
/// let schema = perform::report::schema();
/// assert_eq!(schema["title"], "RunSet");
/// assert!(schema["required"].as_array().unwrap().iter().any(|r| r == "runs"));
/// ```
pub fn schema() -> serde_json::Value {
    let schema = schemars::schema_for!(RunSet);
    serde_json::to_value(&schema).expect("cannot fail: a schema is plain JSON")
}

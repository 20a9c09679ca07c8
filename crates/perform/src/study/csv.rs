//! The runs as CSV: one row per run, in study order.

use super::results::{RunRecord, Setting, StudyResults};
use crate::PerformError;
use crate::report::write_atomically;
use std::path::Path;

/// The CSV header line.
pub const CSV_HEADER: &str = "map,planner,label,series_param,series_value,x_param,x_value,seed,success,length_m,time_ms,expansions,error\n";

/// The CSV text of every run of `results`: [`CSV_HEADER`], then one row per run of
/// [`StudyResults::records`]. Lengths and times have 6 decimals and are empty for a failed
/// run; `error` is the planner's message.
pub fn csv_text(results: &StudyResults) -> String {
    let mut text = String::from(CSV_HEADER);
    for r in results.records() {
        text.push_str(&csv_line(r));
    }
    text
}

/// Writes [`csv_text`] to `path`, atomically (a temporary file in the same directory,
/// then a rename).
///
/// # Errors
/// [`PerformError::Io`] if the file cannot be written.
pub fn write_csv(path: &Path, results: &StudyResults) -> Result<(), PerformError> {
    write_atomically(path, |tmp| std::fs::write(tmp, csv_text(results)))
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn csv_line(r: &RunRecord) -> String {
    let pair = |s: &Option<Setting>| match s {
        Some(s) => (field(&s.name), field(&s.value_text())),
        None => (String::new(), String::new()),
    };
    let (series_name, series_value) = pair(&r.series);
    let (x_name, x_value) = pair(&r.x);
    let error = r
        .error
        .as_ref()
        .map(ToString::to_string)
        .unwrap_or_default();
    format!(
        "{},{},{},{series_name},{series_value},{x_name},{x_value},{},{},{},{},{},{}\n",
        field(&r.map),
        field(&r.planner),
        field(&r.label),
        r.seed,
        r.success(),
        r.length.map_or(String::new(), |l| format!("{l:.6}")),
        r.time_ms
            .filter(|t| t.is_finite())
            .map_or(String::new(), |t| format!("{t:.6}")),
        r.expansions,
        field(&error),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_and_quotes_are_quoted() {
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(field("plain"), "plain");
    }
}

//! The optional files of an output directory: a PNG beside every SVG figure and
//! `report.html`, written into the staged directory with the rest.

use super::checks::check_run_set;
use super::{WriteOptions, html, svg_to_png};
use crate::figures::Figure;
use crate::result::RunSet;
use crate::{PerformError, Scenario};
use std::path::{Path, PathBuf};

/// Writes the PNGs and `report.html` that `options` asks for under `stage`; returns their
/// paths under `dir`.
pub(super) fn write(
    scenario: &Scenario,
    set: &RunSet,
    figures: &[Figure],
    stage: &Path,
    dir: &Path,
    options: &WriteOptions<'_>,
) -> Result<Vec<PathBuf>, PerformError> {
    let mut out = Vec::new();
    let io = |path: PathBuf, source: std::io::Error| PerformError::Io { path, source };
    if options.png {
        for f in figures {
            let rel = format!("figures/{}", f.name.strip_suffix(".svg").unwrap_or(&f.name));
            let rel = format!("{rel}.png");
            let path = stage.join(&rel);
            let bytes =
                svg_to_png(&f.svg, 1.0).map_err(|e| io(path.clone(), std::io::Error::other(e)))?;
            std::fs::write(&path, bytes).map_err(|e| io(path.clone(), e))?;
            out.push(dir.join(rel));
        }
    }
    if options.html {
        // The scenario was checked when loaded: its requirements name its own items and
        // autonomies, so checking them cannot fail but for a report that cannot be built.
        let checks = check_run_set(scenario, set)
            .map_err(|e| io(dir.join("report.html"), std::io::Error::other(e)))?;
        let page = html::run_page(scenario, set, figures, &checks).render();
        let path = stage.join("report.html");
        std::fs::write(&path, page).map_err(|e| io(path.clone(), e))?;
        out.push(dir.join("report.html"));
    }
    Ok(out)
}

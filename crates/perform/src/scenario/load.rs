//! Reading a scenario: the file once, each file it references once, and the hash of exactly
//! those bytes.

use super::build;
use super::context::Context;
use super::raw::RawScenario;
use super::types::Scenario;
use crate::error::PerformError;
use std::path::Path;

impl Scenario {
    /// Reads and validates the scenario at `path`.
    ///
    /// # Errors
    /// [`PerformError::Io`] if it cannot be read, [`PerformError::Scenario`] with every
    /// problem found otherwise.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, PerformError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| PerformError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scenario::from_toml_str(&text, path)
    }

    /// Parses and validates scenario `text`; `path` names it in errors and relative file
    /// references are resolved against its directory. Each referenced file is read once;
    /// [`Scenario::hash`] covers `text` and then the bytes of each reference, in the
    /// order the scenario makes them (the map, then the fuzzy systems of the tasks and
    /// objectives in file order).
    ///
    /// # Errors
    /// [`PerformError::Scenario`] with the line and column of every problem found. A
    /// syntax error, an unknown key or a wrong type stops the parse: it is the only problem
    /// reported. Everything checked after parsing is reported together.
    ///
    /// ```
    /// use perform::{PerformError, Scenario};
    /// let text = "name = \"x\"\ninstances = 0\n[[tasks]]\nname = \"a\"\nkind = \"deploy\"\nweight = -1.0\n";
    /// let Err(PerformError::Scenario { problems, .. }) =
    ///     Scenario::from_toml_str(text, "x.toml".as_ref())
    /// else {
    ///     panic!("two mistakes")
    /// };
    /// let at: Vec<(usize, usize)> = problems.iter().map(|p| (p.line, p.column)).collect();
    /// assert_eq!(at, [(2, 13), (6, 10)]);
    /// ```
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Scenario, PerformError> {
        let mut cx = Context::new(text, path);
        let raw: RawScenario = match toml::from_str(text) {
            Ok(raw) => raw,
            Err(e) => {
                cx.toml_error(&e);
                return Err(cx.into_error());
            }
        };
        let scenario = build::scenario(&mut cx, &raw, path);
        let built = cx.finish(scenario)?;
        Ok(Scenario {
            hash: built.hash,
            referenced_files: built.referenced_files,
            ..built.value
        })
    }
}

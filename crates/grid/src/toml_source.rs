//! Locating positions in a TOML text: the one helper behind every "file:line:column"
//! message of the map and scenario loaders.

use crate::GridError;
use serde::de::DeserializeOwned;
use std::path::Path;

/// A TOML text with the path it was read from, for turning byte offsets (of
/// [`toml::Spanned`] values and [`toml::de::Error`]s) into 1-based lines and columns.
///
/// Columns count characters, not bytes, so a message points at the same place an editor
/// does.
///
/// ```
/// use grid::TomlSource;
/// let text = "width = 10\nname = \"quai\"\n";
/// let source = TomlSource::new(text, "harbour.toml");
/// assert_eq!(source.line_column(text.find("\"quai\"").unwrap()), (2, 8));
///
/// // A parse error, located: the value on line 1 is not a number.
/// let e = toml::from_str::<toml::Table>("width = ten\n").unwrap_err();
/// assert_eq!(TomlSource::new("width = ten\n", "m.toml").error_line_column(&e), (1, 9));
/// # Ok::<(), grid::GridError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct TomlSource<'a> {
    /// The whole text as read.
    pub text: &'a str,
    /// Where the text came from: a file path, or the name given for text in memory.
    pub path: &'a Path,
}

impl<'a> TomlSource<'a> {
    /// The source `text` read from `path`.
    pub fn new<P: AsRef<Path> + ?Sized>(text: &'a str, path: &'a P) -> Self {
        Self {
            text,
            path: path.as_ref(),
        }
    }

    /// The 1-based line and column (counted in characters) of byte `offset`. An offset past
    /// the end means the end; one inside a multi-byte character means that character.
    ///
    /// ```
    /// let source = grid::TomlSource::new("a = 1\nbé = 2\n", "m.toml");
    /// assert_eq!(source.line_column(0), (1, 1));
    /// // The "=" of line 2 is byte 10, but "bé" is 3 bytes and 2 characters: column 4.
    /// assert_eq!(source.line_column(10), (2, 4));
    /// ```
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[line_start..].chars().count() + 1)
    }

    /// The line and column where the spanned value starts.
    pub fn spanned_line_column<T>(&self, value: &toml::Spanned<T>) -> (usize, usize) {
        self.line_column(value.span().start)
    }

    /// The line and column a TOML error points at: the start of its span, or (1, 1) when
    /// the parser gave none.
    pub fn error_line_column(&self, error: &toml::de::Error) -> (usize, usize) {
        error
            .span()
            .map_or((1, 1), |span| self.line_column(span.start))
    }

    /// A TOML error's explanation without the trailing line break the parser adds.
    pub fn error_message(error: &toml::de::Error) -> &str {
        error.message().trim_end()
    }

    /// The error as a located [`GridError::Toml`]: this source's path, the error's line and
    /// column, and its message.
    pub fn toml_error(&self, error: &toml::de::Error) -> GridError {
        let (line, column) = self.error_line_column(error);
        GridError::Toml {
            source_name: self.path.display().to_string(),
            line,
            column,
            message: Self::error_message(error).to_string(),
        }
    }

    /// Deserializes the whole text.
    ///
    /// # Errors
    /// [`GridError::Toml`] (see [`TomlSource::toml_error`]) for syntax errors, unknown or
    /// missing fields and wrong types.
    ///
    /// ```
    /// let source = grid::TomlSource::new("x = 1\ny = [\n", "m.toml");
    /// let e = source.parse::<toml::Table>().unwrap_err();
    /// assert!(e.to_string().starts_with("m.toml:2:"), "{e}");
    /// ```
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, GridError> {
        toml::from_str(self.text).map_err(|e| self.toml_error(&e))
    }
}

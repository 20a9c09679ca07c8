//! `TomlSource`: byte offsets to 1-based lines and character columns, and located errors.

use grid::{GridError, TomlSource};

#[test]
fn offsets_become_lines_and_character_columns() {
    // Line 1 is "a = 1" (bytes 0..5, newline at 5); line 2 starts at byte 6 with "bé",
    // whose "é" takes bytes 7 and 8.
    let text = "a = 1\nbé = 2\n";
    let source = TomlSource::new(text, "m.toml");
    assert_eq!(source.line_column(0), (1, 1));
    assert_eq!(source.line_column(4), (1, 5)); // the "1"
    assert_eq!(source.line_column(5), (1, 6)); // the newline ends line 1
    assert_eq!(source.line_column(6), (2, 1)); // "b"
    assert_eq!(source.line_column(7), (2, 2)); // "é"
    // Byte 8 is inside "é": it is located at that character.
    assert_eq!(source.line_column(8), (2, 2));
    assert_eq!(source.line_column(9), (2, 3)); // the space after "bé"
    // The end of the text (14 bytes) and beyond: line 3, column 1.
    assert_eq!(text.len(), 14);
    assert_eq!(source.line_column(14), (3, 1));
    assert_eq!(source.line_column(1000), (3, 1));
    assert_eq!(TomlSource::new("", "e.toml").line_column(3), (1, 1));
}

#[test]
fn spans_and_errors_are_located() {
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Raw {
        width: toml::Spanned<u32>,
        name: String,
    }
    let text = "name = \"x\"\n  width = 7\n";
    let source = TomlSource::new(text, "dir/m.toml");
    let raw: Raw = source.parse().unwrap();
    // "width" sits on line 2 after two spaces; its value 7 is at column 11.
    assert_eq!(source.spanned_line_column(&raw.width), (2, 11));

    // A value of the wrong type: the error points at the value "wide" (line 2, after the 8 characters "width = ").
    let text = "name = \"x\"\nwidth = \"wide\"\n";
    let source = TomlSource::new(text, "dir/m.toml");
    let e = toml::from_str::<Raw>(text).unwrap_err();
    assert_eq!(source.error_line_column(&e), (2, 9));
    assert!(!TomlSource::error_message(&e).ends_with('\n'));
    match source.parse::<Raw>().unwrap_err() {
        GridError::Toml {
            source_name,
            line,
            column,
            message,
        } => {
            assert_eq!((source_name.as_str(), line, column), ("dir/m.toml", 2, 9));
            assert_eq!(message, TomlSource::error_message(&e));
        }
        other => panic!("{other:?}"),
    }
}

//! Reading a description from TOML: the text becomes a [`Raw`] tree with byte spans, then goes
//! through [`parse_raw`] like any other spelling.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{LineColumn, Located, SpecError};
use crate::raw::{Raw, RawEntry, RawValue, parse_raw};
use crate::spec::{RobotSpec, ValidSpec};

/// Where each line of a text starts, to turn byte offsets into lines and columns without
/// rescanning the text for each (a file with thousands of problems has thousands of offsets).
struct LineIndex<'t> {
    text: &'t str,
    /// The byte offset of each line's first character.
    starts: Vec<usize>,
}

impl<'t> LineIndex<'t> {
    fn new(text: &'t str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex { text, starts }
    }

    /// 1-based line and column (in characters) of a byte offset.
    fn line_column(&self, offset: usize) -> LineColumn {
        let offset = self.text.floor_char_boundary(offset.min(self.text.len()));
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        LineColumn {
            line,
            column: self.text[start..offset].chars().count() + 1,
        }
    }
}

fn parse_float(text: &str) -> f64 {
    let cleaned: String = text.chars().filter(|c| *c != '_').collect();
    match cleaned.as_str() {
        "inf" | "+inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        "nan" | "+nan" | "-nan" => f64::NAN,
        // The TOML parser has already checked the syntax.
        other => other.parse().unwrap_or(f64::NAN),
    }
}

/// A TOML integer: the parser gives its digits without prefix, sign kept, underscores
/// dropped, and its radix. Beyond 64 bits TOML says it is an error, so it is not a number here.
fn parse_integer(integer: &toml::de::DeInteger<'_>) -> RawValue<Range<usize>> {
    match i64::from_str_radix(integer.as_str(), integer.radix()) {
        Ok(v) => RawValue::Number(v as f64),
        Err(_) => RawValue::Other("an integer outside TOML's 64-bit range"),
    }
}

fn convert_value(value: &Spanned<DeValue<'_>>) -> Raw<Range<usize>> {
    let span = value.span();
    let value = match value.get_ref() {
        DeValue::String(s) => RawValue::Str(s.to_string()),
        DeValue::Integer(i) => parse_integer(i),
        DeValue::Float(f) => RawValue::Number(parse_float(f.as_str())),
        DeValue::Boolean(b) => RawValue::Bool(*b),
        DeValue::Datetime(_) => RawValue::Other("a date-time"),
        DeValue::Array(items) => RawValue::Array(items.iter().map(convert_value).collect()),
        DeValue::Table(table) => RawValue::Table(convert_table(table)),
    };
    Raw { value, span }
}

fn convert_table(table: &DeTable<'_>) -> Vec<RawEntry<Range<usize>>> {
    table
        .iter()
        .map(|(key, value)| RawEntry {
            key: key.get_ref().to_string(),
            key_span: key.span(),
            value: convert_value(value),
        })
        .collect()
}

/// The TOML parser's message, with the key named where the parser's own message does not
/// (it says only "duplicate key", at the key's text).
fn syntax_message(text: &str, error: &toml::de::Error) -> String {
    let message = error.message().trim();
    match error.span().and_then(|span| text.get(span)) {
        Some(key) if message == "duplicate key" && !key.is_empty() => {
            format!("duplicate key `{}`; each key may be given once", key.trim())
        }
        _ => message.to_string(),
    }
}

/// Parses and validates a TOML description; `file` names it in errors.
pub(crate) fn from_toml(text: &str, file: Option<&Path>) -> Result<ValidSpec, SpecError> {
    let file_buf = file.map(Path::to_path_buf);
    let lines = LineIndex::new(text);
    let table = DeTable::parse(text).map_err(|e| {
        let LineColumn { line, column } = lines.line_column(e.span().map(|s| s.start).unwrap_or(0));
        SpecError::Syntax {
            file: file_buf.clone(),
            line,
            column,
            message: syntax_message(text, &e),
        }
    })?;
    let root = convert_table(table.get_ref());
    parse_raw(&root, 0..0).map_err(|diagnostics| {
        let mut problems: Vec<(usize, Located)> = diagnostics
            .into_iter()
            .map(|d| {
                (
                    d.span.start,
                    Located {
                        span: lines.line_column(d.span.start),
                        place: d.place,
                        problem: d.problem,
                    },
                )
            })
            .collect();
        problems.sort_by_key(|(start, _)| *start);
        SpecError::Invalid {
            file: file_buf,
            problems: problems.into_iter().map(|(_, p)| p).collect(),
        }
    })
}

impl RobotSpec {
    /// Parses and validates a description written in TOML.
    ///
    /// ```
    /// let spec = dh_model::RobotSpec::from_toml_str(r#"
    ///     name = "pendulum"
    ///     convention = "standard"
    ///     gravity = [0.0, -9.81, 0.0]
    ///     [units]
    ///     length = "mm"
    ///     mass = "g"
    ///     [[link]]
    ///     a = 500
    ///     mass = 250
    ///     com = [500, 0, 0]
    /// "#).unwrap();
    /// assert_eq!(spec.links[0].a, 0.5);
    /// assert_eq!(spec.links[0].mass, 0.25);
    ///
    /// let err = dh_model::RobotSpec::from_toml_str("name = 1").unwrap_err();
    /// assert!(err.to_string().contains("key `name`: expected a string, found a number"));
    /// ```
    pub fn from_toml_str(text: &str) -> Result<RobotSpec, SpecError> {
        from_toml(text, None).map(ValidSpec::into_inner)
    }

    /// Reads, parses and validates a TOML description file; errors name the file.
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<RobotSpec, SpecError> {
        ValidSpec::from_toml_file(path).map(ValidSpec::into_inner)
    }
}

impl ValidSpec {
    /// [`RobotSpec::from_toml_str`], kept as the validated description it is.
    pub fn from_toml_str(text: &str) -> Result<ValidSpec, SpecError> {
        from_toml(text, None)
    }

    /// [`RobotSpec::from_toml_file`], kept as the validated description it is.
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<ValidSpec, SpecError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SpecError::Io {
            path: PathBuf::from(path),
            source,
        })?;
        from_toml(&text, Some(path))
    }
}

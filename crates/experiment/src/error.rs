//! The experiment error: always a file, usually a line and column, and a message.

use std::fmt;
use std::path::PathBuf;

/// An invalid experiment or robot file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentError {
    /// The file at fault.
    pub file: PathBuf,
    /// 1-based line and column, when known.
    pub location: Option<(usize, usize)>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Longest message kept, in characters: a message quoting an offending value (a 100 MB
/// one-line file, a binary file read by mistake) is cut here.
pub const MAX_MESSAGE_CHARS: usize = 1000;

fn capped(message: String) -> String {
    match message.char_indices().nth(MAX_MESSAGE_CHARS) {
        Some((cut, _)) => {
            let rest = message[cut..].chars().count();
            format!("{}… ({rest} more characters)", &message[..cut])
        }
        None => message,
    }
}

impl ExperimentError {
    /// An error at a known location.
    pub fn at(
        file: impl Into<PathBuf>,
        location: Option<(usize, usize)>,
        message: impl Into<String>,
    ) -> Self {
        ExperimentError {
            file: file.into(),
            location,
            message: capped(message.into()),
        }
    }

    /// An error located at the first occurrence of `needle` in `source` (for checks that run
    /// after parsing, when the YAML parser's positions are gone).
    pub fn near(
        file: impl Into<PathBuf>,
        source: &str,
        needle: &str,
        message: impl Into<String>,
    ) -> Self {
        ExperimentError {
            file: file.into(),
            location: find(source, needle),
            message: capped(message.into()),
        }
    }

    /// As [`from_yaml`](Self::from_yaml), for an error about the whole document (serde gives
    /// none a location): it is placed at the document's first line that is not a comment.
    pub(crate) fn from_yaml_document(
        file: impl Into<PathBuf>,
        text: &str,
        err: &serde_yaml::Error,
    ) -> Self {
        let mut e = Self::from_yaml(file, err);
        if e.location.is_none() {
            e.location = text
                .lines()
                .position(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
                .map(|i| (i + 1, 1));
        }
        e
    }

    pub(crate) fn from_yaml(file: impl Into<PathBuf>, err: &serde_yaml::Error) -> Self {
        let location = err.location().map(|l| (l.line(), l.column()));
        // serde_yaml appends " at line X column Y"; we print the location in front instead.
        let mut message = err.to_string();
        if let Some(pos) = message.find(" at line ") {
            message.truncate(pos);
        }
        ExperimentError {
            file: file.into(),
            location,
            message: capped(message),
        }
    }
}

/// The first occurrence of `needle` outside YAML comments (text after a `#` that starts a
/// line or follows a space), 1-based.
fn find(source: &str, needle: &str) -> Option<(usize, usize)> {
    source.lines().enumerate().find_map(|(i, line)| {
        let code = match line
            .find('#')
            .filter(|&k| k == 0 || line[..k].ends_with(' '))
        {
            Some(k) => &line[..k],
            None => line,
        };
        code.find(needle).map(|c| (i + 1, c + 1))
    })
}

impl fmt::Display for ExperimentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some((line, col)) => {
                write!(f, "{}:{line}:{col}: {}", self.file.display(), self.message)
            }
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for ExperimentError {}

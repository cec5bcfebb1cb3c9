//! The typed errors of world loading, and where in which file they happened.
//!
//! Every message is one sentence with a lowercase start and no final period. It begins with the place
//! (`world.toml:12:1:` when the TOML parser gives a span, `world.toml:` otherwise), names the field by its
//! TOML path (`robot.radius`, `landmarks[2].at`; array indices count from 0 in file order) and says what
//! is wrong and what is allowed.

use std::fmt;
use std::num::NonZeroU32;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::io::ros::RosMapError;
use crate::math::{Point, Real};
use crate::world::Bounds;

/// A place in a file: the file, and the 1-based line and column when they are known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Place {
    /// The file, as the caller named it (shared: every error of one file names the same path).
    pub file: Arc<Path>,
    /// 1-based line and column (in characters), when the parser gave a span.
    pub line_col: Option<(NonZeroU32, NonZeroU32)>,
}

impl Place {
    /// The whole file, with no line.
    pub fn file(file: &Path) -> Self {
        Self {
            file: Arc::from(file),
            line_col: None,
        }
    }

    /// The 1-based line, if known.
    pub fn line(&self) -> Option<u32> {
        self.line_col.map(|(l, _)| l.get())
    }

    /// The 1-based column (in characters), if known.
    pub fn column(&self) -> Option<u32> {
        self.line_col.map(|(_, c)| c.get())
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line_col {
            Some((line, col)) => write!(f, "{}:{line}:{col}", self.file.display()),
            None => write!(f, "{}", self.file.display()),
        }
    }
}

/// Turns byte offsets of one text into [`Place`]s.
#[derive(Clone, Debug)]
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    file: Arc<Path>,
    /// Byte offset of the start of every line.
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub(crate) fn new(text: &'a str, file: &'a Path) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Self {
            text,
            file: Arc::from(file),
            starts,
        }
    }

    /// The place of byte `offset` (clamped to the text).
    pub(crate) fn at(&self, offset: usize) -> Place {
        let offset = offset.min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        // Offsets from the parser sit on character boundaries; fall back to bytes if one does not.
        let col = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        // Both counts start at 1, so the fallback to 1 is never taken.
        let narrow = |n: usize| NonZeroU32::new(u32::try_from(n).unwrap_or(u32::MAX)).unwrap_or(NonZeroU32::MIN);
        Place {
            file: Arc::clone(&self.file),
            line_col: Some((narrow(line), narrow(col))),
        }
    }

    /// The place of the start of `span`.
    pub(crate) fn span(&self, span: &Range<usize>) -> Place {
        self.at(span.start)
    }

    /// The whole file, with no line.
    pub(crate) fn file(&self) -> Place {
        Place {
            file: Arc::clone(&self.file),
            line_col: None,
        }
    }

    /// The text of `span`, as written in the file.
    pub(crate) fn literal(&self, span: &Range<usize>) -> String {
        self.text.get(span.clone()).unwrap_or("").trim().to_string()
    }
}

/// Why a world file was rejected. See the module docs for the message format.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorldError {
    /// The file could not be read.
    #[error("{}: cannot read the world file: {}", file.display(), lowercase_first(&source.to_string()))]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not valid TOML (or not UTF-8).
    #[error("{at}: invalid toml: {message}")]
    Syntax {
        /// Where the parser stopped.
        at: Place,
        /// The parser's reason.
        message: String,
    },
    /// A key that the world format does not define (a misspelt key must not be silently ignored).
    #[error("{at}: unknown field \"{field}\" in {section}{}", unknown_hint(suggestion, allowed))]
    UnknownField {
        /// The key.
        at: Place,
        /// The unknown key as written.
        field: String,
        /// The table it sits in: `[robot]`, `obstacles[3]`, `the top level`.
        section: String,
        /// The nearest valid key, when one is close.
        suggestion: Option<&'static str>,
        /// Every valid key of that table.
        allowed: &'static [&'static str],
    },
    /// A required field or section is absent.
    #[error("{at}: missing field \"{field}\"{}", note_suffix(note))]
    MissingField {
        /// The table that lacks it (or the file).
        at: Place,
        /// Its TOML path: `mission.start`, `landmarks[1].at`.
        field: String,
        /// Extra explanation, may be empty.
        note: String,
    },
    /// A value of the wrong TOML type.
    #[error("{at}: {field} must be {expected}, found {found}")]
    WrongType {
        /// The value.
        at: Place,
        /// Its TOML path.
        field: String,
        /// What is allowed, e.g. "a number".
        expected: String,
        /// What the file has, e.g. "a string".
        found: String,
    },
    /// A number that is `nan` or infinite.
    #[error("{at}: {field} must be a finite number, found {literal}")]
    NotFinite {
        /// The value.
        at: Place,
        /// Its TOML path.
        field: String,
        /// The number as written.
        literal: String,
    },
    /// A number outside its allowed range.
    #[error("{at}: {field} must be {allowed}, found {found}")]
    OutOfRange {
        /// The value.
        at: Place,
        /// Its TOML path.
        field: String,
        /// The allowed range, e.g. "> 0" or "in [0, 1)".
        allowed: String,
        /// The value as written.
        found: String,
    },
    /// A string that is not one of the allowed words (`shape`, `semantics`).
    #[error(
        "{at}: {field} is \"{found}\", which is not one of {}{}",
        fmt_choices(allowed),
        unknown_landmark_hint(suggestion)
    )]
    BadChoice {
        /// The value.
        at: Place,
        /// Its TOML path.
        field: String,
        /// The word given.
        found: String,
        /// The allowed words.
        allowed: &'static [&'static str],
        /// The nearest allowed word, when one is close.
        suggestion: Option<&'static str>,
    },
    /// Both eq. (1) weights are zero.
    #[error("{at}: cost.w_a and cost.w_b are both 0; at least one of them must be > 0")]
    ZeroWeights {
        /// The `[cost]` table.
        at: Place,
    },
    /// A box (bounds or rect obstacle) whose `min` is not below its `max` in some axis.
    #[error("{at}: {field} min {} is not below max {} in {axis}", fmt_point(*min), fmt_point(*max))]
    EmptyBox {
        /// The box.
        at: Place,
        /// Its TOML path: `bounds` or `obstacles[2]`.
        field: String,
        /// `x` or `y`.
        axis: char,
        /// The lower corner as given.
        min: Point,
        /// The upper corner as given.
        max: Point,
    },
    /// A polygon that is not simple or has zero area.
    #[error("{at}: {field} is not a simple polygon of positive area: {defect}")]
    BadPolygon {
        /// The polygon's points.
        at: Place,
        /// Its TOML path.
        field: String,
        /// What is wrong with it.
        defect: String,
    },
    /// A `present`, `route` or `speed` that breaks a rule of moving and transient obstacles.
    #[error("{at}: {field} {reason}")]
    BadMotion {
        /// The value.
        at: Place,
        /// Its TOML path: `obstacles[2].route`.
        field: String,
        /// What is wrong, e.g. "must have at least 2 points, found 1".
        reason: String,
    },
    /// The world has no landmark.
    #[error("{at}: the world has no landmarks; add at least one [[landmarks]] entry")]
    NoLandmarks {
        /// The file (or the empty `landmarks` array).
        at: Place,
    },
    /// A name (world, landmark or task) that is empty.
    #[error("{at}: {field} is empty; names must be non-empty strings")]
    EmptyName {
        /// The value.
        at: Place,
        /// Its TOML path.
        field: String,
    },
    /// Two landmarks with the same name.
    #[error(
        "{at}: landmarks[{index}] repeats the name \"{name}\" of landmarks[{first}]; landmark names must be unique"
    )]
    DuplicateLandmark {
        /// The second landmark's name.
        at: Place,
        /// The repeated name.
        name: String,
        /// Index of the first landmark with that name.
        first: usize,
        /// Index of the repeat.
        index: usize,
    },
    /// The same task listed twice at one landmark.
    #[error("{at}: {field} repeats the task \"{task}\" of landmark \"{landmark}\"; list each task once per landmark")]
    DuplicateTask {
        /// The repeat.
        at: Place,
        /// Its TOML path.
        field: String,
        /// The task name.
        task: String,
        /// The landmark's name.
        landmark: String,
    },
    /// A landmark outside the bounds.
    #[error(
        "{at}: landmarks[{index}] (\"{name}\") at {} is outside the bounds {}",
        fmt_point(*point),
        fmt_bounds(bounds)
    )]
    LandmarkOutside {
        /// The landmark's `at`.
        at: Place,
        /// Index of the landmark.
        index: usize,
        /// Its name.
        name: String,
        /// Its position.
        point: Point,
        /// The bounds.
        bounds: Bounds,
    },
    /// A landmark where the robot disc does not fit: inside an obstacle, or closer than the robot radius
    /// to an obstacle (known or unknown) or to a wall.
    #[error("{at}: landmarks[{index}] (\"{name}\") at {} is {}", fmt_point(*point), blocked_reason(blocker, *distance, *radius))]
    LandmarkNotFree {
        /// The landmark's `at`.
        at: Place,
        /// Index of the landmark.
        index: usize,
        /// Its name.
        name: String,
        /// Its position.
        point: Point,
        /// What is in the way: `the wall`, `obstacles[3] (circle)`, `an occupied cell of occupancy[0]`.
        blocker: String,
        /// Distance from the landmark to the blocker (0 inside it).
        distance: Real,
        /// The robot radius.
        radius: Real,
    },
    /// `mission.start` or `mission.goal` names no landmark.
    #[error(
        "{at}: {field} is \"{name}\", which is not a landmark{}",
        unknown_landmark_hint(suggestion)
    )]
    UnknownLandmark {
        /// The value.
        at: Place,
        /// `mission.start` or `mission.goal`.
        field: String,
        /// The name given.
        name: String,
        /// The nearest landmark name, when one is close.
        suggestion: Option<String>,
    },
    /// A count above one of the limits of [`crate::io::limits`].
    #[error("{at}: {what} ({count}) is more than the limit of {limit}")]
    TooMany {
        /// The array or value that holds too many.
        at: Place,
        /// What is counted, e.g. "the number of landmarks".
        what: String,
        /// How many there are (or a lower bound on it).
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// An `[[occupancy]]` map could not be loaded.
    #[error("{at}: occupancy[{index}]: {source}")]
    Occupancy {
        /// The `map` value.
        at: Place,
        /// Index of the `[[occupancy]]` entry.
        index: usize,
        /// What went wrong with the map (boxed: it is large and rare).
        source: Box<RosMapError>,
    },
}

impl WorldError {
    /// Where the error happened.
    pub fn place(&self) -> Place {
        match self {
            WorldError::Read { file, .. } => Place::file(file),
            WorldError::Syntax { at, .. }
            | WorldError::UnknownField { at, .. }
            | WorldError::MissingField { at, .. }
            | WorldError::WrongType { at, .. }
            | WorldError::NotFinite { at, .. }
            | WorldError::OutOfRange { at, .. }
            | WorldError::BadChoice { at, .. }
            | WorldError::ZeroWeights { at }
            | WorldError::EmptyBox { at, .. }
            | WorldError::BadPolygon { at, .. }
            | WorldError::BadMotion { at, .. }
            | WorldError::NoLandmarks { at }
            | WorldError::EmptyName { at, .. }
            | WorldError::DuplicateLandmark { at, .. }
            | WorldError::DuplicateTask { at, .. }
            | WorldError::LandmarkOutside { at, .. }
            | WorldError::LandmarkNotFree { at, .. }
            | WorldError::UnknownLandmark { at, .. }
            | WorldError::TooMany { at, .. }
            | WorldError::Occupancy { at, .. } => at.clone(),
        }
    }
}

/// Lowercases the first character of an operating-system message ("No such file" -> "no such file"), so it
/// reads on inside one sentence; every message of the workspace that quotes one goes through here.
pub fn lowercase_first(s: &str) -> String {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// A number for messages: integers without a fraction, huge or tiny ones in exponent form.
pub(crate) fn fmt_num(x: Real) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-6..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A point for messages: `[60, 40]`.
pub(crate) fn fmt_point(p: Point) -> String {
    format!("[{}, {}]", fmt_num(p.x), fmt_num(p.y))
}

/// Bounds for messages: `[0, 50] x [0, 50]`.
pub(crate) fn fmt_bounds(b: &Bounds) -> String {
    format!(
        "[{}, {}] x [{}, {}]",
        fmt_num(b.min.x),
        fmt_num(b.max.x),
        fmt_num(b.min.y),
        fmt_num(b.max.y)
    )
}

/// A list of names for messages: `"a", "b" and "c"`.
pub(crate) fn fmt_names<S: AsRef<str>>(names: &[S]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{}\"", n.as_ref())).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

/// A list of choices for messages: `"a", "b" or "c"`.
fn fmt_choices(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

fn unknown_hint(suggestion: &Option<&str>, allowed: &[&str]) -> String {
    match suggestion {
        Some(s) => format!("; did you mean \"{s}\"?"),
        None if allowed.is_empty() => "; this table takes no fields".to_string(),
        None => format!("; the allowed fields are {}", fmt_names(allowed)),
    }
}

fn unknown_landmark_hint<S: AsRef<str>>(suggestion: &Option<S>) -> String {
    match suggestion {
        Some(s) => format!("; did you mean \"{}\"?", s.as_ref()),
        None => String::new(),
    }
}

fn note_suffix(note: &str) -> String {
    if note.is_empty() {
        String::new()
    } else {
        format!(" ({note})")
    }
}

fn blocked_reason(blocker: &str, distance: Real, radius: Real) -> String {
    if distance <= 0.0 && blocker != WALL {
        format!("inside {blocker}")
    } else {
        format!(
            "{} m from {blocker}, closer than the robot radius {}; the robot disc must fit there",
            fmt_num(distance),
            fmt_num(radius)
        )
    }
}

/// How messages name the bounds as a blocker.
pub(crate) const WALL: &str = "the wall";

/// The nearest of `candidates` to `word`, when it is close enough to be a likely typo.
pub(crate) fn nearest_name<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(f64, &str)> = None;
    for c in candidates {
        let score = strsim::jaro_winkler(word, c);
        let close = strsim::damerau_levenshtein(word, c) <= (c.chars().count() / 3).max(1) || score >= 0.85;
        if close && best.is_none_or(|(s, _)| score > s) {
            best = Some((score, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_index_counts_lines_and_characters() {
        let text = "a = 1\nbé = 2\n\nc = 3";
        let idx = LineIndex::new(text, Path::new("w.toml"));
        assert_eq!((idx.at(0).line(), idx.at(0).column()), (Some(1), Some(1)));
        assert_eq!((idx.at(6).line(), idx.at(6).column()), (Some(2), Some(1)));
        // 'é' is two bytes but one column.
        assert_eq!((idx.at(9).line(), idx.at(9).column()), (Some(2), Some(3)));
        assert_eq!((idx.at(15).line(), idx.at(15).column()), (Some(4), Some(1)));
        assert_eq!(idx.at(15).to_string(), "w.toml:4:1");
    }

    #[test]
    fn numbers_and_names_format_for_messages() {
        assert_eq!(fmt_num(60.0), "60");
        assert_eq!(fmt_num(0.25), "0.25");
        assert_eq!(fmt_num(1e300), "1e300");
        assert_eq!(fmt_names(&["a", "b", "c"]), "\"a\", \"b\" and \"c\"");
        assert_eq!(lowercase_first("No such file"), "no such file");
    }

    #[test]
    fn suggestions_find_typos_only() {
        let keys = ["radius", "speed", "sensor_range", "sensor_rays"];
        assert_eq!(nearest_name("radiu", keys), Some("radius"));
        assert_eq!(nearest_name("sensor_ray", keys), Some("sensor_rays"));
        assert_eq!(nearest_name("colour", keys), None);
    }
}

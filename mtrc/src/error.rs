//! Reader errors.
//!
//! Every way a map file can be wrong becomes one [`ReadError`]. Its `Display`
//! always starts with the file name and, for text formats, the 1-based line
//! and column of the offending byte (`arena.map:3:7: expected 'width <N>'`),
//! then says what was expected. Readers never panic; they return one of these.
use std::fmt;

/// Why a map file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("{file}: {source}")]
    Io {
        /// The file as named by the caller.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A text format went wrong at a known place. Line and column are 1-based;
    /// the column counts bytes.
    #[error("{file}:{line}:{col}: {msg}")]
    At {
        /// The file.
        file: String,
        /// Line, from 1.
        line: u32,
        /// Column (byte), from 1.
        col: u32,
        /// What was expected (and found).
        msg: String,
    },
    /// Something wrong in a place that is not a text position (a binary
    /// header, a GeoJSON feature, a polygon ring). `place` names it.
    #[error("{file}: {place}: {msg}")]
    In {
        /// The file.
        file: String,
        /// Where in the file, e.g. `feature 3, ring 1` or `PNG header`.
        place: String,
        /// What was expected (and found).
        msg: String,
    },
    /// The format is known but not supported, or could not be recognised.
    #[error("{file}: unsupported format: {msg}")]
    Unsupported {
        /// The file.
        file: String,
        /// Which format and what to do instead.
        msg: String,
    },
    /// The grid would exceed [`crate::read::MAX_CELLS`]; nothing was allocated.
    #[error(
        "{file}: map too large: {what} gives {width}x{height} = {cells} cells, more than the limit of {limit} cells{hint}"
    )]
    TooLarge {
        /// The file.
        file: String,
        /// What asked for the size (`header`, `bounding box / cell size`).
        what: String,
        /// Requested width. [Unit: cells]
        width: u64,
        /// Requested height. [Unit: cells]
        height: u64,
        /// `width·height`. [Unit: cells]
        cells: u128,
        /// The limit. [Unit: cells]
        limit: u64,
        /// Advice, e.g. "; use a larger --cell-size".
        hint: Hint,
    },
}

/// Optional advice appended to a [`ReadError::TooLarge`] message.
#[derive(Debug, Clone, PartialEq)]
pub enum Hint {
    /// No advice.
    None,
    /// A coarser cell size would do (maps rasterized at a cell size).
    CellSize(Box<CellSizeAdvice>),
}

/// Cell sizes that would make a too-large map fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSizeAdvice {
    /// The smallest cell size whose grid fits the limit. [Unit: world units]
    pub smallest: f64,
    /// A round cell size at least `smallest` whose grid has at most
    /// [`crate::raster::SUGGESTED_CELLS`] cells. [Unit: world units]
    pub suggested: f64,
    /// The grid at `suggested`, width × height. [Unit: cells]
    pub grid: (u64, u64),
}

impl Hint {
    /// The suggested cell size, if the hint has one.
    pub fn suggested_cell_size(&self) -> Option<f64> {
        match self {
            Hint::None => None,
            Hint::CellSize(a) => Some(a.suggested),
        }
    }
}

impl fmt::Display for Hint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Hint::None => Ok(()),
            Hint::CellSize(a) => write!(
                f,
                "; the smallest cell size that fits is {}; try --cell-size {} ({}x{} cells) or --cell-size auto",
                number(a.smallest),
                number(a.suggested),
                a.grid.0,
                a.grid.1
            ),
        }
    }
}

/// `n` and `word`, plural past one ("1 MTR", "3 MTRs"), for messages.
pub fn count(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// `v` as written in a message: plain decimals, or `1.5e22` style for very
/// large or small magnitudes (both read back as the same `f64`).
pub fn number(v: f64) -> String {
    if v != 0.0 && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl ReadError {
    /// The file the error is about.
    pub fn file(&self) -> &str {
        match self {
            ReadError::Io { file, .. }
            | ReadError::At { file, .. }
            | ReadError::In { file, .. }
            | ReadError::Unsupported { file, .. }
            | ReadError::TooLarge { file, .. } => file,
        }
    }
    /// The cell size a [`ReadError::TooLarge`] suggests, if any.
    pub fn suggested_cell_size(&self) -> Option<f64> {
        match self {
            ReadError::TooLarge { hint, .. } => hint.suggested_cell_size(),
            _ => None,
        }
    }
    /// Line and column, for errors at a text position.
    pub fn line_col(&self) -> Option<(u32, u32)> {
        match self {
            ReadError::At { line, col, .. } => Some((*line, *col)),
            _ => None,
        }
    }
    pub(crate) fn at(file: &str, line: u32, col: u32, msg: impl Into<String>) -> Self {
        ReadError::At {
            file: file.to_string(),
            line,
            col,
            msg: msg.into(),
        }
    }
    pub(crate) fn inn(file: &str, place: impl Into<String>, msg: impl Into<String>) -> Self {
        ReadError::In {
            file: file.to_string(),
            place: place.into(),
            msg: msg.into(),
        }
    }
}

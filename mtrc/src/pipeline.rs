//! The compiler as a library for asset pipelines: map file in, `.mtr`
//! bytes out, in one call.
//!
//! ```no_run
//! use mtrc::model::CompileParams;
//! let bytes = mtrc::pipeline::compile_file("maps/bars.geojson".as_ref(), &CompileParams::default())?;
//! let map = mtr_runtime::MtrMap::from_bytes(&bytes)?;   // what the game does
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Steps: [`crate::read::read_map`] (format detected from the name and
//! content; [`ReadOptions`] for cell size, threshold, …) →
//! [`crate::compile::compile`] → [`crate::mtrfile::try_to_bytes`]. The
//! output is deterministic: the same file and parameters give the same
//! bytes on every run and thread count. Use [`crate::fsutil::write_atomic`]
//! to store it.
use crate::compile::CompileError;
use crate::error::ReadError;
use crate::model::CompileParams;
use crate::mtrfile::MtrFileError;
use crate::read::{Format, ReadOptions};
use std::path::Path;

/// Why a pipeline step failed.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// The map file could not be read or parsed.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The compiler rejected the map or the parameters.
    #[error(transparent)]
    Compile(#[from] CompileError),
    /// The result could not be encoded.
    #[error(transparent)]
    Encode(#[from] MtrFileError),
}

/// Reads the map at `path` with default [`ReadOptions`], compiles it and
/// returns the `.mtr` bytes.
///
/// # Errors
/// [`PipelineError`] naming the failed step.
pub fn compile_file(path: &Path, params: &CompileParams) -> Result<Vec<u8>, PipelineError> {
    compile_file_with(path, &ReadOptions::default(), params)
}

/// Like [`compile_file`] with explicit reader options.
///
/// # Errors
/// [`PipelineError`] naming the failed step.
pub fn compile_file_with(
    path: &Path,
    read: &ReadOptions,
    params: &CompileParams,
) -> Result<Vec<u8>, PipelineError> {
    let map = crate::read::read_map(path, read)?;
    crate::read::check_encodable(&path.display().to_string(), &map.grid)?;
    let compiled = crate::compile::compile(&map, params)?;
    Ok(crate::mtrfile::try_to_bytes(&compiled)?)
}

/// Compiles a map held in memory (`name` is used in messages and stored in
/// the file).
///
/// # Errors
/// [`PipelineError`] naming the failed step.
pub fn compile_bytes(
    name: &str,
    bytes: &[u8],
    format: Format,
    read: &ReadOptions,
    params: &CompileParams,
) -> Result<Vec<u8>, PipelineError> {
    let map = crate::read::read_map_bytes(name, bytes, format, read)?;
    crate::read::check_encodable(name, &map.grid)?;
    let compiled = crate::compile::compile(&map, params)?;
    Ok(crate::mtrfile::try_to_bytes(&compiled)?)
}

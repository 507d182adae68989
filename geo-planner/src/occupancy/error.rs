//! [`OccupancyError`]: what is wrong with a map_server map, naming the file, the line
//! and the field, and what to do about it.

use std::path::PathBuf;
use thiserror::Error;

/// A map_server map (YAML + image) that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OccupancyError {
    /// A file could not be read.
    #[error("{file}: cannot read: {reason}; check the path (images are relative to the YAML file)")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's reason.
        reason: String,
    },
    /// The YAML text is malformed, has an unknown key, or lacks a required key.
    #[error("{file}:{line}:{column}: {message}")]
    Yaml {
        /// The YAML file.
        file: PathBuf,
        /// 1-based line (0 when the parser gives no position).
        line: usize,
        /// 1-based column (0 when unknown).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field has a value map_server would reject.
    #[error("{file}:{line}: field `{field}`: {message}")]
    Field {
        /// The YAML file.
        file: PathBuf,
        /// 1-based line of the field (0 when the field is absent).
        line: usize,
        /// The field name.
        field: String,
        /// What is wrong and what is expected.
        message: String,
    },
    /// The image is not a PGM (P2/P5) or PNG this reader understands.
    #[error("{file}: bad image: {message}")]
    Image {
        /// The image file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The obstacles extracted from the map (or the extra polygons) make an invalid world.
    #[error("{file}: {source}")]
    World {
        /// The YAML file.
        file: PathBuf,
        /// The world's own error.
        source: crate::WorldError,
    },
}

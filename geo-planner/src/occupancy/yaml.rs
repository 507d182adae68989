//! The map_server YAML file: every field map_server reads, checked the way map_server
//! checks it, with errors that name the file, the line and the field.

use super::OccupancyError;
use serde::Deserialize;
use std::path::Path;

/// How pixel values become occupancy (map_server's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum Mode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown between.
    #[default]
    Trinary,
    /// As trinary, but values between the thresholds are graded probabilities; this
    /// reader treats them as unknown (neither surely free nor surely occupied).
    Scale,
    /// Pixel values are occupancy percentages (0..=100); larger values are unknown.
    Raw,
}

/// The fields of a map_server YAML file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapYaml {
    /// Image file, relative to the YAML file (or absolute).
    pub image: String,
    /// Value interpretation.
    pub mode: Mode,
    /// Metres per cell (> 0).
    pub resolution: f64,
    /// Pose of the lower-left cell's corner: x, y (m) and yaw (rad).
    pub origin: [f64; 3],
    /// Whether white means occupied instead of free.
    pub negate: bool,
    /// Occupancy probability above which a cell is occupied (0..=1).
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free (0..=1, below `occupied_thresh`).
    pub free_thresh: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    image: String,
    #[serde(default)]
    mode: Option<String>,
    resolution: f64,
    origin: Vec<f64>,
    negate: i64,
    occupied_thresh: f64,
    free_thresh: f64,
}

/// The 1-based line where `field` is given at the top level (0 if absent).
fn line_of(text: &str, field: &str) -> usize {
    text.lines()
        .position(|l| l.strip_prefix(field).is_some_and(|rest| rest.trim_start().starts_with(':')))
        .map_or(0, |i| i + 1)
}

impl MapYaml {
    /// Parses and checks the text of `file`.
    pub fn parse(file: &Path, text: &str) -> Result<Self, OccupancyError> {
        let raw: Raw = serde_norway::from_str(text).map_err(|e| {
            let (line, column) = e.location().map_or((0, 0), |l| (l.line(), l.column()));
            OccupancyError::Yaml {
                file: file.to_path_buf(),
                line,
                column,
                message: format!(
                    "{e}; a map_server file has the keys image, mode, resolution, origin, negate, occupied_thresh, free_thresh"
                ),
            }
        })?;
        let bad = |field: &str, message: String| OccupancyError::Field {
            file: file.to_path_buf(),
            line: line_of(text, field),
            field: field.to_string(),
            message,
        };
        let mode = match raw.mode.as_deref() {
            None | Some("trinary") => Mode::Trinary,
            Some("scale") => Mode::Scale,
            Some("raw") => Mode::Raw,
            Some(m) => return Err(bad("mode", format!("unknown mode {m:?}; use trinary, scale or raw"))),
        };
        if !(raw.resolution.is_finite() && raw.resolution > 0.0) {
            return Err(bad(
                "resolution",
                format!("{} is not a positive number of metres per cell", raw.resolution),
            ));
        }
        let origin: [f64; 3] = raw
            .origin
            .as_slice()
            .try_into()
            .map_err(|_| bad("origin", format!("has {} numbers; give [x, y, yaw]", raw.origin.len())))?;
        if origin.iter().any(|v| !v.is_finite()) {
            return Err(bad("origin", "x, y and yaw must be finite numbers".into()));
        }
        let negate = match raw.negate {
            0 => false,
            1 => true,
            n => return Err(bad("negate", format!("{n} is neither 0 nor 1"))),
        };
        for (f, v) in [("occupied_thresh", raw.occupied_thresh), ("free_thresh", raw.free_thresh)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(f, format!("{v} is not a probability in [0, 1]")));
            }
        }
        if raw.free_thresh >= raw.occupied_thresh {
            return Err(bad(
                "free_thresh",
                format!(
                    "{} must be below occupied_thresh {}; cells between the two are unknown",
                    raw.free_thresh, raw.occupied_thresh
                ),
            ));
        }
        if raw.image.trim().is_empty() {
            return Err(bad("image", "is empty; name the PGM or PNG file".into()));
        }
        Ok(Self {
            image: raw.image,
            mode,
            resolution: raw.resolution,
            origin,
            negate,
            occupied_thresh: raw.occupied_thresh,
            free_thresh: raw.free_thresh,
        })
    }
}

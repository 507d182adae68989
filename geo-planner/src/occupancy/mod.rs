//! Occupancy grids in: ROS map_server maps (YAML + PGM or PNG) read into cells, and the
//! blocked cells turned into polygon obstacles that cover them (see [`contour`] for the
//! steps and why each is conservative).
//!
//! ```no_run
//! use geo_planner::occupancy::{OccupancyMap, OccupancyOptions};
//! use geo_planner::{Pose, Robot};
//! use nalgebra::Point2;
//!
//! let map = OccupancyMap::load("maps/warehouse.yaml")?;
//! let world = map
//!     .builder(&OccupancyOptions::default())
//!     .rectangle("pallet", Point2::new(1.0, 1.0), Point2::new(2.0, 2.0))
//!     .robot(Robot::new("r1", 0.3, 1.0, Pose::new(Point2::new(0.0, 0.0), 0.0)))
//!     .build()?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod contour;
mod error;
pub mod image;
pub mod yaml;

pub use contour::ExtractStats;
pub use error::OccupancyError;
pub use yaml::{MapYaml, Mode};

use crate::world::{Bounds, World, WorldBuilder};
use nalgebra::{Point2, Rotation2, Vector2};
use std::path::{Path, PathBuf};

/// What a cell holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Cell {
    /// Surely free.
    Free,
    /// Surely occupied.
    Occupied,
    /// Neither (between the thresholds, transparent, or out of range in raw mode).
    Unknown,
}

/// How a map becomes obstacles.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OccupancyOptions {
    /// Unknown cells are obstacles (default `true`: a robot should not drive where the
    /// map does not know).
    pub unknown_is_obstacle: bool,
    /// Obstacle components with fewer cells are dropped as SLAM noise (default 0: none
    /// dropped, since this is the one step that uncovers occupied cells).
    pub min_obstacle_cells: usize,
    /// Enclosed free areas with fewer cells are filled (default 4: specks of free space
    /// inside walls, too small for any robot; conservative).
    pub min_free_cells: usize,
    /// Simplification tolerance in cells (default 1.0): outlines may grow by at most
    /// this much, never shrink.
    pub simplify_cells: f64,
    /// The blocked cells are cut every `band_rows` rows (default 64; 0: only where holes
    /// require it) so that each polygon stays small.
    pub band_rows: usize,
}

impl Default for OccupancyOptions {
    fn default() -> Self {
        Self {
            unknown_is_obstacle: true,
            min_obstacle_cells: 0,
            min_free_cells: 4,
            simplify_cells: 1.0,
            band_rows: 64,
        }
    }
}

/// A map_server map: the YAML fields and the classified cells.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyMap {
    /// The YAML file the map was read from (for messages).
    pub file: PathBuf,
    /// The YAML fields.
    pub yaml: MapYaml,
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` cells, row-major, row 0 at the top (as in the image).
    pub cells: Vec<Cell>,
}

fn io(file: &Path, e: std::io::Error) -> OccupancyError {
    OccupancyError::Io { file: file.to_path_buf(), reason: e.to_string() }
}

/// The occupancy class of one pixel, following map_server.
fn classify(y: &MapYaml, shade: u8, alpha: Option<u8>) -> Cell {
    if y.mode == Mode::Raw {
        return match shade {
            v if v > 100 => Cell::Unknown,
            v if f64::from(v) / 100.0 > y.occupied_thresh => Cell::Occupied,
            v if f64::from(v) / 100.0 < y.free_thresh => Cell::Free,
            _ => Cell::Unknown,
        };
    }
    if y.mode == Mode::Scale && alpha.is_some_and(|a| a < 255) {
        return Cell::Unknown;
    }
    let s = f64::from(shade) / 255.0;
    let occ = if y.negate { s } else { 1.0 - s };
    if occ > y.occupied_thresh {
        Cell::Occupied
    } else if occ < y.free_thresh {
        Cell::Free
    } else {
        Cell::Unknown
    }
}

impl OccupancyMap {
    /// Reads a map_server YAML file and its image (path relative to the YAML file).
    pub fn load(yaml_path: impl AsRef<Path>) -> Result<Self, OccupancyError> {
        let file = yaml_path.as_ref();
        let text = std::fs::read_to_string(file).map_err(|e| io(file, e))?;
        let yaml = MapYaml::parse(file, &text)?;
        let image = file.parent().unwrap_or(Path::new("")).join(&yaml.image);
        let bytes = std::fs::read(&image).map_err(|e| io(&image, e))?;
        Self::from_image(file, yaml, &image, &bytes)
    }

    /// A map from parsed YAML fields and the image's bytes (`image_file` for messages).
    pub fn from_image(
        file: &Path,
        yaml: MapYaml,
        image_file: &Path,
        bytes: &[u8],
    ) -> Result<Self, OccupancyError> {
        let img = image::decode(image_file, bytes)?;
        let cells = (0..img.shade.len())
            .map(|i| classify(&yaml, img.shade[i], img.alpha.as_ref().map(|a| a[i])))
            .collect();
        Ok(Self { file: file.to_path_buf(), yaml, width: img.width, height: img.height, cells })
    }

    /// The cell at (`col`, `row`), row 0 at the top.
    pub fn cell(&self, col: usize, row: usize) -> Option<Cell> {
        (col < self.width && row < self.height).then(|| self.cells[row * self.width + col])
    }

    /// Map coordinates (m) of a lattice point (`x` cells right, `y` cells up from the
    /// lower-left corner).
    fn to_map(&self, x: f64, y: f64) -> Point2<f64> {
        let [ox, oy, yaw] = self.yaml.origin;
        let r = self.yaml.resolution;
        Point2::new(ox, oy) + Rotation2::new(yaw) * Vector2::new(x * r, y * r)
    }

    /// The cell (column, row from the top) containing a point, if on the map.
    pub fn cell_index_at(&self, p: &Point2<f64>) -> Option<(usize, usize)> {
        let [ox, oy, yaw] = self.yaml.origin;
        let l = Rotation2::new(-yaw) * (p - Point2::new(ox, oy)) / self.yaml.resolution;
        let (c, up) = (l.x.floor(), l.y.floor());
        if !(c >= 0.0 && up >= 0.0 && (c as usize) < self.width && (up as usize) < self.height) {
            return None;
        }
        Some((c as usize, self.height - 1 - up as usize))
    }

    /// The cell containing a point (`None` off the map).
    pub fn cell_at(&self, p: &Point2<f64>) -> Option<Cell> {
        self.cell_index_at(p).and_then(|(c, r)| self.cell(c, r))
    }

    /// The map's extent (axis-aligned; the bounding box when `origin` has a yaw).
    pub fn bounds(&self) -> Bounds {
        let (w, h) = (self.width as f64, self.height as f64);
        let cs = [self.to_map(0.0, 0.0), self.to_map(w, 0.0), self.to_map(w, h), self.to_map(0.0, h)];
        let (mut lo, mut hi) = (cs[0], cs[0]);
        for c in &cs[1..] {
            lo = Point2::new(lo.x.min(c.x), lo.y.min(c.y));
            hi = Point2::new(hi.x.max(c.x), hi.y.max(c.y));
        }
        Bounds::new(lo, hi)
    }

    /// Counter-clockwise polygons (map coordinates) covering every occupied cell (and
    /// every unknown one if `unknown_is_obstacle`), with what the extraction did.
    pub fn outlines(&self, o: &OccupancyOptions) -> (Vec<Vec<Point2<f64>>>, ExtractStats) {
        let mut blocked: Vec<bool> = self
            .cells
            .iter()
            .map(|c| *c == Cell::Occupied || (o.unknown_is_obstacle && *c == Cell::Unknown))
            .collect();
        let p = contour::Extract {
            min_obstacle_cells: o.min_obstacle_cells,
            min_free_cells: o.min_free_cells,
            simplify_cells: if o.simplify_cells.is_finite() { o.simplify_cells.max(0.0) } else { 0.0 },
            band_rows: o.band_rows,
        };
        let (rings, mut stats) = contour::extract(&mut blocked, self.width, self.height, p);
        let to_map =
            |r: &[[f64; 2]]| -> Vec<Point2<f64>> { r.iter().map(|&[x, y]| self.to_map(x, y)).collect() };
        let polys: Vec<Vec<Point2<f64>>> = rings
            .iter()
            .map(|r| {
                // A shortcut may cross another part of the outline: keep the traced ring then.
                let s = to_map(&contour::simplify(r, p.simplify_cells));
                if crate::polygon::validate_ring("outline", &s).is_ok() { s } else { to_map(r) }
            })
            .collect();
        stats.vertices = polys.iter().map(Vec::len).sum();
        (polys, stats)
    }

    /// A world builder with the map's bounds and obstacles; add robots, places and extra
    /// polygons, then `build()`.
    pub fn builder(&self, o: &OccupancyOptions) -> WorldBuilder {
        let b = self.bounds();
        World::builder(b.min, b.max).with_occupancy(self, o)
    }
}

impl WorldBuilder {
    /// Adds the obstacles of an occupancy map (named `map0`, `map1`, ...). The bounds
    /// stay those of the builder: start from [`OccupancyMap::builder`] to use the map's.
    pub fn with_occupancy(self, map: &OccupancyMap, o: &OccupancyOptions) -> Self {
        let (polys, _) = map.outlines(o);
        polys.into_iter().enumerate().fold(self, |b, (i, p)| b.obstacle(format!("map{i}"), p))
    }
}

impl World {
    /// A world (no robot, no place) from a map_server YAML file.
    pub fn from_occupancy(
        yaml_path: impl AsRef<Path>,
        o: &OccupancyOptions,
    ) -> Result<World, OccupancyError> {
        let map = OccupancyMap::load(yaml_path)?;
        map.builder(o).build().map_err(|source| OccupancyError::World { file: map.file.clone(), source })
    }
}

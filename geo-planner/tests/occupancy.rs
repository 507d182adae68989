//! map_server maps: reading, errors, outlines, and trajectories that stay in free cells
//! on the real maps of `../shared/maps` (checked against the PGM read here, not through
//! the outlines).

use geo_planner::generate::random_free_points;
use geo_planner::occupancy::{Cell, OccupancyError, OccupancyMap, OccupancyOptions};
use geo_planner::{Backend, GeoPlanner, PlannerConfig, Pose, Robot, World};
use nalgebra::Point2;
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("geo-occupancy-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 12 x 8 room: walls around, a pillar, a speck of unknown (grey) in a corner.
const ROOM: [&str; 8] = [
    "############",
    "#..........#",
    "#..........#",
    "#...##.....#",
    "#...##...?.#",
    "#..........#",
    "#..........#",
    "############",
];

fn write_room(dir: &Path, yaml_extra: &str) -> PathBuf {
    let mut pgm = b"P5 12 8 255\n".to_vec();
    for row in ROOM {
        pgm.extend(row.chars().map(|c| match c {
            '#' => 0u8,
            '?' => 205,
            _ => 254,
        }));
    }
    std::fs::write(dir.join("room.pgm"), pgm).unwrap();
    let yaml = format!(
        "image: room.pgm\nmode: trinary\nresolution: 0.5\norigin: [-1.0, 2.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{yaml_extra}"
    );
    let p = dir.join("room.yaml");
    std::fs::write(&p, yaml).unwrap();
    p
}

#[test]
fn reads_a_hand_made_map() {
    let dir = temp_dir("room");
    let map = OccupancyMap::load(write_room(&dir, "")).unwrap();
    assert_eq!((map.width, map.height), (12, 8));
    assert_eq!(map.cell(0, 0), Some(Cell::Occupied));
    assert_eq!(map.cell(1, 1), Some(Cell::Free));
    assert_eq!(map.cell(9, 4), Some(Cell::Unknown));
    // Row 0 is the top: the lower-left corner is the origin.
    assert_eq!(map.cell_at(&Point2::new(-0.75, 2.25)), Some(Cell::Occupied));
    assert_eq!(map.cell_at(&Point2::new(-0.25, 2.75)), Some(Cell::Free));
    let b = map.bounds();
    assert_eq!((b.min, b.max), (Point2::new(-1.0, 2.0), Point2::new(5.0, 6.0)));
    let (polys, st) = map.outlines(&OccupancyOptions::default());
    assert_eq!(st.holes, 1, "the room is a hole of the wall");
    // Wall (two pieces, cut at the room's top edge), pillar, unknown speck.
    assert_eq!(polys.len(), 4, "{polys:?}");
    let known = OccupancyOptions { unknown_is_obstacle: false, ..Default::default() };
    assert_eq!(map.outlines(&known).0.len(), 3);
    let world = map
        .builder(&OccupancyOptions::default())
        .rectangle("crate", Point2::new(3.5, 4.5), Point2::new(4.0, 5.0))
        .robot(Robot::new("r", 0.2, 1.0, Pose::new(Point2::new(0.0, 3.0), 0.0)))
        .build()
        .unwrap();
    let planner = GeoPlanner::new(world);
    let path = planner.shortest_path("r", &Point2::new(0.0, 3.0), &Point2::new(4.0, 3.0)).unwrap();
    assert!(path.length > 4.0 - 1e-9);
    // Inside the pillar: refused.
    assert!(planner.shortest_path("r", &Point2::new(0.0, 3.0), &Point2::new(1.25, 3.75)).is_err());
}

#[test]
fn bad_files_name_file_line_and_field() {
    let dir = temp_dir("errors");
    let p = write_room(&dir, "");
    let text = std::fs::read_to_string(&p).unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        ("resolution: 0.5", "resolution: -2", &["room.yaml:3", "`resolution`", "-2"]),
        (
            "free_thresh: 0.196",
            "free_thresh: 0.9",
            &["room.yaml:7", "`free_thresh`", "below occupied_thresh"],
        ),
        ("mode: trinary", "mode: ternary", &["room.yaml:2", "`mode`", "trinary, scale or raw"]),
        ("negate: 0", "negate: 0\ncolour: red", &["room.yaml:", "colour"]),
        ("origin: [-1.0, 2.0, 0]", "origin: [1, 2]", &["room.yaml:4", "`origin`", "[x, y, yaw]"]),
    ];
    for (from, to, parts) in cases {
        std::fs::write(&p, text.replace(from, to)).unwrap();
        let e = OccupancyMap::load(&p).unwrap_err().to_string();
        for part in parts {
            assert!(e.contains(part), "{part:?} missing from: {e}");
        }
    }
    std::fs::write(&p, text.replace("room.pgm", "missing.pgm")).unwrap();
    let e = OccupancyMap::load(&p).unwrap_err();
    assert!(matches!(&e, OccupancyError::Io { file, .. } if file.ends_with("missing.pgm")), "{e}");
    let e = World::from_occupancy(dir.join("nothing.yaml"), &OccupancyOptions::default()).unwrap_err();
    assert!(e.to_string().contains("nothing.yaml"), "{e}");
}

/// The shared maps, read here with our own minimal PGM reader and map_server's trinary
/// rule (independently of the library).
struct Truth {
    w: usize,
    h: usize,
    free: Vec<bool>,
    res: f64,
    origin: (f64, f64),
}

fn truth(yaml: &Path) -> Truth {
    let text = std::fs::read_to_string(yaml).unwrap();
    let get = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(k).and_then(|r| r.strip_prefix(':')))
            .unwrap()
            .trim()
            .to_string()
    };
    let res: f64 = get("resolution").parse().unwrap();
    let free_t: f64 = get("free_thresh").parse().unwrap();
    let o = get("origin");
    let nums: Vec<f64> = o.trim_matches(['[', ']']).split(',').map(|s| s.trim().parse().unwrap()).collect();
    let bytes = std::fs::read(yaml.with_extension("pgm")).unwrap();
    // Header: P5, then width, height, maxval separated by whitespace or comment lines.
    let mut fields = Vec::new();
    let mut i = 2;
    while fields.len() < 3 {
        while bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        if bytes[i] == b'#' {
            while bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let s = i;
        while bytes[i].is_ascii_digit() {
            i += 1;
        }
        fields.push(std::str::from_utf8(&bytes[s..i]).unwrap().parse::<usize>().unwrap());
    }
    let (w, h) = (fields[0], fields[1]);
    let data = &bytes[i + 1..i + 1 + w * h];
    let free = data.iter().map(|&v| (255.0 - v as f64) / 255.0 < free_t).collect();
    Truth { w, h, free, res, origin: (nums[0], nums[1]) }
}

impl Truth {
    /// Every cell within `r` of `p` is free.
    fn disk_free(&self, p: Point2<f64>, r: f64) -> bool {
        let (lx, ly) = ((p.x - self.origin.0) / self.res, (p.y - self.origin.1) / self.res);
        let rr = r / self.res;
        let (c0, c1) = ((lx - rr).floor() as i64, (lx + rr).floor() as i64);
        let (u0, u1) = ((ly - rr).floor() as i64, (ly + rr).floor() as i64);
        for u in u0..=u1 {
            for c in c0..=c1 {
                let dx = (lx - lx.clamp(c as f64, c as f64 + 1.0)).abs();
                let dy = (ly - ly.clamp(u as f64, u as f64 + 1.0)).abs();
                if dx * dx + dy * dy >= rr * rr {
                    continue;
                }
                if c < 0 || u < 0 || c as usize >= self.w || u as usize >= self.h {
                    return false;
                }
                let row = self.h - 1 - u as usize;
                if !self.free[row * self.w + c as usize] {
                    return false;
                }
            }
        }
        true
    }
}

fn shared_maps() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/maps");
    if d.join("warehouse.yaml").exists() {
        Some(d)
    } else {
        println!("note: {} absent, real-map tests skipped", d.display());
        None
    }
}

#[test]
fn trajectories_stay_in_free_cells_on_the_shared_maps() {
    let Some(dir) = shared_maps() else { return };
    let radius = 0.15;
    for name in ["tb3_sandbox", "depot", "warehouse"] {
        let yaml = dir.join(format!("{name}.yaml"));
        let t = truth(&yaml);
        let map = OccupancyMap::load(&yaml).unwrap();
        let base = map.builder(&OccupancyOptions::default()).build().unwrap();
        let pts = random_free_points(&base, 42, 40, radius + 0.01);
        assert!(pts.len() >= 20, "{name}: {} free points", pts.len());
        let world = map
            .builder(&OccupancyOptions::default())
            .robot(Robot::new("r", radius, 1.0, Pose::new(pts[0], 0.0)))
            .build()
            .unwrap();
        let config = PlannerConfig { backend: Backend::Navmesh, ..Default::default() };
        let planner = GeoPlanner::with_config(world, config);
        let mut planned = 0;
        for pair in pts.chunks(2) {
            let Ok(path) = planner.shortest_path("r", &pair[0], &pair[1]) else { continue };
            planned += 1;
            for s in path.waypoints.windows(2) {
                let n = ((s[1] - s[0]).norm() / (t.res / 4.0)).ceil().max(1.0) as usize;
                for k in 0..=n {
                    let p = s[0] + (s[1] - s[0]) * (k as f64 / n as f64);
                    assert!(t.disk_free(p, radius * 0.999), "{name}: {p} on {s:?} touches a non-free cell");
                }
            }
        }
        println!("{name}: {planned} of {} pairs planned", pts.len() / 2);
        assert!(planned >= 5, "{name}: only {planned} paths");
    }
}

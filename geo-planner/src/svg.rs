//! SVG pictures of a world: bounds, obstacles (raw and inflated), the visibility graph,
//! paths, legs, robot poses with heading arrows, and labelled places; on an occupancy
//! map, the grid itself as the background (an embedded PNG) and the navigation mesh.

use crate::behaviour::Leg;
use crate::navmesh::NavMesh;
use crate::occupancy::{Cell, OccupancyMap};
use crate::shortest_path::Path;
use crate::vehicle::Segment;
use crate::visibility::VisibilityGraph;
use crate::world::{PlaceShape, Pose, World};
use nalgebra::Point2;
use std::fmt::Write;

/// What to draw besides the world itself.
#[derive(Debug, Clone)]
pub struct SvgOptions<'a> {
    /// Picture width in pixels (height follows the aspect ratio).
    pub width: f64,
    /// Draw the inflated obstacles and (if `show_graph`) the graph of this graph.
    pub graph: Option<&'a VisibilityGraph>,
    /// Draw the visibility graph edges (faint) and vertices.
    pub show_graph: bool,
    /// Draw the robots' start poses.
    pub show_robots: bool,
    /// Paths to draw (cycling colours).
    pub paths: Vec<Path>,
    /// Trajectories of lines and arcs (vehicles with a turning radius), drawn with SVG
    /// arcs; pieces driven in reverse are dashed.
    pub curves: Vec<Vec<Segment>>,
    /// Behaviour legs to draw (dashed).
    pub legs: Vec<Leg>,
    /// Extra labelled poses, drawn as disks of the given radius with a heading arrow.
    pub poses: Vec<(String, Pose, f64)>,
    /// The occupancy map the world was made from: drawn as the background (its cells,
    /// embedded as a PNG), the obstacles then as outlines over it, and the navigation
    /// mesh of the first robot (faint) instead of the visibility graph's edges.
    pub occupancy: Option<&'a OccupancyMap>,
}

impl Default for SvgOptions<'_> {
    fn default() -> Self {
        Self {
            width: 800.0,
            graph: None,
            show_graph: true,
            show_robots: true,
            paths: vec![],
            curves: vec![],
            legs: vec![],
            poses: vec![],
            occupancy: None,
        }
    }
}

const COLOURS: [&str; 6] = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"];

struct Frame {
    s: f64,
    min: Point2<f64>,
    max_y: f64,
    margin: f64,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        self.margin + (x - self.min.x) * self.s
    }
    fn y(&self, y: f64) -> f64 {
        self.margin + (self.max_y - y) * self.s
    }
    fn pts(&self, pts: &[Point2<f64>]) -> String {
        let mut out = String::new();
        for p in pts {
            let _ = write!(out, "{:.2},{:.2} ", self.x(p.x), self.y(p.y));
        }
        out
    }
}

impl Frame {
    /// Path data of one segment: a line, or one SVG arc per half turn at most (an SVG arc
    /// cannot close a full circle). The y flip turns counter-clockwise into the SVG
    /// sweep flag 1.
    fn segment(&self, seg: &Segment) -> String {
        let (a, _) = seg.at(0.0);
        let mut d = format!("M{:.2},{:.2}", self.x(a.x), self.y(a.y));
        match *seg {
            Segment::Line { to, .. } => {
                let _ = write!(d, " L{:.2},{:.2}", self.x(to.x), self.y(to.y));
            }
            Segment::Arc { radius, sweep_deg, .. } => {
                let parts = (sweep_deg.abs() / 180.0).ceil().max(1.0) as usize;
                let rr = radius * self.s;
                let flag = u8::from(sweep_deg > 0.0);
                for k in 1..=parts {
                    let (b, _) = seg.at(seg.length() * k as f64 / parts as f64);
                    let _ = write!(d, " A{rr:.2},{rr:.2} 0 0 {flag} {:.2},{:.2}", self.x(b.x), self.y(b.y));
                }
            }
        }
        d
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Renders `world` as a standalone SVG document (y axis pointing up, as in the world).
///
/// ```
/// use geo_planner::{World, svg::{to_svg, SvgOptions}};
/// use nalgebra::Point2;
/// let w = World::builder(Point2::new(0.0, 0.0), Point2::new(10.0, 10.0))
///     .rectangle("box", Point2::new(4.0, 4.0), Point2::new(6.0, 6.0))
///     .build()
///     .unwrap();
/// let svg = to_svg(&w, &SvgOptions::default());
/// assert!(svg.starts_with("<svg") && svg.contains("box"));
/// ```
pub fn to_svg(world: &World, opts: &SvgOptions<'_>) -> String {
    let b = world.bounds();
    let ext = b.extent();
    let margin = 20.0;
    let s = (opts.width.max(50.0) - 2.0 * margin) / ext.x;
    let height = ext.y * s + 2.0 * margin;
    let f = Frame { s, min: b.min, max_y: b.max.y, margin };
    let font = (ext.x.max(ext.y) * s / 60.0).clamp(9.0, 16.0);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}" font-family="sans-serif" font-size="{font:.1}">"##,
        opts.width, height, opts.width, height
    );
    let _ = writeln!(o, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let _ = writeln!(
        o,
        r##"<rect id="bounds" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="black" stroke-width="1.5"/>"##,
        f.x(b.min.x),
        f.y(b.max.y),
        ext.x * s,
        ext.y * s
    );
    if let Some(map) = opts.occupancy {
        o.push_str(&occupancy_image(map, &f));
        let radius = world.robots().first().map_or(0.0, |r| r.radius);
        if let Ok(mesh) = NavMesh::build(world, radius) {
            o.push_str(&mesh_lines(&mesh, &f));
        }
    }
    if let Some(g) = opts.graph {
        let _ = writeln!(
            o,
            r##"<g id="inflated" fill="#f4c27a" fill-opacity="0.45" stroke="#e0a040" stroke-width="0.6">"##
        );
        for piece in g.inflated_pieces() {
            let _ = writeln!(o, r##"<polygon points="{}"/>"##, f.pts(&piece));
        }
        let _ = writeln!(o, "</g>");
    }
    let style = match opts.occupancy {
        // Over the map's own cells the outlines show how they cover them.
        Some(_) => r##"fill="#d62728" fill-opacity="0.12" stroke="#d62728" stroke-width="0.7""##,
        None => r##"fill="#555" stroke="#222" stroke-width="0.8""##,
    };
    let _ = writeln!(o, r##"<g id="obstacles" {style}>"##);
    for (i, ob) in world.obstacles().iter().enumerate() {
        let name = ob.name.clone().unwrap_or_else(|| format!("#{i}"));
        let _ = writeln!(
            o,
            r##"<polygon points="{}"><title>{}</title></polygon>"##,
            f.pts(&ob.vertices),
            escape(&name)
        );
    }
    let _ = writeln!(o, "</g>");
    if let (Some(g), true) = (opts.graph, opts.show_graph && opts.occupancy.is_none()) {
        let _ =
            writeln!(o, r##"<g id="visibility" stroke="#3b6fd6" stroke-opacity="0.25" stroke-width="0.5">"##);
        for (a, c) in g.edges() {
            let _ = writeln!(
                o,
                r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/>"##,
                f.x(a.x),
                f.y(a.y),
                f.x(c.x),
                f.y(c.y)
            );
        }
        let _ = writeln!(o, "</g>");
        let _ = writeln!(o, r##"<g id="vertices" fill="#3b6fd6" fill-opacity="0.6">"##);
        for p in g.nodes() {
            let _ = writeln!(o, r##"<circle cx="{:.2}" cy="{:.2}" r="1.6"/>"##, f.x(p.x), f.y(p.y));
        }
        let _ = writeln!(o, "</g>");
    }
    let _ = writeln!(o, r##"<g id="places">"##);
    for p in world.places() {
        let rp = p.point();
        match &p.shape {
            PlaceShape::Zone(v) => {
                let _ = writeln!(
                    o,
                    r##"<polygon points="{}" fill="#2ca02c" fill-opacity="0.2" stroke="#2ca02c" stroke-width="1"/>"##,
                    f.pts(v)
                );
            }
            PlaceShape::Point(_) => {}
        }
        let (x, y) = (f.x(rp.x), f.y(rp.y));
        let _ = writeln!(
            o,
            r##"<path d="M{:.2},{:.2} l8,8 m0,-8 l-8,8" stroke="#2ca02c" stroke-width="2"/><text x="{:.2}" y="{:.2}" fill="#1a6e1a">{}</text>"##,
            x - 4.0,
            y - 4.0,
            x + 6.0,
            y - 6.0,
            escape(&p.name)
        );
    }
    let _ = writeln!(o, "</g>");
    let _ = writeln!(o, r##"<g id="paths" fill="none" stroke-width="2.2" stroke-linejoin="round">"##);
    for (i, p) in opts.paths.iter().enumerate() {
        let _ = writeln!(
            o,
            r##"<polyline points="{}" stroke="{}"/>"##,
            f.pts(&p.waypoints),
            COLOURS[i % COLOURS.len()]
        );
    }
    for (i, curve) in opts.curves.iter().enumerate() {
        let colour = COLOURS[(opts.paths.len() + i) % COLOURS.len()];
        for seg in curve {
            let dash = if seg.is_reverse() { r#" stroke-dasharray="3,3""# } else { "" };
            let _ = writeln!(o, r#"<path d="{}" stroke="{colour}"{dash}/>"#, f.segment(seg));
        }
    }
    for l in &opts.legs {
        let (a, c) = (l.start.pose.position, l.end.pose.position);
        let _ = writeln!(
            o,
            r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#9467bd" stroke-dasharray="6,4" stroke-width="2.5"/>"##,
            f.x(a.x),
            f.y(a.y),
            f.x(c.x),
            f.y(c.y)
        );
    }
    let _ = writeln!(o, "</g>");
    let mut poses: Vec<(String, Pose, f64)> = Vec::new();
    if opts.show_robots {
        poses.extend(world.robots().iter().map(|r| (r.name.clone(), r.start.pose, r.radius)));
    }
    poses.extend(opts.poses.iter().cloned());
    let _ = writeln!(o, r##"<g id="robots">"##);
    for (name, pose, radius) in &poses {
        let (x, y) = (f.x(pose.position.x), f.y(pose.position.y));
        let r = (radius * s).max(3.0);
        let len = r + 12.0;
        let (hx, hy) = (x + len * pose.heading.cos(), y - len * pose.heading.sin());
        let _ = writeln!(
            o,
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="#1f77b4" fill-opacity="0.35" stroke="#1f77b4" stroke-width="1.2"/><line x1="{x:.2}" y1="{y:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="#0b3d91" stroke-width="2"/><circle cx="{hx:.2}" cy="{hy:.2}" r="2.5" fill="#0b3d91"/><text x="{:.2}" y="{:.2}" fill="#0b3d91">{}</text>"##,
            x + r + 2.0,
            y + r + font,
            escape(name)
        );
    }
    let _ = writeln!(o, "</g>\n</svg>");
    o
}

/// The cells of `map` as an 8-bit grey PNG (free light, occupied dark, unknown grey),
/// row 0 at the top as in the map's image.
pub fn occupancy_png(map: &OccupancyMap) -> Vec<u8> {
    let grey: Vec<u8> = map
        .cells
        .iter()
        .map(|c| match c {
            Cell::Free => 250,
            Cell::Occupied => 40,
            Cell::Unknown => 170,
        })
        .collect();
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, map.width as u32, map.height as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    // Writing to memory fails only on a size png refuses (zero or over 2^31 pixels).
    let written = enc.write_header().and_then(|mut w| w.write_image_data(&grey));
    if written.is_err() {
        out.clear();
    }
    out
}

/// Standard base64 (RFC 4648, padded), for a data URL.
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// The map's cells as an `<image>` placed on the map's frame (rotated by its yaw).
fn occupancy_image(map: &OccupancyMap, f: &Frame) -> String {
    let png = occupancy_png(map);
    if png.is_empty() {
        return String::new();
    }
    let [ox, oy, yaw] = map.yaml.origin;
    let r = map.yaml.resolution * f.s;
    let (w, h) = (map.width as f64 * r, map.height as f64 * r);
    let (x, y) = (f.x(ox), f.y(oy));
    format!(
        r##"<image id="occupancy" x="{x:.2}" y="{:.2}" width="{w:.2}" height="{h:.2}" preserveAspectRatio="none" style="image-rendering:pixelated" transform="rotate({:.3} {x:.2} {y:.2})" href="data:image/png;base64,{}"/>
"##,
        y - h,
        -yaw.to_degrees(),
        base64(&png)
    )
}

/// The mesh's triangle edges, each once, as one faint path.
fn mesh_lines(mesh: &NavMesh, f: &Frame) -> String {
    let mut seen = std::collections::HashSet::new();
    let mut d = String::new();
    for t in mesh.triangles() {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let key = |p: Point2<f64>| (p.x.to_bits(), p.y.to_bits());
            let k = if key(a) < key(b) { (key(a), key(b)) } else { (key(b), key(a)) };
            if seen.insert(k) {
                let _ = write!(d, "M{:.1} {:.1}L{:.1} {:.1}", f.x(a.x), f.y(a.y), f.x(b.x), f.y(b.y));
            }
        }
    }
    format!(
        r##"<path id="navmesh" d="{d}" fill="none" stroke="#3b6fd6" stroke-opacity="0.3" stroke-width="0.4"/>
"##
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_pads_like_rfc_4648() {
        assert_eq!(super::base64(b"Man"), "TWFu");
        assert_eq!(super::base64(b"Ma"), "TWE=");
        assert_eq!(super::base64(b"M"), "TQ==");
        assert_eq!(super::base64(b""), "");
    }
}

// The map: obstacles, closed zones, places, the roadmap faint (drawn when the scene
// changes); each step's trajectory, the robots' next ones ahead (when the plan changes);
// the robots themselves, moved every frame to where their trajectories put them.
"use strict";

const SVG = "http://www.w3.org/2000/svg";

function el(name, attrs, parent) {
  const e = document.createElementNS(SVG, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function robotColour(i) {
  return `hsl(${(i * 137.5) % 360}, 70%, 42%)`;
}

// Where a trajectory `[[t, x, y, heading], ..]` puts its robot at `t`, if `t` is in it.
function along(traj, t) {
  if (!traj.length || t < traj[0][0] || t > traj[traj.length - 1][0]) return null;
  let lo = 0, hi = traj.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (traj[mid][0] <= t) lo = mid; else hi = mid;
  }
  const a = traj[lo], b = traj[hi];
  const f = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 1;
  return [a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), f < 1 ? a[3] : b[3]];
}

const map = {
  svg: null, world: null, flip: 0, robots: new Map(), sceneDrawn: false,

  init(back, plan, svg) {
    this.back = back;
    this.plan = plan;
    this.svg = svg;
    for (const s of [back, plan, svg]) s.innerHTML = "";
    const defs = el("defs", {}, back);
    const hatch = el("pattern", { id: "hatch-red", width: 0.4, height: 0.4, patternUnits: "userSpaceOnUse", patternTransform: "rotate(45)" }, defs);
    el("rect", { width: 0.4, height: 0.4, fill: "#ffebee" }, hatch);
    el("line", { x1: 0, y1: 0, x2: 0, y2: 0.4, stroke: "#c62828", "stroke-width": 0.12 }, hatch);
    this.layers = {};
    for (const name of ["roadmap", "zones", "obstacles", "places"]) {
      this.layers[name] = el("g", { id: `layer-${name}` }, back);
    }
    this.labels = el("g", { id: "layer-labels" }, back);
    this.layers.trajectories = el("g", { id: "layer-trajectories" }, plan);
    this.layers.robots = el("g", { id: "layer-robots" }, svg);
  },

  // World point to the SVG's user space (y up in the world, down in SVG).
  y(v) { return this.flip - v; },

  // World point to the browser window's pixels (for a test's click, say).
  toClient(x, y) {
    const p = this.svg.createSVGPoint();
    p.x = x; p.y = this.y(y);
    const q = p.matrixTransform(this.svg.getScreenCTM());
    return [q.x, q.y];
  },

  // The browser window's pixels to a world point.
  toWorld(cx, cy) {
    const p = this.svg.createSVGPoint();
    p.x = cx; p.y = cy;
    const q = p.matrixTransform(this.svg.getScreenCTM().inverse());
    return [q.x, this.y(q.y)];
  },

  points(vertices) {
    return vertices.map((v) => `${v[0]},${this.y(v[1])}`).join(" ");
  },

  drawScene(scene) {
    const b = scene.bounds;
    this.flip = b.min[1] + b.max[1];
    const box = `${b.min[0]} ${b.min[1]} ${b.max[0] - b.min[0]} ${b.max[1] - b.min[1]}`;
    for (const s of [this.back, this.plan, this.svg]) s.setAttribute("viewBox", box);
    // A robot drawn no smaller than a 150th of the map, to be seen on a large one.
    this.least = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1]) / 150;
    if (!this.sceneDrawn) {
      // The roadmap does not change with the plan: one path, drawn once.
      const d = scene.roadmap.map((e) => `M${e[0]} ${this.y(e[1])}L${e[2]} ${this.y(e[3])}`).join("");
      el("path", { d, class: "roadmap" }, this.layers.roadmap);
      el("rect", { x: b.min[0], y: b.min[1], width: b.max[0] - b.min[0], height: b.max[1] - b.min[1], fill: "none", stroke: "#90a4ae", "stroke-width": 0.05 }, this.layers.roadmap);
      for (const p of scene.places) {
        if (p.zone) el("polygon", { points: this.points(p.zone), class: "zone" }, this.layers.zones);
        else el("circle", { cx: p.point[0], cy: this.y(p.point[1]), r: 0.15, class: "place" }, this.layers.places);
        const t = el("text", { x: p.point[0] + 0.2, y: this.y(p.point[1]) - 0.2, class: "label" }, this.labels);
        t.textContent = p.name;
      }
      this.sceneDrawn = true;
    }
    this.drawObstacles(scene.obstacles, scene.observed || new Set());
    this.drawRobots(scene.robots);
  },

  drawObstacles(obstacles, observed) {
    const layer = this.layers.obstacles;
    layer.innerHTML = "";
    for (const o of obstacles) {
      const cls = o.closed ? "obstacle closed" : observed.has(o.name) ? "obstacle observed" : "obstacle";
      const p = el("polygon", { points: this.points(o.vertices), class: cls, "data-name": o.name }, layer);
      if (o.closed || observed.has(o.name)) el("title", {}, p).textContent = o.name;
    }
  },

  drawRobots(robots) {
    robots.forEach((r, i) => {
      if (this.robots.has(r.name)) return;
      const g = el("g", { class: "robot", "data-robot": r.name }, this.layers.robots);
      const radius = Math.max(r.radius, this.least);
      const scale = radius / r.radius;
      el("circle", { r: radius, fill: robotColour(i), "stroke-width": 0.04 * scale }, g);
      el("line", { x1: 0, y1: 0, x2: radius * 1.4, y2: 0, "stroke-width": 0.06 * scale }, g);
      // Names beside a few robots; a fleet's would cover the map (and cost a text
      // drawn every frame each): there the name is the robot's tooltip.
      let label = null;
      if (robots.length <= 12) {
        label = el("text", { x: radius + 0.1, y: -radius - 0.1, "font-size": 0.5 * scale }, g);
        label.textContent = r.name;
      } else {
        el("title", {}, g).textContent = r.name;
      }
      this.robots.set(r.name, { g, label, colour: robotColour(i), pose: r.pose, start: r.pose, radius: r.radius });
    });
  },

  // Every step's trajectory: the steps in flight solid, the ones ahead dashed, the done
  // ones left out; those the shown revision added drawn thicker.
  drawPlan(steps, revision, selected) {
    const layer = this.layers.trajectories;
    layer.innerHTML = "";
    const added = new Set(revision ? revision.added : []);
    for (const s of steps) {
      if (!s.trajectory || s.trajectory.length < 2 || s.status === "done" || s.status === "failed") continue;
      const r = this.robots.get(s.robot);
      let cls = s.status === "pending" ? "traj ahead" : "traj";
      if (added.has(s.step)) cls += " added";
      if (selected === s.step) cls += " selected";
      el("polyline", {
        points: s.trajectory.map((p) => `${p[1]},${this.y(p[2])}`).join(" "),
        class: cls, stroke: r ? r.colour : "#000", "data-step": s.step, "data-robot": s.robot || "",
        "stroke-width": Math.max(0.07, this.least / 4) * (added.has(s.step) ? 1.7 : 1),
      }, layer);
    }
  },

  // A step whose status alone changed: its trajectory solid once under way, gone once
  // over.
  restyle(s) {
    const line = this.layers.trajectories.querySelector(`polyline[data-step="${s.step}"]`);
    if (!line) return;
    if (s.status === "done" || s.status === "failed") line.remove();
    else line.classList.toggle("ahead", s.status === "pending");
  },

  // Where `robot` is at `t`: on the trajectory of its step under way then, else where
  // its last step before `t` left it, else where its first one starts.
  poseAt(robot, steps, t) {
    let before = null, first = null;
    for (const s of steps) {
      if (s.robot !== robot || !s.trajectory || !s.trajectory.length) continue;
      const tr = s.trajectory;
      const p = along(tr, t);
      if (p) return p;
      const end = tr[tr.length - 1];
      if (end[0] <= t && (!before || end[0] > before[0])) before = end;
      if (!first || tr[0][0] < first[0]) first = tr[0];
    }
    if (before) return [before[1], before[2], before[3]];
    if (first) return [first[1], first[2], first[3]];
    const r = this.robots.get(robot);
    return r ? r.start : null;
  },

  moveRobots(steps, t) {
    for (const [name, r] of this.robots) {
      const p = this.poseAt(name, steps, t);
      if (!p) continue;
      r.pose = p;
      const deg = (-p[2] * 180) / Math.PI;
      r.g.setAttribute("transform", `translate(${p[0]},${this.y(p[1])}) rotate(${deg})`);
      if (r.label) r.label.setAttribute("transform", `rotate(${-deg})`);
    }
  },
};

// The plan in time: one row per robot, a bar per step coloured by its robot and shaded
// by its status, the idle time a step waits for another robot's hatched, the things it
// shares with it marked, the shown revision's kept, removed and added steps outlined,
// and a line at the clock.
"use strict";

const gantt = {
  svg: null, now: null, x: (t) => t, left: 90, top: 18,

  init(svg, nowSvg) {
    this.svg = svg;
    this.nowSvg = nowSvg;
    svg.addEventListener("click", (e) => {
      const step = e.target.dataset && e.target.dataset.step;
      if (step !== undefined) mc.select(Number(step));
    });
  },

  draw(steps, robots, revision, selected, t) {
    const svg = this.svg;
    svg.innerHTML = "";
    const width = svg.clientWidth || 800, height = svg.clientHeight || 240;
    const defs = el("defs", {}, svg);
    const hatch = el("pattern", { id: "hatch", width: 6, height: 6, patternUnits: "userSpaceOnUse", patternTransform: "rotate(45)" }, defs);
    el("rect", { width: 6, height: 6, fill: "#f5f5f5" }, hatch);
    el("line", { x1: 0, y1: 0, x2: 0, y2: 6, stroke: "#9e9e9e", "stroke-width": 2 }, hatch);
    const removed = revision ? revision.removedSteps : [];
    let horizon = Math.max(t, 1);
    for (const s of steps.concat(removed)) horizon = Math.max(horizon, s.end);
    horizon *= 1.04;
    const span = width - this.left - 10;
    this.x = (v) => this.left + (v / horizon) * span;
    const names = robots.map((r) => r.name);
    const rows = Math.max(names.length, 1);
    const rowH = Math.min(26, (height - this.top - 4) / rows);
    const rowOf = (robot) => { const i = names.indexOf(robot); return i < 0 ? rows - 1 : i; };
    const y = (robot) => this.top + rowOf(robot) * rowH;
    // The time axis: a tick every round number of seconds.
    const axis = el("g", { class: "axis" }, svg);
    const step = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000].find((d) => horizon / d <= 12) || 2000;
    for (let v = 0; v <= horizon; v += step) {
      el("line", { x1: this.x(v), x2: this.x(v), y1: this.top - 4, y2: height }, axis);
      el("text", { x: this.x(v) + 2, y: 12 }, axis).textContent = `${v} s`;
    }
    names.forEach((n, i) => {
      const label = el("text", { x: 4, y: y(n) + rowH * 0.7, class: "row-label" }, svg);
      label.textContent = n;
      label.setAttribute("font-size", Math.min(11, rowH));
      el("rect", { x: this.left, y: y(n), width: span, height: rowH, fill: i % 2 ? "#fafafa" : "#fff" }, svg);
    });
    const byRobot = new Map();
    for (const s of steps) {
      if (!byRobot.has(s.robot)) byRobot.set(s.robot, []);
      byRobot.get(s.robot).push(s);
    }
    const pad = Math.min(2, rowH * 0.15);
    for (const [robot, list] of byRobot) {
      list.sort((a, b) => a.start - b.start);
      let free = 0;
      for (const s of list) {
        // Its robot idles from the end of its last step to this one's start when the
        // step waits for another robot's: hatched, with what they share.
        const others = (s.waits || []).filter((w) => { const o = mc.byId.get(w); return o && o.robot !== robot; });
        if (others.length && s.start > free + 1e-6 && s.status !== "failed") {
          const w = el("rect", { x: this.x(free), y: y(robot) + pad, width: Math.max(this.x(s.start) - this.x(free), 1), height: rowH - 2 * pad, class: "wait", "data-step": s.step }, svg);
          el("title", {}, w).textContent = `step ${s.step} waits for step ${others.join(", ")}${s.shared.length ? " (sharing " + s.shared.join(", ") + ")" : ""}`;
        }
        if (s.status !== "failed") free = Math.max(free, s.end);
      }
    }
    const bar = (s, cls) => {
      const colour = (map.robots.get(s.robot) || {}).colour || "#777";
      const r = el("rect", {
        x: this.x(s.start), y: y(s.robot) + pad, width: Math.max(this.x(s.end) - this.x(s.start), 2), height: rowH - 2 * pad,
        fill: colour, class: cls, "data-step": s.step,
      }, svg);
      el("title", {}, r).textContent = `step ${s.step} ${s.action} [${s.start.toFixed(1)}, ${s.end.toFixed(1)}] ${s.status}`;
      return r;
    };
    for (const s of steps) {
      bar(s, this.barClass(s, revision, selected));
      if (s.shared && s.shared.length) {
        const m = el("circle", { cx: this.x(s.start), cy: y(s.robot) + rowH / 2, r: Math.max(2, rowH * 0.2), class: "shared" }, svg);
        el("title", {}, m).textContent = `shares ${s.shared.join(", ")} with step ${s.waits.join(", ")}`;
      }
    }
    for (const s of removed) bar(s, "bar removed");
    this.nowSvg.innerHTML = "";
    this.now = el("line", { x1: this.x(t), x2: this.x(t), y1: this.top - 6, y2: height, class: "now" }, this.nowSvg);
  },

  // A bar's classes: its status, what the shown revision did to it, whether selected.
  barClass(s, revision, selected) {
    let cls = `bar ${s.status}`;
    if (revision && revision.added.includes(s.step)) cls += " added";
    else if (revision && revision.kept.includes(s.step)) cls += " kept";
    if (selected === s.step) cls += " selected";
    return cls;
  },

  // A step whose status or times alone changed: its bar's classes and extent, nothing
  // else drawn again.
  restyle(s, revision, selected) {
    const bar = this.svg.querySelector(`rect.bar[data-step="${s.step}"]`);
    if (!bar) return;
    bar.setAttribute("class", this.barClass(s, revision, selected));
    bar.setAttribute("x", this.x(s.start));
    bar.setAttribute("width", Math.max(this.x(s.end) - this.x(s.start), 2));
  },

  moveNow(t) {
    if (!this.now) return;
    const x = this.x(t);
    this.now.setAttribute("x1", x);
    this.now.setAttribute("x2", x);
  },
};

// Acting on the world from the page: a click drops a rock or closes a zone, a form adds
// a goal or slows a robot. Each is an observation, sent through the protocol as a robot
// stack would send it.
"use strict";

// The side of a dropped rock (m), and of a closed zone.
const ROCK = 0.6, ZONE = 1.6;

const actions = {
  tool: "none", count: 0,

  init() {
    for (const radio of document.querySelectorAll("input[name=tool]")) {
      radio.addEventListener("change", () => {
        this.tool = radio.value;
        map.svg.setAttribute("class", `tool-${this.tool}`);
      });
    }
    map.svg.addEventListener("click", (e) => {
      if (this.tool !== "rock" && this.tool !== "forbid") return;
      const [x, y] = map.toWorld(e.clientX, e.clientY);
      if (this.tool === "rock") this.rock(x, y);
      else this.forbid(x, y);
    });
    document.getElementById("goal-form").addEventListener("submit", (e) => {
      e.preventDefault();
      const words = document.getElementById("goal-task").value.trim().split(/\s+/).filter(Boolean);
      if (words.length) this.observe({ kind: "goal", task: words });
    });
    document.getElementById("slow-form").addEventListener("submit", (e) => {
      e.preventDefault();
      const robot = document.getElementById("slow-robot").value;
      const factor = Number(document.getElementById("slow-factor").value);
      this.observe({ kind: "delay", robot, factor });
    });
  },

  fillRobots(robots) {
    const select = document.getElementById("slow-robot");
    if (select.options.length) return;
    for (const r of robots) {
      const o = document.createElement("option");
      o.value = o.textContent = r.name;
      select.appendChild(o);
    }
  },

  square(x, y, side) {
    const h = side / 2;
    return [[x - h, y - h], [x + h, y - h], [x + h, y + h], [x - h, y + h]];
  },

  // A rock or zone on a robot would leave it nowhere to stand: refused here, with why.
  onRobot(x, y, side) {
    for (const [name, r] of map.robots) {
      const p = r.pose || r.start;
      const dx = Math.max(Math.abs(p[0] - x) - side / 2, 0), dy = Math.max(Math.abs(p[1] - y) - side / 2, 0);
      if (Math.hypot(dx, dy) < r.radius + 0.1) return name;
    }
    return null;
  },

  refuseOnRobot(x, y, side, what) {
    const robot = this.onRobot(x, y, side);
    if (robot) log.add(mc.now(), "error", `not dropped: ${what} on ${robot} would leave it nowhere to stand; drop it ahead of it`, []);
    return robot !== null;
  },

  rock(x, y) {
    if (this.refuseOnRobot(x, y, ROCK, "a rock")) return null;
    this.count += 1;
    return this.observe({ kind: "obstacle", name: `rock ${this.count}`, vertices: this.square(x, y, ROCK) });
  },

  forbid(x, y) {
    if (this.refuseOnRobot(x, y, ZONE, "a closed zone")) return null;
    this.count += 1;
    return this.observe({ kind: "forbid", name: `zone ${this.count}`, vertices: this.square(x, y, ZONE) });
  },

  // Sends `event` at the clock; a clock that moved on meanwhile (`time_back`) is read
  // again and the observation sent once more.
  async observe(event) {
    const sent = performance.now();
    mc.pending = { sent, event };
    for (let attempt = 0; attempt < 2; attempt++) {
      const answer = await link.request({ type: "observe", time: mc.now() + 0.01, event });
      if (answer.type === "ack") return answer;
      if (answer.code === "time_back" && attempt === 0) {
        await mc.resync();
        continue;
      }
      log.add(mc.now(), "error", `refused: ${answer.code}: ${answer.message}`, []);
      return answer;
    }
    return null;
  },
};

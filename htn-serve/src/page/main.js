// The page's state and its loop: what the executive said (the scene, the plan, the
// revisions), a clock that runs between its messages, and one frame per display refresh
// that moves the robots and the now line.
"use strict";

const mc = (window.mc = {
  mission: "", revision: 0, speed: 0, replaying: false,
  clock: { base: 0, wall: performance.now() }, last: 0, finished: null, failed: null,
  scene: null, steps: [], byId: new Map(), observed: new Set(),
  revisions: [], shown: null, selected: null, dirty: true, touched: new Set(),
  frames: 0, fps: 0, fpsLog: [], latencies: [], pending: null,
  // Where the page's time goes (ms, summed): drawing the plan, moving the robots.
  spent: { draw: 0, draws: 0, move: 0, moves: 0 },

  // The mission's clock: the last time the executive told, run on at the simulation's
  // speed (a replay's: the scrubber's).
  now() {
    if (this.replaying) return replay.time;
    if (this.finished) return this.finished.time;
    const t = this.clock.base + ((performance.now() - this.clock.wall) / 1000) * this.speed;
    this.last = Math.max(this.last, t);
    return this.last;
  },

  setClock(t) {
    this.clock = { base: t, wall: performance.now() };
  },

  setScene(scene) {
    this.scene = scene;
    scene.observed = this.observed;
    map.drawScene(scene);
    actions.fillRobots(scene.robots);
    this.dirty = true;
  },

  setPlan(plan) {
    this.steps = plan.steps;
    this.byId = new Map(plan.steps.map((s) => [s.step, s]));
    this.revision = plan.revision;
    this.dirty = true;
  },

  recordRevision(r, time) {
    // The steps it removed, as they were, to draw where they stood.
    const removedSteps = r.removed.map((id) => this.byId.get(id)).filter(Boolean).map((s) => Object.assign({}, s));
    const rev = Object.assign({ time, removedSteps }, r);
    this.revisions.push(rev);
    this.shown = rev;
    log.add(time, "revision", `revision ${r.revision}: ${r.explanation} (kept ${r.kept.length}, removed ${r.removed.length}, added ${r.added.length}${r.valid ? "" : ", NOT VALID"})`, r.removed.concat(r.added), r.revision);
    this.explain();
  },

  explain() {
    const box = document.getElementById("explanation");
    const r = this.shown;
    box.textContent = r ? `revision ${r.revision} at ${r.time.toFixed(1)} s: ${r.explanation} (robots: ${r.robots.join(", ") || "none"}; stability ${(r.stability * 100).toFixed(0)} %)` : "";
  },

  showRevision(n) {
    this.shown = this.revisions.find((r) => r.revision === n) || this.shown;
    this.explain();
    this.dirty = true;
  },

  select(step) {
    this.selected = step;
    log.select(step);
    this.dirty = true;
  },

  async refresh() {
    // The roadmap does not change: asked for once.
    const scene = { type: "scene", roadmap: !map.sceneDrawn };
    const [plan, answer] = await Promise.all([link.request({ type: "plan" }), link.request(scene)]);
    if (plan.type !== "ack" || answer.type !== "ack") throw new Error("the executive refused plan or scene");
    this.setScene(answer);
    this.setPlan(plan);
    this.setClock(Math.max(plan.time, this.now()));
  },

  // Reads the clock and the steps' statuses again.
  async resync() {
    const hello = await link.request({ type: "hello" });
    if (hello.type !== "ack") return;
    if (hello.time > this.now()) this.setClock(hello.time); else this.setClock(Math.max(hello.time, this.now()));
    for (const v of hello.steps) {
      const s = this.byId.get(v.step);
      if (s && (s.status !== v.status || s.end !== v.end)) {
        const shift = v.start - s.start;
        if (shift && s.trajectory) s.trajectory = s.trajectory.map((p) => [p[0] + shift, p[1], p[2], p[3]]);
        Object.assign(s, { status: v.status, start: v.start, end: v.end });
        this.dirty = true;
      }
    }
  },

  async onPush(m) {
    const t = this.now();
    if (m.type === "dispatch") {
      // A step of the plan drawn already only changes colour and extent; a new one is
      // drawn with the rest.
      const known = this.byId.get(m.step);
      const s = known || { step: m.step, robot: m.robot, action: m.action, waits: [], shared: [] };
      Object.assign(s, { status: "dispatched", start: m.start, end: m.end, trajectory: m.trajectory });
      if (known) this.touched.add(s);
      else { this.steps.push(s); this.byId.set(m.step, s); this.dirty = true; }
      if (m.start > this.clock.base) this.setClock(Math.max(m.start, t));
      log.add(m.start, "dispatch", `${m.robot}: step ${m.step} ${m.action} dispatched`, [m.step]);
    } else if (m.type === "echo") {
      const msg = m.message;
      if (msg.type === "report") {
        this.observedAt = msg.time;
        const s = this.byId.get(msg.step);
        if (s) {
          // A step done when expected only changes colour; one done earlier or later
          // moves what follows, drawn again.
          if (msg.status !== "started" && Math.abs(s.end - msg.time) > 1e-6) this.dirty = true;
          s.status = msg.status;
          if (msg.status !== "started") s.end = msg.time;
          this.touched.add(s);
        }
        log.add(msg.time, "report", log.describe(msg), [msg.step]);
      } else if (msg.type === "observe") {
        const e = msg.event;
        if (e.kind === "obstacle" || e.kind === "forbid") this.observed.add(e.name);
        this.observedAt = msg.time;
        log.add(msg.time, "observe", log.describe(msg), []);
      }
    } else if (m.type === "revision") {
      const pushed = performance.now();
      // Its echo came first: the revision is of the observation's (or report's) time.
      this.recordRevision(m, this.observedAt !== undefined ? this.observedAt : t);
      this.revision = m.revision;
      await this.refresh();
      if (this.pending) {
        this.latencies.push({ revision: m.revision, push: pushed - this.pending.sent, drawn: performance.now() - this.pending.sent });
        this.pending = null;
      }
      this.draw();
    } else if (m.type === "finished") {
      this.finished = m;
      log.add(m.time, "finished", `finished: makespan ${m.makespan.toFixed(1)} s`, []);
      this.status("finished", "finished");
    } else if (m.type === "failed") {
      this.failed = m.reason;
      log.add(t, "failed", `failed: ${m.reason}`, []);
      this.status("failed (see the log)", "failed");
    }
  },

  status(text, cls) {
    const s = document.getElementById("status");
    s.textContent = text;
    s.className = cls || "";
  },

  draw() {
    const started = performance.now();
    const t = this.now();
    map.drawPlan(this.steps, this.shown, this.selected);
    gantt.draw(this.steps, this.scene ? this.scene.robots : [], this.shown, this.selected, t);
    this.dirty = false;
    this.spent.draw += performance.now() - started;
    this.spent.draws += 1;
  },

  frame(stamp) {
    this.frames += 1;
    if (this.replaying) replay.advance(this.lastStamp ? (stamp - this.lastStamp) / 1000 : 0);
    this.lastStamp = stamp;
    const t = this.now();
    // Reports come in bursts with many robots: the chart and the trajectories are drawn
    // again at most every 100 ms for them (a revision draws at once).
    if (this.dirty && stamp - (this.drawnAt || 0) > 100) {
      this.draw();
      this.drawnAt = stamp;
    }
    if (!this.dirty && this.touched.size) {
      for (const s of this.touched) {
        gantt.restyle(s, this.shown, this.selected);
        map.restyle(s);
      }
    }
    if (!this.dirty) this.touched.clear();
    const moving = performance.now();
    map.moveRobots(this.steps, t);
    gantt.moveNow(t);
    this.spent.move += performance.now() - moving;
    this.spent.moves += 1;
    document.getElementById("clock").textContent = t.toFixed(1);
    document.getElementById("revision").textContent = this.revision;
    requestAnimationFrame((s) => this.frame(s));
  },

  async start() {
    map.init(document.getElementById("map-back"), document.getElementById("map-plan"), document.getElementById("map"));
    gantt.init(document.getElementById("gantt"), document.getElementById("gantt-now"));
    log.init(document.getElementById("log"));
    link.onPush = (m) => this.onPush(m).catch((e) => console.error(e));
    link.onState = (state) => { if (state === "closed" && !this.finished) this.status("disconnected", "failed"); };
    await link.connect();
    const hello = await link.request({ type: "hello", client: "mission control" });
    this.mission = hello.mission;
    this.speed = hello.simulate || 0;
    this.replaying = Boolean(hello.replay);
    document.getElementById("mission").textContent = `mission ${hello.mission}${this.replaying ? " (replay of " + hello.replay + ")" : ""}${this.speed ? ", simulated at " + this.speed + "x" : ""}`;
    this.setClock(hello.time);
    actions.init();
    if (this.replaying) {
      await this.refresh();
      await replay.start();
    } else {
      await link.request({ type: "subscribe", echo: true });
      await this.refresh();
      setInterval(() => this.resync().catch(() => {}), 1000);
    }
    // Frames per second, over each second.
    setInterval(() => {
      this.fps = this.frames;
      this.fpsLog.push(this.frames);
      this.frames = 0;
      document.getElementById("fps").textContent = `${this.fps} fps`;
    }, 1000);
    requestAnimationFrame((s) => this.frame(s));
    this.ready = true;
  },
});

window.addEventListener("load", () => mc.start().catch((e) => console.error(e)));

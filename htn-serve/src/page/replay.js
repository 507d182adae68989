// Replay: a server started with `--replay DIR` answers `timeline` with the journal's
// messages, each with the plan after it. The scrubber picks a time; the page shows the
// plan of the last message by then, the robots where it puts them, the log up to it.
"use strict";

const replay = {
  entries: [], at: -1, time: 0, playing: false, horizon: 1, fullScene: null,

  async start() {
    const answer = await link.request({ type: "timeline" });
    if (answer.type !== "ack") throw new Error(`timeline refused: ${answer.message}`);
    this.entries = answer.entries;
    this.fullScene = mc.scene;
    for (const e of this.entries) {
      this.horizon = Math.max(this.horizon, e.time);
      for (const s of e.steps) this.horizon = Math.max(this.horizon, s.end);
    }
    const bar = document.getElementById("replay");
    bar.hidden = false;
    const scrub = document.getElementById("replay-scrub");
    scrub.max = this.horizon;
    scrub.addEventListener("input", () => this.seek(Number(scrub.value)));
    document.getElementById("replay-play").addEventListener("click", () => {
      this.playing = !this.playing;
      document.getElementById("replay-play").textContent = this.playing ? "pause" : "play";
    });
    document.getElementById("toolbar").hidden = true;
    this.seek(0);
  },

  // Each frame while playing: four seconds of the mission per second.
  advance(dt) {
    if (!this.playing) return;
    const t = Math.min(this.time + dt * 4, this.horizon);
    if (t >= this.horizon) this.playing = false;
    document.getElementById("replay-scrub").value = t;
    this.seek(t);
  },

  seek(t) {
    this.time = t;
    document.getElementById("replay-at").textContent = `${t.toFixed(1)} s of ${this.horizon.toFixed(1)} s, ${this.entries.length - 1} changes`;
    let k = 0;
    while (k + 1 < this.entries.length && this.entries[k + 1].time <= t) k++;
    if (k === this.at) return;
    this.at = k;
    log.clear();
    mc.revisions = [];
    mc.shown = null;
    mc.observed = new Set();
    const later = new Set();
    for (const e of this.entries.slice(k + 1)) {
      const ev = e.message && e.message.event;
      if (ev && (ev.kind === "obstacle" || ev.kind === "forbid")) later.add(ev.name);
    }
    this.entries.slice(1, k + 1).forEach((e, i) => {
      const m = e.message;
      const ev = m.event;
      if (ev && (ev.kind === "obstacle" || ev.kind === "forbid")) mc.observed.add(ev.name);
      const steps = m.step !== undefined ? [m.step] : [];
      if (m.type !== "tick") log.add(m.time, m.type === "observe" ? "observe" : "report", log.describe(m), steps);
      // The steps a revision removed are those of the plan before it; the steps a
      // message dispatched are those pending before it and dispatched after.
      mc.byId = new Map(this.entries[i].steps.map((s) => [s.step, s]));
      for (const s of e.steps) {
        const was = mc.byId.get(s.step);
        if (s.status !== "pending" && (!was || was.status === "pending")) {
          log.add(s.start, "dispatch", `${s.robot}: step ${s.step} ${s.action} dispatched`, [s.step]);
        }
      }
      for (const r of e.revisions) {
        if (r.type === "revision") mc.recordRevision(r, m.time);
        else log.add(m.time, "failed", `failed: ${r.reason}`, []);
      }
    });
    mc.explain();
    const scene = Object.assign({}, this.fullScene, { obstacles: this.fullScene.obstacles.filter((o) => !later.has(o.name)) });
    mc.setScene(scene);
    mc.setPlan(this.entries[k]);
  },
};

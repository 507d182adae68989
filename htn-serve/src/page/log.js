// The event log: dispatches, reports, observations, revisions, the end; each entry
// names the steps it touched, and a click on it selects them in the map and the chart.
"use strict";

const LOG_LIMIT = 300;

const log = {
  list: null, entries: [],

  init(list) {
    this.list = list;
    list.addEventListener("click", (e) => {
      const li = e.target.closest("li");
      if (!li || !li.dataset.steps) return;
      const first = li.dataset.steps.split(",").filter((s) => s !== "")[0];
      if (first !== undefined) mc.select(Number(first));
      if (li.dataset.revision) mc.showRevision(Number(li.dataset.revision));
    });
  },

  // `kind`: dispatch, report, observe, revision, finished, failed, error; `steps`: the
  // ids it touched.
  add(time, kind, text, steps, revision) {
    const entry = { time, kind, text, steps: steps || [], revision };
    this.entries.push(entry);
    // Kept at its end unless the reader scrolled up.
    const atEnd = this.list.scrollHeight - this.list.scrollTop - this.list.clientHeight < 30;
    const li = document.createElement("li");
    li.className = kind;
    li.dataset.steps = entry.steps.join(",");
    if (revision !== undefined) li.dataset.revision = revision;
    const t = document.createElement("span");
    t.className = "t";
    t.textContent = `${Number(time).toFixed(1)} s`;
    li.appendChild(t);
    li.appendChild(document.createTextNode(text));
    this.list.appendChild(li);
    while (this.list.children.length > LOG_LIMIT) this.list.removeChild(this.list.firstChild);
    if (atEnd && !this.scrolling) {
      this.scrolling = true;
      requestAnimationFrame(() => {
        this.scrolling = false;
        this.list.scrollTop = this.list.scrollHeight;
      });
    }
  },

  clear() {
    this.entries = [];
    this.list.innerHTML = "";
  },

  select(step) {
    for (const li of this.list.children) {
      const ids = li.dataset.steps ? li.dataset.steps.split(",") : [];
      li.classList.toggle("selected", ids.includes(String(step)));
    }
  },

  // A client message, told in words.
  describe(m) {
    if (m.type === "report") return `${m.robot}: step ${m.step} ${m.status}${m.effects ? " (with its effects)" : ""}`;
    if (m.type === "observe") {
      const e = m.event || {};
      if (e.kind === "obstacle") return `observed: obstacle ${e.name}`;
      if (e.kind === "forbid") return `observed: zone ${e.name} closed`;
      if (e.kind === "delay") return `observed: ${e.robot} ${e.factor} times slower`;
      if (e.kind === "goal") return `observed: new goal (${(e.task || []).join(" ")})`;
      if (e.kind === "cancel") return `observed: goal (${(e.task || []).join(" ")}) cancelled`;
      return `observed: ${e.kind}`;
    }
    if (m.type === "tick") return `tick ${m.time}`;
    return m.type;
  },
};

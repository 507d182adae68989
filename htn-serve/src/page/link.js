// The page's link to the executive: one WebSocket to the address the page came from,
// the protocol of docs/executive.md. `request` sends a message and resolves with its
// answer (ack or error); every push goes to `onPush`.
"use strict";

const link = {
  ws: null,
  nextId: 1,
  waiting: new Map(),
  onPush: () => {},
  onState: () => {},

  connect() {
    return new Promise((resolve, reject) => {
      const ws = new WebSocket(`ws://${location.host}/`);
      this.ws = ws;
      ws.onopen = () => { this.onState("open"); resolve(); };
      ws.onerror = () => reject(new Error("the WebSocket to the executive failed"));
      ws.onclose = () => {
        this.onState("closed");
        for (const [, w] of this.waiting) w.reject(new Error("connection closed"));
        this.waiting.clear();
      };
      ws.onmessage = (e) => this.receive(e.data);
    });
  },

  receive(text) {
    let m;
    try { m = JSON.parse(text); } catch (err) { console.warn("not JSON from the server", text); return; }
    if ((m.type === "ack" || m.type === "error") && this.waiting.has(m.re)) {
      const w = this.waiting.get(m.re);
      this.waiting.delete(m.re);
      w.resolve(m);
      return;
    }
    this.onPush(m);
  },

  // Resolves with the answer: `{type:"ack",...}` or `{type:"error",code,message}`.
  request(message) {
    const id = `page-${this.nextId++}`;
    const m = Object.assign({}, message, { id });
    return new Promise((resolve, reject) => {
      if (!this.ws || this.ws.readyState !== WebSocket.OPEN) {
        reject(new Error("not connected"));
        return;
      }
      this.waiting.set(id, { resolve, reject });
      this.ws.send(JSON.stringify(m));
    });
  },
};

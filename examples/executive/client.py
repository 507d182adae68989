#!/usr/bin/env python3
"""A robot stack driving `htn serve` to the end of a mission: the example client of
docs/executive.md.

    python3 examples/executive/client.py [--server CMD] [--listen ws://127.0.0.1:PORT]

By default it spawns `cargo run --release --bin htn -- serve
examples/mission/warehouse.toml --stdio` and talks to it over its pipes (standard
library only). With --listen it connects to a running `htn serve ... --listen` instead
(this needs the `websockets` package). Its robots drive each dispatched step from its
start to its expected end, report it started and done; a rock falls on the sampler's way
to the corner at 5 s, and the loading bay's aisle is closed at 10 s. It prints every
revision and exits 0 once the server says `finished` with every revision valid.
"""

import argparse
import json
import shlex
import subprocess
import sys

ROCK = {"kind": "obstacle", "name": "rock", "vertices": [[2.6, 9.6], [3.2, 9.6], [3.2, 10.2], [2.6, 10.2]]}
ZONE = {"kind": "forbid", "name": "top aisle", "vertices": [[16.0, 14.2], [17.0, 14.2], [17.0, 15.2], [16.0, 15.2]]}
EVENTS = [(5.0, ROCK), (10.0, ZONE)]


class Stdio:
    """The server as a child process: one JSON object per line."""

    def __init__(self, command):
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)

    def send(self, text):
        self.process.stdin.write(text + "\n")
        self.process.stdin.flush()

    def receive(self):
        line = self.process.stdout.readline()
        if not line:
            raise EOFError("the server closed its output")
        return line

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=30)


class Socket:
    """A running server over WebSocket: one JSON object per text frame."""

    def __init__(self, url):
        from websockets.sync.client import connect

        self.socket = connect(url)

    def send(self, text):
        self.socket.send(text)

    def receive(self):
        return self.socket.recv(timeout=30)

    def close(self):
        self.socket.close()


class Stack:
    """The robots: what each drives, and what the server told them."""

    def __init__(self, transport):
        self.transport = transport
        self.next_id = 0
        self.flying = {}  # step -> (robot, expected end)
        self.to_start = []  # dispatched steps to report started
        self.revisions = []
        self.finished = None
        self.failed = None

    def request(self, kind, **fields):
        """Sends a message and reads up to its answer; the pushes before it are handled."""
        self.next_id += 1
        message = {"type": kind, "id": self.next_id, **fields}
        self.transport.send(json.dumps(message))
        while True:
            answer = json.loads(self.transport.receive())
            if answer["type"] in ("ack", "error") and answer.get("re") == self.next_id:
                if answer["type"] == "error":
                    raise RuntimeError(f"{kind} refused: {answer['code']}: {answer['message']}")
                return answer
            self.push(answer)

    def push(self, message):
        kind = message["type"]
        if kind == "dispatch":
            self.flying[message["step"]] = (message["robot"], message["end"])
            self.to_start.append(message["step"])
            print(f"  dispatch {message['step']}: {message['action']} {message['start']:.2f}..{message['end']:.2f} s")
        elif kind == "revision":
            self.revisions.append(message)
            for step in message["removed"]:
                self.flying.pop(step, None)
            print(
                f"  revision {message['revision']}: kept {message['kept']}, removed {message['removed']}, "
                f"added {message['added']}, robots {message['robots']}, valid {message['valid']}: {message['explanation']}"
            )
        elif kind == "finished":
            self.finished = message
        elif kind == "failed":
            self.failed = message["reason"]

    def report(self, step, status, time):
        robot = self.flying[step][0]
        return self.request("report", robot=robot, step=step, status=status, time=time)


def run(stack):
    hello = stack.request("hello", protocol=1, client="client.py")
    print(f"mission {hello['mission']}: {len(hello['steps'])} steps, robots {[r['name'] for r in hello['robots']]}")
    stack.request("subscribe")
    now, events = 0.0, list(EVENTS)
    stack.request("tick", time=now)
    for _ in range(10_000):
        if stack.finished or stack.failed:
            break
        while stack.to_start:
            step = stack.to_start.pop(0)
            if step in stack.flying:
                stack.report(step, "started", now)
        ends = [end for _, end in stack.flying.values()]
        times = ends + [t for t, _ in events]
        # Nothing driving and nothing coming: a later scheduled start.
        now = max(now, min(times)) if times else now + 1.0
        for step, (_, end) in sorted(stack.flying.items(), key=lambda s: s[1][1]):
            if end <= now and step in stack.flying:
                stack.report(step, "done", now)
                stack.flying.pop(step, None)
        while events and events[0][0] <= now:
            _, event = events.pop(0)
            stack.request("observe", time=now, event=event)
        stack.request("tick", time=now)
    if stack.failed:
        print(f"failed: {stack.failed}")
        return 1
    if not stack.finished:
        print("not finished")
        return 1
    invalid = [r["revision"] for r in stack.revisions if not r["valid"]]
    f = stack.finished
    print(f"finished at revision {f['revision']}, time {f['time']:.2f} s, makespan {f['makespan']:.2f} s; "
          f"{len(stack.revisions)} revisions, invalid: {invalid or 'none'}")
    return 1 if invalid else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--server",
        default="cargo run --release --bin htn -- serve examples/mission/warehouse.toml --stdio",
        help="the command that starts the server on --stdio",
    )
    parser.add_argument("--listen", metavar="URL", help="connect to a running server's WebSocket instead")
    args = parser.parse_args()
    transport = Socket(args.listen) if args.listen else Stdio(shlex.split(args.server))
    try:
        return run(Stack(transport))
    finally:
        transport.close()


if __name__ == "__main__":
    sys.exit(main())

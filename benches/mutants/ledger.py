"""The verdicts of benches/mutants.sh, kept by a key that survives moved lines.

cargo-mutants names a mutant by its position ("file:line:col: replace + with - in f"), so
an edit above a function, or a file moved within its group, would make every verdict
below it look new. The ledger keys a verdict by the mutant's description and its rank
among the group's mutants with that description, in source order ("replace + with - in
f #2"): a verdict is kept while its function keeps its name and its mutants their order.
Older ledgers, keyed by position, are read too and rewritten keyed.

    ledger.py settled LEDGER NOW RECHECK OUTDIR  # the --iterate files for cargo-mutants
    ledger.py merge LEDGER NOW OUTDIR            # a run's verdicts into the ledger
    ledger.py rows GROUP LEDGER NOW              # the group's rows of the docs table
"""

import collections
import os
import re
import sys

POSITION = re.compile(r"^([^:]*):(\d+):(\d+): (.*)$")
VERDICTS = ("caught", "missed", "unviable", "timeout")


def keyed(names):
    """Each name's key, ranks taken in source order (file, line, column)."""

    def position(name):
        m = POSITION.match(name)
        return (m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)) if m else ("", 0, 0, name)

    rank = collections.Counter()
    keys = {}
    for name in sorted(set(names), key=position):
        description = position(name)[3]
        rank[description] += 1
        keys[name] = f"{description} #{rank[description]}"
    return keys


def read_now(path):
    with open(path) as f:
        return [line.rstrip("\n") for line in f if line.strip()]


def read_ledger(path):
    """Key -> verdict, the last verdict winning; position-keyed lines converted."""
    if not os.path.exists(path):
        return {}
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if len(parts) >= 2:
                rows.append((parts[0], parts[1]))
    old = keyed([k for k, _ in rows if POSITION.match(k)])
    ledger = {}
    for k, v in rows:
        ledger[old.get(k, k)] = v
    return ledger


def write_ledger(path, ledger):
    with open(path + ".tmp", "w") as f:
        for k, v in ledger.items():
            f.write(f"{k}\t{v}\n")
    os.replace(path + ".tmp", path)


def settled(ledger_path, now_path, recheck, outdir):
    """caught.txt and unviable.txt for --iterate, in the names the tree has now."""
    ledger, now = read_ledger(ledger_path), read_now(now_path)
    keys = keyed(now)
    skip = {"caught"} | (set() if recheck == "1" else {"missed", "timeout"})
    with open(os.path.join(outdir, "caught.txt"), "w") as caught, open(
        os.path.join(outdir, "unviable.txt"), "w"
    ) as unviable:
        for name in now:
            v = ledger.get(keys[name])
            if v in skip:
                caught.write(name + "\n")
            elif v == "unviable":
                unviable.write(name + "\n")
    write_ledger(ledger_path, ledger)


def merge(ledger_path, now_path, outdir):
    ledger, keys = read_ledger(ledger_path), keyed(read_now(now_path))
    # Without cargo-mutants' outcomes the folder holds only what `settled` wrote for it
    # (missed ones among the "caught" it is told to skip): nothing to learn there.
    if not os.path.exists(os.path.join(outdir, "mutants.out", "outcomes.json")):
        write_ledger(ledger_path, ledger)
        return
    for v in VERDICTS:
        path = os.path.join(outdir, "mutants.out", f"{v}.txt")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for name in f:
                name = name.rstrip("\n")
                # A name not in the list (the tree moved since): keyed on its own.
                ledger[keys.get(name) or keyed([name])[name]] = v
    write_ledger(ledger_path, ledger)


def rows(group, ledger_path, now_path):
    ledger, now = read_ledger(ledger_path), read_now(now_path)
    keys = keyed(now)
    order, count = [], collections.defaultdict(collections.Counter)
    for name in now:
        file = name.split(":", 1)[0]
        if file not in count:
            order.append(file)
        count[file][ledger.get(keys[name], "pending")] += 1
    for file in order:
        c = count[file]
        viable = c["caught"] + c["missed"] + c["timeout"]
        rate = f"{100 * (c['caught'] + c['timeout']) / viable:.1f} %" if viable else "-"
        total = sum(c.values())
        print(
            f"| {group} | `{file}` | {total} | {c['caught']} | {c['missed']} | {c['unviable']} "
            f"| {c['timeout']} | {c['pending']} | {rate} |"
        )


if __name__ == "__main__":
    command, args = sys.argv[1], sys.argv[2:]
    {"settled": settled, "merge": merge, "rows": rows}[command](*args)

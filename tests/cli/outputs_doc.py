#!/usr/bin/env python3
"""docs/outputs.md against the tables themselves: every CSV under OUT (the outputs of the
shipped studies, written by run_studies.sh) must have a section in docs/outputs.md whose column
list is exactly the table's header (<...> rows stand for any number of columns), and every
section must name columns with a unit and a meaning. A table of the same name written by a
two-rail study has its own section, headed "### `name` (two rails)": a table matches when it
matches either.

Usage: outputs_doc.py OUT DOCS/outputs.md"""
import csv
import os
import re
import sys


def sections(path):
    """{heading: [column pattern, ...]} from the ### `name` and ### `name` (two rails) headings."""
    out, name, rows = {}, None, []
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^### `([^`]+)`( \(two rails\))?\s*$", line)
        if m:
            if name:
                out[name] = rows
            name, rows = m.group(1) + (m.group(2) or ""), []
            continue
        if line.startswith("## ") and name:
            out[name], name, rows = rows, None, []
            continue
        m = re.match(r"^\| `([^`]+)` \| ([^|]+?) \| (.+) \|\s*$", line)
        if name and m:
            if not m.group(2).strip() or not m.group(3).strip():
                sys.exit(f"FAIL outputs.md: {name}: column {m.group(1)} without unit or meaning")
            rows.append(m.group(1))
    if name:
        out[name] = rows
    return out


def match(cols, pats):
    """cols matched by pats; a pattern <...> takes any number of columns (zero or more)."""
    if not pats:
        return not cols
    if pats[0].startswith("<"):
        return any(match(cols[k:], pats[1:]) for k in range(len(cols) + 1))
    return bool(cols) and cols[0] == pats[0] and match(cols[1:], pats[1:])


def main():
    out, doc = sys.argv[1], sys.argv[2]
    secs = sections(doc)
    def file_pattern(n):
        n = n.replace(" (two rails)", "")
        return re.compile("^" + re.sub(r"<[^>]+>", "[^/]+", re.escape(n).replace(r"\<", "<").replace(r"\>", ">")) + "$")

    patterns = [(file_pattern(n), n) for n in secs]
    fail, seen, n_tables = 0, set(), 0
    for root, _, files in os.walk(out):
        for f in sorted(files):
            if not f.endswith(".csv"):
                continue
            n_tables += 1
            names = [n for p, n in patterns if p.match(f)]
            with open(os.path.join(root, f), newline="", encoding="utf-8") as fh:
                header = next(csv.reader(fh), [])
            if not names:
                print(f"FAIL outputs.md: no section for {f} ({os.path.join(root, f)})")
                fail = 1
                continue
            name = next((n for n in names if match(header, secs[n])), None)
            if name is None:
                docs = " or ".join(",".join(secs[n]) for n in names)
                print(f"FAIL outputs.md: {f}: the table has {','.join(header)}; the doc {docs}")
                fail = 1
                continue
            seen.add(name)
    if fail == 0:
        print(f"ok   outputs.md: {n_tables} tables of {len(seen)} kinds as documented")
    return fail


sys.exit(main())

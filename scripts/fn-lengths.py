#!/usr/bin/env python3
"""List Rust functions longer than N lines (default 100), longest first.

Usage: scripts/fn-lengths.py [-n N] [--summary] [PATH ...]   (default PATH: crates tests)

A function's length is counted from the line of its `fn` keyword to the line of
its closing brace, both included (doc comments and attributes above it do not
count).  The scanner skips comments, string, raw-string, byte-string and char
literals so that braces inside them do not count, and tells lifetimes ('a) from
char literals ('a').  It is a line counter, not a parser: a `fn` without a body
(a trait method's declaration, an extern) is passed over.

With --summary it prints, per crate directory, the number of functions over N
lines and the longest one; the exit code is always 0.
"""
import argparse
import os
import re
import sys

FN_RE = re.compile(r"\bfn\s+([A-Za-z_][A-Za-z0-9_]*)")


def strip(src):
    """Return src with comments and literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        nxt = src[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = src.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c == "/" and nxt == "*":
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', src[i:i + 260]) and not (i and (src[i - 1].isalnum() or src[i - 1] == "_")):
            m = re.match(r'r(#*)"', src[i:])
            end = '"' + m.group(1)
            j = src.find(end, i + len(m.group(0)))
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and src[j] != '"':
                j += 2 if src[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", src[i:i + 12])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:  # a lifetime or a label
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        src = strip(f.read())
    line_of = []
    line = 1
    for ch in src:
        line_of.append(line)
        if ch == "\n":
            line += 1
    for m in FN_RE.finditer(src):
        # find the body's opening brace, or a ';' first (no body)
        j = m.end()
        depth_paren = 0
        while j < len(src):
            ch = src[j]
            if ch in "([<" and ch != "<":
                depth_paren += 1
            elif ch in ")]":
                depth_paren -= 1
            elif ch == ";" and depth_paren == 0:
                j = -1
                break
            elif ch == "{" and depth_paren == 0:
                break
            j += 1
        if j < 0 or j >= len(src):
            continue
        depth, k = 0, j
        while k < len(src):
            if src[k] == "{":
                depth += 1
            elif src[k] == "}":
                depth -= 1
                if depth == 0:
                    break
            k += 1
        if k >= len(src):
            continue
        start, end = line_of[m.start()], line_of[k]
        yield m.group(1), start, end - start + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=100, help="report functions longer than N lines")
    ap.add_argument("--summary", action="store_true", help="counts per crate")
    ap.add_argument("paths", nargs="*", default=["crates", "tests"])
    args = ap.parse_args()
    rows = []
    for root in args.paths:
        walk = [(root, [], [root])] if os.path.isfile(root) else os.walk(root)
        for d, dirs, files in walk:
            # benches/generated: machine output of `rpr derive` (README, length rule)
            dirs[:] = [x for x in dirs if x not in ("target", ".git")
                       and not (x == "generated" and os.path.basename(d) == "benches")]
            for name in files:
                if name.endswith(".rs"):
                    p = name if os.path.isfile(root) else os.path.join(d, name)
                    for fname, start, length in functions(p):
                        if length > args.n:
                            rows.append((length, p, start, fname))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    if args.summary:
        per = {}
        for length, p, start, fname in rows:
            parts = p.split(os.sep)
            key = os.sep.join(parts[:2]) if parts[0] == "crates" else parts[0]
            per.setdefault(key, []).append((length, p, start, fname))
        for key in sorted(per):
            top = per[key][0]
            print(f"{key}: {len(per[key])} over {args.n} lines, longest {top[0]} ({top[3]}, {top[1]}:{top[2]})")
        print(f"total: {len(rows)} functions over {args.n} lines")
    else:
        for length, p, start, fname in rows:
            print(f"{length:5d}  {p}:{start}  {fname}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Layout report for crates/*/src: long files, long functions, module import cycles.

Usage: python3 .ci/layout.py [crate-name ...]

A module is a file (lib.rs = the crate root, a/mod.rs = a). An edge a -> b is a path
`crate::...`, `super::...` or `self::...` in a that names module b or an item b defines
(items re-exported with `pub use` resolve to the module that defines them).
"""
import os
import re
import sys
from collections import defaultdict

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MAX_FILE = 800
MAX_FN = 120
FILE_EXEMPT = {"planners/src/graph/astar.rs"}


def strip(text):
    """Removes comments, strings and char literals, keeping line breaks."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
            continue
        if text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth += 1
                    j += 2
                elif text.startswith("*/", j):
                    depth -= 1
                    j += 2
                else:
                    j += 1
            out.append("\n" * text.count("\n", i, j))
            i = j
            continue
        m = re.match(r'r(#*)"', text[i:i + 10])
        if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = '"' + m.group(1)
            j = text.find(end, i + len(m.group(0)))
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j + 1
            continue
        if c == "'":
            m = re.match(r"'(\\.|\\u\{[0-9a-fA-F]+\}|[^\\'])'", text[i:i + 12])
            if m:
                out.append("' '")
                i += len(m.group(0))
                continue
        out.append(c)
        i += 1
    return "".join(out)


FN_RE = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"[^\"]*\"\s+)?fn\s+(\w+)")


def long_functions(stripped):
    lines = stripped.split("\n")
    found = []
    for i, line in enumerate(lines):
        m = FN_RE.match(line)
        if not m:
            continue
        depth, started, j = 0, False, i
        while j < len(lines):
            for ch in lines[j]:
                if ch == "{":
                    depth += 1
                    started = True
                elif ch == "}":
                    depth -= 1
                elif ch == ";" and not started and depth == 0:
                    break
            else:
                if started and depth == 0:
                    break
                j += 1
                continue
            break
        if started:
            length = j - i + 1
            if length > MAX_FN:
                found.append((m.group(7), i + 1, length))
    return found


def module_of(src, path):
    rel = os.path.relpath(path, src).replace(os.sep, "/")[:-3]
    parts = rel.split("/")
    if parts[-1] in ("lib", "main", "mod"):
        parts = parts[:-1]
    return tuple(parts)


def crate_graph(src):
    files = {}
    for dirpath, _, names in os.walk(src):
        for name in names:
            if name.endswith(".rs"):
                p = os.path.join(dirpath, name)
                files[module_of(src, p)] = p
    stripped = {m: strip(open(p, encoding="utf-8").read()) for m, p in files.items()}
    # Inline `mod x { ... }` blocks (tests) are ignored: cfg(test) modules are cut.
    for m, t in stripped.items():
        stripped[m] = re.sub(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{.*", "", t, flags=re.S)
    reexports = defaultdict(dict)
    use_re = re.compile(r"\bpub(\([^)]*\))?\s+use\s+([^;]+);", re.S)
    for m, t in stripped.items():
        for u in use_re.finditer(t):
            for target, name in expand_use(u.group(2)):
                reexports[m][name] = absolute(m, target, files)
    edges = defaultdict(set)
    path_re = re.compile(r"\b(crate|super|self)((?:::\w+)+)")
    for m, t in stripped.items():
        for use in re.finditer(r"\buse\s+([^;]+);", t, re.S):
            for target, _ in expand_use(use.group(1)):
                add_edge(edges, m, absolute(m, target, files), files, reexports)
        for p in path_re.finditer(t):
            seg = (p.group(1) + p.group(2)).rstrip(":{").split("::")
            add_edge(edges, m, absolute(m, seg, files), files, reexports)
    return files, edges


def expand_use(tree):
    tree = re.sub(r"\s+", "", tree)
    out = []

    def walk(prefix, t):
        depth, start, parts = 0, 0, []
        for i, ch in enumerate(t):
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            elif ch == "," and depth == 0:
                parts.append(t[start:i])
                start = i + 1
        parts.append(t[start:])
        for part in parts:
            if not part:
                continue
            if "{" in part:
                head, rest = part.split("{", 1)
                walk(prefix + [s for s in head.split("::") if s], rest[:-1])
            else:
                name = part.split("as")[0] if re.search(r"\bas\b", part) else part
                segs = [s for s in name.split("::") if s]
                alias = part.split("as")[-1] if re.search(r"\bas\b", part) else segs[-1] if segs else ""
                out.append((prefix + segs, alias))

    walk([], tree)
    return out


def absolute(m, segs, files):
    """The absolute path (module parts + item) of a use path written in module m."""
    if not segs:
        return None
    head, rest = segs[0], segs[1:]
    if head == "crate":
        base = ()
    elif head == "super":
        base = m[:-1]
        while rest and rest[0] == "super":
            base, rest = base[:-1], rest[1:]
    elif head == "self":
        base = m
    else:
        # A relative path naming a child module of m.
        if m + (head,) in files:
            base, rest = m + (head,), rest
        else:
            return None
    return base + tuple(r for r in rest if r != "self")


def add_edge(edges, m, target, files, reexports, depth=0):
    if target is None or depth > 8:
        return
    mod = target
    while mod not in files and mod:
        mod = mod[:-1]
    if mod not in files:
        return
    item = target[len(mod):]
    if item and item[0] in reexports.get(mod, {}):
        src = reexports[mod][item[0]]
        if src is not None and src[:len(src) - 1] != mod:
            add_edge(edges, m, src + item[1:], files, reexports, depth + 1)
            return
    if mod != m and not (len(mod) > len(m) and mod[:len(m)] == m and not item and False):
        edges[m].add(mod)


def cycles(nodes, edges):
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            strong(v)
    return out


def main():
    crates = sys.argv[1:] or sorted(os.listdir(os.path.join(ROOT, "crates")))
    problems = 0
    for crate in crates:
        src = os.path.join(ROOT, "crates", crate, "src")
        if not os.path.isdir(src):
            continue
        files, edges = crate_graph(src)
        for m, p in sorted(files.items()):
            rel = os.path.relpath(p, os.path.join(ROOT, "crates")).replace(os.sep, "/")
            text = open(p, encoding="utf-8").read()
            n = text.count("\n")
            if n > MAX_FILE and rel not in FILE_EXEMPT:
                print(f"long file: {rel}: {n} lines")
                problems += 1
            for name, line, length in long_functions(strip(text)):
                print(f"long fn: {rel}:{line}: {name} is {length} lines")
                problems += 1
        for comp in cycles(sorted(files), edges):
            names = ", ".join("::".join(c) or "<root>" for c in sorted(comp))
            print(f"cycle in {crate}: {names}")
            problems += 1
    print(f"{problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

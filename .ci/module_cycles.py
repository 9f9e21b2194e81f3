#!/usr/bin/env python3
"""Fail on an import circle between the modules of any crate of the workspace.

For every crate root of every workspace member (src/lib.rs, src/main.rs, src/bin/*.rs) the
script reads the `mod` tree (file modules and inline `mod x { .. }` blocks), strips comments
and string literals, and collects every path that starts with `crate::`, `super::`, `self::`
or the name of a module visible from the current one (a child, or in `use` lines a
top-level module, as the 2018 edition's uniform paths allow). A path names the deepest
module it reaches; a name that module re-exports (`pub use child::Thing`) is followed to
the module that defines it. Inline modules count as part of the file that holds them (a
test module's `use super::*` is not an edge), so the graph's nodes are the crate's files;
the paths in an inline `#[cfg(test)] mod` are not counted (a unit test may use any module).

A circle is a strongly connected component of more than one module; the script prints
each with one edge per line and the file line that makes it, and exits 1 if there is any.
docs/design.md, section "Architecture", states the rule this checks.

The edges between a module and its own submodules (a parent that re-exports or calls its
children, a child that uses its parent's types) are not counted: a module and its
submodules are one unit, and a circle is one between units that are not nested. `--strict`
counts them too (every parent/child pair that uses each other is then a circle).

Usage: python3 .ci/module_cycles.py [--verbose] [--strict] [CRATE_DIR ...]
(default: every member of the workspace's Cargo.toml)
"""

import glob
import os
import re
import sys

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def strip(text):
    """Text with comments, string and char literals blanked (line breaks kept)."""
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
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        m = re.match(r'b?r(#*)"', text[i:i + 260]) if c in "rb" and (
            i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")) else None
        if m:
            end = '"' + m.group(1)
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j + 1]))
            i = j + 1
            continue
        if c == "'":
            # A char literal ('a', '\n', '\u{..}'), not a lifetime ('a).
            m = re.match(r"'(\\u\{[0-9a-fA-F]+\}|\\.|[^\\'])'", text[i:i + 12])
            if m:
                out.append(" " * m.end())
                i += m.end()
                continue
        out.append(c)
        i += 1
    return "".join(out)


class Module:
    """One module: its path from the crate root, its file, its children."""

    def __init__(self, path, file, file_module):
        self.path = path  # tuple of names
        self.file = file
        self.file_module = file_module  # path of the file module that holds it
        self.children = {}
        self.reexports = {}  # name -> absolute path (tuple) it re-exports
        self.paths = []  # (kind, segments, line, is_pub, bound name)
        self.test = False  # an inline `#[cfg(test)] mod` (its paths are not counted)


def child_file(parent_file, parent_is_mod_rs, name):
    base = os.path.dirname(parent_file) if parent_is_mod_rs else os.path.splitext(parent_file)[0]
    for cand in (os.path.join(base, name + ".rs"), os.path.join(base, name, "mod.rs")):
        if os.path.exists(cand):
            return cand
    return None


def expand_use(tree):
    """`a::{b, c::{d as e}}` -> [(['a','b'], 'b'), (['a','c','d'], 'e')]: each leaf path with
    the name it binds (globs kept as '*')."""
    tree = re.sub(r"\s+", " ", tree).strip()
    results = []

    def walk(prefix, s):
        parts, depth, cur = [], 0, ""
        for ch in s:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += ch
        if cur.strip():
            parts.append(cur)
        for p in parts:
            p = p.strip()
            if "{" in p:
                head = p[: p.index("{")]
                inner = p[p.index("{") + 1: p.rindex("}")]
                segs = [x.strip() for x in head.split("::") if x.strip()]
                walk(prefix + segs, inner)
            else:
                bound = None
                m = re.fullmatch(r"(.*?)\s+as\s+(" + IDENT + r")", p)
                if m:
                    p, bound = m.group(1), m.group(2)
                segs = [x.strip() for x in p.split("::") if x.strip()]
                if not segs and not prefix:
                    continue
                full = prefix + segs
                if full and full[-1] == "self":
                    full = full[:-1]
                if full:
                    results.append((full, bound or full[-1]))

    walk([], tree.lstrip(":"))
    return results


class Crate:
    def __init__(self, root_file):
        self.root_file = root_file
        self.modules = {}
        self.load((), root_file, True)

    def load(self, path, file, is_dir_owner):
        with open(file, encoding="utf-8") as f:
            raw = f.read()
        text = strip(raw)
        top = Module(path, file, path)
        self.modules[path] = top
        # Scan tokens: `mod name;`, `mod name {`, braces, use statements, paths.
        stack = [(top, 0)]  # (module, brace depth at which it opened)
        depth = 0
        token = re.compile(
            r"(?P<mod>\bmod\s+(?P<mname>" + IDENT + r")\s*(?P<mend>[;{]))"
            r"|(?P<use>\b(?P<pub>pub(\([^)]*\))?\s+)?use\s+(?P<tree>[^;]+);)"
            r"|(?P<path>(?<![\w:])(?P<p>" + IDENT + r"(\s*::\s*" + IDENT + r")+))"
            r"|(?P<open>\{)|(?P<close>\})"
        )
        line_starts = [0]
        for m in re.finditer("\n", text):
            line_starts.append(m.end())

        def lineno(pos):
            lo, hi = 0, len(line_starts)
            while lo + 1 < hi:
                mid = (lo + hi) // 2
                if line_starts[mid] <= pos:
                    lo = mid
                else:
                    hi = mid
            return lo + 1

        pending = []  # (module, name) of file modules to load afterwards
        for m in token.finditer(text):
            cur = stack[-1][0]
            if m.group("mod"):
                name = m.group("mname")
                if m.group("mend") == ";":
                    cf = child_file(file, is_dir_owner, name) if cur is top else None
                    if cur is not top:
                        # `mod x;` inside an inline module: file under the inline path.
                        base = os.path.dirname(file) if is_dir_owner else os.path.splitext(file)[0]
                        rel = cur.path[len(path):]
                        base = os.path.join(base, *rel)
                        for cand in (os.path.join(base, name + ".rs"), os.path.join(base, name, "mod.rs")):
                            if os.path.exists(cand):
                                cf = cand
                                break
                    cur.children[name] = cur.path + (name,)
                    if cf:
                        pending.append((cur.path + (name,), cf))
                else:
                    depth += 1
                    child = Module(cur.path + (name,), file, path)
                    child.test = cur.test or bool(
                        re.search(r"#\[cfg\(test\)\]\s*(#\[[^\]]*\]\s*)*$", text[max(0, m.start() - 200): m.start()]))
                    cur.children[name] = child.path
                    self.modules[child.path] = child
                    stack.append((child, depth))
            elif m.group("use"):
                for segs, bound in expand_use(m.group("tree")):
                    cur.paths.append(("use", segs, lineno(m.start()), bool(m.group("pub")), bound))
            elif m.group("path"):
                segs = [s.strip() for s in m.group("p").split("::")]
                cur.paths.append(("code", segs, lineno(m.start()), False, None))
            elif m.group("open"):
                depth += 1
            elif m.group("close"):
                if len(stack) > 1 and stack[-1][1] == depth:
                    stack.pop()
                depth -= 1
        for child_path, cf in pending:
            self.load(child_path, cf, os.path.basename(cf) == "mod.rs")


    def absolute(self, mod, segs, is_use):
        """The absolute path (tuple) a path written in `mod` names, or None if external."""
        if not segs:
            return None
        head = segs[0]
        if head == "crate":
            return tuple(segs[1:])
        if head in ("self", "super"):
            base = list(mod.path)
            rest = list(segs)
            while rest and rest[0] in ("self", "super"):
                if rest[0] == "super":
                    if not base:
                        return None
                    base.pop()
                rest.pop(0)
            return tuple(base) + tuple(rest)
        if head in mod.children:
            return mod.path + tuple(segs)
        if is_use and not mod.path and head in self.modules[()].children:
            return tuple(segs)
        return None

    def target(self, abspath, seen=None):
        """The module that defines what `abspath` names (following `pub use`)."""
        seen = seen or set()
        k = len(abspath)
        while k > 0 and abspath[:k] not in self.modules:
            k -= 1
        mod = abspath[:k]
        rest = abspath[k:]
        if rest and mod in self.reexports and rest[0] in self.reexports[mod] and (mod, rest[0]) not in seen:
            seen.add((mod, rest[0]))
            return self.target(self.reexports[mod][rest[0]] + rest[1:], seen)
        return mod

    def graph(self, strict=False):
        # Re-exports first: name -> absolute path.
        self.reexports = {}
        for mod in self.modules.values():
            for kind, segs, _, is_pub, bound in mod.paths:
                if kind == "use" and is_pub and segs and segs[-1] != "*":
                    ab = self.absolute(mod, segs, True)
                    if ab is None:
                        continue
                    self.reexports.setdefault(mod.path, {})[bound] = ab
        edges = {}
        for mod in self.modules.values():
            src = mod.file_module
            if mod.test:
                continue
            for kind, segs, line, _, _ in mod.paths:
                ab = self.absolute(mod, segs, kind == "use")
                if ab is None:
                    continue
                if ab and ab[-1] == "*":
                    ab = ab[:-1]
                tgt = self.modules.get(self.target(ab))
                if tgt is None:
                    continue
                tgt = tgt.file_module
                if tgt == src:
                    continue
                if not strict and (src[: len(tgt)] == tgt or tgt[: len(src)] == src):
                    # A module and its own submodules (its private parts, or the parts a
                    # facade re-exports) may use each other; --strict counts these too.
                    continue
                edges.setdefault(src, {}).setdefault(tgt, (mod.file, line))
        return edges


def sccs(nodes, edges):
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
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
            out.append(comp)

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            visit(v)
    return out


def name(path):
    return "crate" if not path else "::".join(path)


def members():
    with open(os.path.join(ROOT, "Cargo.toml"), encoding="utf-8") as f:
        text = f.read()
    block = re.search(r"members\s*=\s*\[(.*?)\]", text, re.S).group(1)
    dirs = []
    for pat in re.findall(r'"([^"]+)"', block):
        dirs += sorted(glob.glob(os.path.join(ROOT, pat)))
    return [d for d in dirs if os.path.exists(os.path.join(d, "Cargo.toml"))]


def roots(crate_dir):
    out = []
    for rel in ("src/lib.rs", "src/main.rs"):
        p = os.path.join(crate_dir, rel)
        if os.path.exists(p):
            out.append(p)
    out += sorted(glob.glob(os.path.join(crate_dir, "src/bin/*.rs")))
    out += sorted(glob.glob(os.path.join(crate_dir, "src/bin/*/main.rs")))
    return out


def main(argv):
    verbose = "--verbose" in argv
    strict = "--strict" in argv
    dirs = [os.path.abspath(a) for a in argv if not a.startswith("--")] or members()
    circles = 0
    checked = 0
    for d in dirs:
        for root in roots(d):
            crate = Crate(root)
            edges = crate.graph(strict)
            files = sorted({m.file_module for m in crate.modules.values()})
            checked += 1
            rel_root = os.path.relpath(root, ROOT)
            nedges = sum(len(v) for v in edges.values())
            bad = [c for c in sccs(files, edges) if len(c) > 1]
            if verbose or bad:
                print(f"{rel_root}: {len(files)} modules, {nedges} edges, {len(bad)} circle(s)")
            for comp in sorted(bad, key=len, reverse=True):
                circles += 1
                members_ = set(comp)
                print(f"  circle of {len(comp)} modules: {', '.join(sorted(name(c) for c in comp))}")
                for a in sorted(comp):
                    for b, (file, line) in sorted(edges.get(a, {}).items()):
                        if b in members_:
                            print(f"    {name(a)} -> {name(b)}   ({os.path.relpath(file, ROOT)}:{line})")
    print(f"module_cycles: {checked} crate roots checked, {circles} import circle(s)")
    return 1 if circles else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

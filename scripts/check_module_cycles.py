#!/usr/bin/env python3
"""Finds import cycles between the modules of each crate under crates/.

usage: scripts/check_module_cycles.py [--root DIR] [--self-test]

Exit 0 with a one-line summary when no crate has a cycle; exit 1 printing one
line per cycle ("crate mission: geography -> scenario -> geography"), each
followed by the source line that makes every edge of it. Python 3 stdlib only.

The rules, kept simple on purpose:

* A module is a file. The crate root is src/lib.rs (and, as a crate of its
  own, src/main.rs); `mod foo;` in it loads foo.rs or foo/mod.rs, and files
  of a foo/ folder are the submodules of foo ("sweep::merge"). Only files
  reached through `mod` declarations from a root count; tests/, benches/ and
  examples/ are other crates. `#[path]` is not followed. The root is named
  "crate".
* Edges come from `use crate::…`, `use super::…`, `use self::…` (use trees
  with braces are expanded) and from `crate::…` / `super::…` paths anywhere
  in code. Comments, doc comments and string literals are not read. A path
  `crate::a::b::Item` is an edge to the deepest module it names (`a::b` if
  b is a module file, else `a`).
* Any item with the attribute exactly `#[cfg(test)]` (a `mod tests { … }`
  block, a `mod tests;` file, a test-only fn or use) is skipped, with the
  file it loads.
* A parent declaring `mod child` is not an import, and a module's paths into
  its own submodules (at any depth) are not edges: the parent owns them.
* A path from a module into one of its ancestors (`use super::X`,
  `crate::X` from anywhere) is an edge to that ancestor only if X is an item
  defined in the ancestor itself (fn, struct, enum, union, trait, type,
  const, static, macro_rules!). If X is something the ancestor imports or
  re-exports (`pub use sibling::X`), the edge goes to the module it comes
  from instead, by the same rules; anything else (an external crate's item)
  makes no edge. A glob `use super::*` counts for each name of the ancestor
  that the importing file mentions.
* Paths that start with another name (`foo::bar`) are either external crates
  or the module's own submodules, so they make no edge.

Every elementary cycle of each strongly connected component is printed,
rotated to start at its alphabetically first module; at most 200 a crate.
"""
import os
import re
import subprocess
import sys
import tempfile

MAX_CYCLES_PER_CRATE = 200
ITEM_KEYWORDS = {"fn", "struct", "enum", "union", "trait", "type", "const", "static"}

# ---------------------------------------------------------------- lexing

TOKEN_RE = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<line_comment>//[^\n]*)
  | (?P<block_comment>/\*)
  | (?P<raw_string>b?r(?P<hashes>\#*)")
  | (?P<string>b?")
  | (?P<char>b?'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]{1,6}\}|.)|[^\\'\n])')
  | (?P<lifetime>'[A-Za-z_][A-Za-z0-9_]*)
  | (?P<ident>(?:r\#)?[A-Za-z_][A-Za-z0-9_]*)
  | (?P<number>[0-9][0-9A-Za-z_.]*)
  | (?P<path_sep>::)
  | (?P<punct>.)
    """,
    re.VERBOSE | re.DOTALL,
)


def tokenize(text):
    """Tokens as (kind, value, line): kind is 'ident' or 'punct' (with '::'
    as one token); comments and literals are dropped."""
    tokens = []
    pos, line, n = 0, 1, len(text)
    while pos < n:
        m = TOKEN_RE.match(text, pos)
        kind = m.lastgroup if m.lastgroup != "hashes" else "raw_string"
        if m.group("raw_string") is not None:
            kind = "raw_string"
        end = m.end()
        if kind == "block_comment":
            depth, end = 1, m.end()
            while depth and end < n:
                if text.startswith("/*", end):
                    depth, end = depth + 1, end + 2
                elif text.startswith("*/", end):
                    depth, end = depth - 1, end + 2
                else:
                    end += 1
        elif kind == "raw_string":
            close = '"' + m.group("hashes")
            found = text.find(close, m.end())
            end = n if found < 0 else found + len(close)
        elif kind == "string":
            end = m.end()
            while end < n and text[end] != '"':
                end += 2 if text[end] == "\\" else 1
            end += 1
        elif kind == "ident":
            tokens.append(("ident", m.group().removeprefix("r#"), line))
        elif kind in ("path_sep", "punct"):
            tokens.append(("punct", m.group(), line))
        line += text.count("\n", pos, end)
        pos = end
    return tokens


# ---------------------------------------------------------------- parsing


def skip_balanced(tokens, i):
    """tokens[i] opens (, [ or {: the index after its closing partner."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    stack = [pairs[tokens[i][1]]]
    i += 1
    while i < len(tokens) and stack:
        v = tokens[i][1]
        if tokens[i][0] == "punct":
            if v in pairs:
                stack.append(pairs[v])
            elif v == stack[-1]:
                stack.pop()
        i += 1
    return i


def skip_item(tokens, i):
    """The index after the item starting at i: its `;` or its `{…}` block."""
    while i < len(tokens):
        kind, v, _ = tokens[i]
        if kind == "punct" and v in "([":
            i = skip_balanced(tokens, i)
            continue
        if kind == "punct" and v == ";":
            return i + 1
        if kind == "punct" and v == "{":
            return skip_balanced(tokens, i)
        i += 1
    return i


def is_cfg_test(tokens, i):
    """tokens[i] is '#': is this `#[cfg(test)]`?"""
    vals = [t[1] for t in tokens[i : i + 7]]
    return vals == ["#", "[", "cfg", "(", "test", ")", "]"]


def parse_use_tree(tokens, i, prefix, out):
    """Expands the use tree at i into out as (segments, alias); returns the
    index after it (at the ',' '}' or ';' that ends it)."""
    segs = list(prefix)
    while i < len(tokens):
        kind, v, _ = tokens[i]
        if kind == "ident" and v == "as":
            alias = tokens[i + 1][1]
            out.append((segs, alias))
            return i + 2
        if kind == "ident":
            segs.append(v)
            i += 1
        elif v == "::":
            i += 1
        elif v == "*":
            out.append((segs + ["*"], None))
            return i + 1
        elif v == "{":
            i += 1
            while i < len(tokens) and tokens[i][1] != "}":
                i = parse_use_tree(tokens, i, segs, out)
                if tokens[i][1] == ",":
                    i += 1
            return i + 1
        else:
            break
    if segs and segs[-1] == "self":
        segs = segs[:-1]
        out.append((segs, segs[-1] if segs else None))
    elif segs:
        out.append((segs, segs[-1]))
    return i


class FileModule:
    """What one file says: its `mod` declarations, its own items, its uses
    and the other paths it writes."""

    def __init__(self, path, text):
        self.path = path
        self.mods = []  # names of non-test `mod x;` declarations
        self.items = set()  # names of items defined at the file's top level
        self.uses = []  # (segments, alias, line, inline_depth, top_level)
        self.paths = []  # (segments, line, inline_depth)
        self.idents = set()  # every identifier written outside test items
        self._parse(tokenize(text))

    def _parse(self, tokens):
        i, depth = 0, 0
        inline = []  # brace depths at which inline `mod x {` blocks opened
        pending_inline = False
        while i < len(tokens):
            kind, v, line = tokens[i]
            if kind == "punct" and v == "#" and is_cfg_test(tokens, i):
                i += 7
                while i < len(tokens) and tokens[i][1] == "#":  # further attributes
                    i = skip_balanced(tokens, i + 1 + (tokens[i + 1][1] == "!"))
                i = skip_item(tokens, i)
                continue
            if kind == "punct":
                if v == "{":
                    depth += 1
                    if pending_inline:
                        inline.append(depth)
                        pending_inline = False
                elif v == "}":
                    if inline and inline[-1] == depth:
                        inline.pop()
                    depth -= 1
                i += 1
                continue
            self.idents.add(v)
            top = depth == 0
            nxt = tokens[i + 1] if i + 1 < len(tokens) else ("", "", 0)
            if v == "use":
                trees = []
                j = parse_use_tree(tokens, i + 1, [], trees)
                for segs, alias in trees:
                    self.uses.append((segs, alias, line, len(inline), top))
                i = skip_item(tokens, j)
                continue
            if v == "mod" and nxt[0] == "ident":
                after = tokens[i + 2][1] if i + 2 < len(tokens) else ""
                if after == ";" and not inline and top:
                    self.mods.append(nxt[1])
                elif after == "{":
                    pending_inline = True
                i += 2
                continue
            if top and not inline and v in ITEM_KEYWORDS and nxt[0] == "ident":
                if not (v == "const" and nxt[1] == "fn"):
                    self.items.add(nxt[1])
            if v == "macro_rules" and nxt[1] == "!":
                self.items.add(tokens[i + 2][1])
            if v in ("crate", "super", "self") and nxt[1] == "::":
                prev = tokens[i - 1][1] if i else ""
                if prev != "::":
                    segs, j = [v], i + 1
                    while j + 1 < len(tokens) and tokens[j][1] == "::" and tokens[j + 1][0] == "ident":
                        segs.append(tokens[j + 1][1])
                        j += 2
                    if v != "self":
                        self.paths.append((segs, line, len(inline)))
                    for s in segs:
                        self.idents.add(s)
                    i = j
                    continue
            i += 1


class Crate:
    """The module tree of one crate root and its edges."""

    def __init__(self, name, root_file, shown_from=None):
        self.name = name
        self.shown_from = shown_from or os.path.dirname(os.path.dirname(os.path.dirname(root_file)))
        self.files = {}  # module path ("crate", "sweep::merge") -> FileModule
        self.children = {}  # module path -> {child name: child module path}
        self._load("crate", root_file, os.path.dirname(root_file))
        self.edges = {}  # (from, to) -> "file:line"
        for mod in self.files:
            self._collect_edges(mod)

    def _load(self, mod, path, child_dir):
        with open(path, encoding="utf-8") as f:
            fm = FileModule(path, f.read())
        self.files[mod] = fm
        self.children[mod] = {}
        for child in fm.mods:
            flat = os.path.join(child_dir, child + ".rs")
            nested = os.path.join(child_dir, child, "mod.rs")
            sub = child if mod == "crate" else mod + "::" + child
            if os.path.isfile(flat):
                self.children[mod][child] = sub
                self._load(sub, flat, os.path.join(child_dir, child))
            elif os.path.isfile(nested):
                self.children[mod][child] = sub
                self._load(sub, nested, os.path.join(child_dir, child))

    @staticmethod
    def parent(mod):
        if mod == "crate":
            return None
        return mod.rsplit("::", 1)[0] if "::" in mod else "crate"

    def is_ancestor(self, a, b):
        """Is a a strict ancestor of b?"""
        p = self.parent(b)
        while p is not None:
            if p == a:
                return True
            p = self.parent(p)
        return False

    def resolve(self, mod, segs, inline_depth, relative=False):
        """(module, rest of the path) named by segs written in mod, or None
        when the path leaves the crate."""
        if not segs:
            return None
        head = segs[0]
        rest = segs[1:]
        if head == "crate":
            node = "crate"
        elif head == "self":
            node = mod
        elif head == "super":
            ups = 0
            while segs and segs[0] == "super":
                ups += 1
                segs = segs[1:]
            rest = segs
            node = mod
            for _ in range(max(0, ups - inline_depth)):
                node = self.parent(node)
                if node is None:
                    return None
        elif relative and head in self.children[mod]:
            node = mod
            rest = segs
        else:
            return None
        while rest and rest[0] in self.children[node]:
            node = self.children[node][rest[0]]
            rest = rest[1:]
        return node, rest

    def targets(self, mod, node, rest, seen=()):
        """Modules that a path from mod reaching node, then naming rest[0],
        depends on, by the rules in this script's docstring."""
        if node == mod or self.is_ancestor(mod, node):
            return []
        if not self.is_ancestor(node, mod):
            return [node]
        if not rest or (node, rest[0]) in seen:
            return []
        seen = seen + ((node, rest[0]),)
        fm = self.files[node]
        if rest[0] == "*":
            names = self.files[mod].idents
            out = [node] if fm.items & names else []
            for segs, alias, _, depth, top in fm.uses:
                if top and alias in names and alias not in fm.items:
                    out += self._via_use(mod, node, segs, depth, seen)
            return out
        if rest[0] in fm.items:
            return [node]
        for segs, alias, _, depth, top in fm.uses:
            if top and alias == rest[0]:
                return self._via_use(mod, node, segs, depth, seen)
        return []

    def _via_use(self, mod, node, segs, depth, seen):
        r = self.resolve(node, segs, depth, relative=True)
        if r is None:
            return []
        target, rest = r
        if target == node:
            return [node] if rest and rest[0] in self.files[node].items else []
        return self.targets(mod, target, rest, seen)

    def _collect_edges(self, mod):
        fm = self.files[mod]
        written = [(segs, line, depth) for segs, _, line, depth, _ in fm.uses]
        written += fm.paths
        for segs, line, depth in written:
            r = self.resolve(mod, segs, depth)
            if r is None:
                continue
            for target in self.targets(mod, r[0], r[1]):
                where = f"{os.path.relpath(fm.path, self.shown_from)}:{line}"
                self.edges.setdefault((mod, target), where)

    def cycles(self):
        """Every elementary cycle, each as a list of modules starting (and,
        implicitly, ending) at its alphabetically first one."""
        graph = {}
        for a, b in self.edges:
            graph.setdefault(a, set()).add(b)
        found = []
        for comp in strongly_connected(graph):
            if len(comp) < 2:
                continue
            for start in sorted(comp):
                allowed = {m for m in comp if m > start}
                stack = [(start, [start])]
                while stack and len(found) < MAX_CYCLES_PER_CRATE:
                    node, path = stack.pop()
                    for nxt in sorted(graph.get(node, ()), reverse=True):
                        if nxt == start:
                            found.append(path)
                        elif nxt in allowed and nxt not in path:
                            stack.append((nxt, path + [nxt]))
        found.sort(key=lambda c: (len(c), c))
        return found


def strongly_connected(graph):
    """Tarjan's strongly connected components of graph {node: successors}."""
    index, low, on, stack, comps, counter = {}, {}, set(), [], [], [0]
    nodes = set(graph) | {b for s in graph.values() for b in s}

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            comps.append(comp)

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return comps


def crates_under(root):
    """(label, root file) of every crate root under root/crates/*/src."""
    out = []
    base = os.path.join(root, "crates")
    for name in sorted(os.listdir(base)):
        src = os.path.join(base, name, "src")
        roots = [f for f in ("lib.rs", "main.rs") if os.path.isfile(os.path.join(src, f))]
        for f in roots:
            label = name if len(roots) == 1 or f == "lib.rs" else name + " (bin)"
            out.append((label, os.path.join(src, f)))
    return out


def check(root):
    """Prints the verdict for the tree at root; returns the exit status."""
    total_cycles, total_modules, crates = 0, 0, crates_under(root)
    for label, root_file in crates:
        crate = Crate(label, root_file, root)
        total_modules += len(crate.files)
        for cycle in crate.cycles():
            total_cycles += 1
            print(f"crate {label}: {' -> '.join(cycle + [cycle[0]])}")
            for a, b in zip(cycle, cycle[1:] + [cycle[0]]):
                print(f"    {a} -> {b}: {crate.edges[(a, b)]}")
    if total_cycles:
        print(f"{total_cycles} module cycle(s) in {len(crates)} crates")
        return 1
    print(f"no module cycles: {len(crates)} crates, {total_modules} modules")
    return 0


# ---------------------------------------------------------------- self-test

SELF_TEST_CRATES = {
    # a -> b -> a, through a `use` and through a path in an expression.
    "cyclic/src/lib.rs": "pub mod a;\npub mod b;\n",
    "cyclic/src/a.rs": "use crate::b::Beta;\npub struct Alpha;\n",
    "cyclic/src/b.rs": "pub struct Beta;\npub fn f() -> usize { crate::a::g() }\n",
    # No cycle: the parent uses its children, children use the parent's own
    # items and the parent's re-export of a sibling, test code and comments
    # point everywhere.
    "acyclic/src/lib.rs": (
        "//! Uses `crate::dem::x`.\n"
        "pub mod dem;\npub mod util;\n"
        "pub use dem::Raster;\n"
        "pub const LIMIT: usize = 3;\n"
        "pub fn read() -> dem::Raster { dem::geotiff::read() }\n"
    ),
    "acyclic/src/util.rs": (
        "use crate::Raster; // a re-export of dem's item: an edge util -> dem\n"
        "pub fn helper(r: &Raster) -> usize { crate::LIMIT }\n"
    ),
    "acyclic/src/dem/mod.rs": (
        "pub mod geotiff;\n"
        "pub struct Raster;\n"
        "#[cfg(test)]\nmod tests { use crate::util::helper; }\n"
    ),
    "acyclic/src/dem/geotiff.rs": (
        "use super::Raster;\n"
        "/* crate::util::helper in a comment */\n"
        'const NOTE: &str = "crate::util::helper";\n'
        "pub fn read() -> Raster { let _ = super::super::LIMIT; Raster }\n"
        "#[cfg(test)]\nmod tests { use super::*; use crate::util::helper; }\n"
    ),
}


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        for rel, text in SELF_TEST_CRATES.items():
            path = os.path.join(tmp, "crates", rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        cyclic = Crate("cyclic", os.path.join(tmp, "crates/cyclic/src/lib.rs"))
        acyclic = Crate("acyclic", os.path.join(tmp, "crates/acyclic/src/lib.rs"))
        failures = []
        if cyclic.cycles() != [["a", "b"]]:
            failures.append(f"cyclic: expected [a, b], got {cyclic.cycles()}")
        if acyclic.cycles():
            failures.append(f"acyclic: expected none, got {acyclic.cycles()}")
        expected_edges = {("util", "crate"), ("util", "dem"), ("dem::geotiff", "dem"), ("dem::geotiff", "crate")}
        if set(acyclic.edges) != expected_edges:
            failures.append(f"acyclic: edges {sorted(acyclic.edges)}, expected {sorted(expected_edges)}")
        run = subprocess.run(
            [sys.executable, os.path.abspath(__file__), "--root", tmp], capture_output=True, text=True
        )
        if run.returncode != 1 or "crate cyclic: a -> b -> a" not in run.stdout or "acyclic" in run.stdout:
            failures.append(f"whole run: exit {run.returncode}, output {run.stdout!r}")
        os.remove(os.path.join(tmp, "crates/cyclic/src/b.rs"))
        with open(os.path.join(tmp, "crates/cyclic/src/b.rs"), "w", encoding="utf-8") as f:
            f.write("pub struct Beta;\n")
        run = subprocess.run(
            [sys.executable, os.path.abspath(__file__), "--root", tmp], capture_output=True, text=True
        )
        if run.returncode != 0 or not run.stdout.startswith("no module cycles: 2 crates"):
            failures.append(f"after removing the cycle: exit {run.returncode}, output {run.stdout!r}")
    for f in failures:
        print("self-test FAILED:", f)
    if not failures:
        print("self-test passed")
    return 1 if failures else 0


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = list(argv)
    if "--self-test" in args:
        return self_test()
    if "--root" in args:
        k = args.index("--root")
        root = args[k + 1]
        del args[k : k + 2]
    if args:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    return check(root)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

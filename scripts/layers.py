#!/usr/bin/env python3
"""Checks the architecture the folders show (ARCHITECTURE.md, "Layers").

1. Crate dependencies: each workspace crate depends only on the crates its
   layer allows (from `cargo metadata`, normal and build dependencies; dev-
   dependencies are for tests and may reach further).
2. Module cycles: within each crate, the graph of `crate::module` references
   between its source files (outside `#[cfg(test)]` modules) has no cycle, a
   parent module's `mod` declarations aside.

Run: python3 scripts/layers.py   (exit 1 and the offending edges on failure)
"""
import json, os, re, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Which workspace crates each crate may depend on (normal dependencies).
ALLOWED = {
    "ecoroute-spec": set(),
    "ecoroute-model": {"ecoroute-spec"},
    "ecoroute-io": {"ecoroute-spec"},
    "ecoroute-diagnosis": {"ecoroute-model", "ecoroute-io"},
    "ecoroute-api": {"ecoroute-model", "ecoroute-io", "ecoroute-diagnosis"},
    # The generator describes the car from the spec alone: it cannot use the model.
    "ecoroute-synth": {"ecoroute-spec"},
    "ecoroute-lab": {"ecoroute-model", "ecoroute-io", "ecoroute-diagnosis", "ecoroute-synth"},
    # Eco-routing on a network: the network type and the model's costs.
    "ecoroute-routing": {"ecoroute-spec", "ecoroute-model"},
    "ecoroute-wasm-boundary": {"ecoroute-spec"},
    # The page's modules: never the development tools.
    "ecoroute-wasm-route": {"ecoroute-api", "ecoroute-model", "ecoroute-io", "ecoroute-wasm-boundary"},
    "ecoroute-wasm-diagnose": {"ecoroute-api", "ecoroute-model", "ecoroute-io", "ecoroute-routing", "ecoroute-spec", "ecoroute-wasm-boundary"},
    "ecoroute": {"ecoroute-spec", "ecoroute-model", "ecoroute-io", "ecoroute-diagnosis", "ecoroute-api", "ecoroute-synth", "ecoroute-lab", "ecoroute-routing"},
}
# Crates whose closure must not reach these (transitively).
FORBIDDEN_CLOSURE = {
    "ecoroute-synth": {"ecoroute-model"},
    "ecoroute-wasm-route": {"ecoroute-lab", "ecoroute-synth"},
    "ecoroute-wasm-diagnose": {"ecoroute-lab", "ecoroute-synth"},
    "ecoroute-api": {"ecoroute-lab", "ecoroute-synth"},
    "ecoroute-model": {"ecoroute-io", "ecoroute-diagnosis"},
    "ecoroute-routing": {"ecoroute-io", "ecoroute-diagnosis"},
}


def crate_deps():
    meta = json.loads(subprocess.check_output(["cargo", "metadata", "--format-version", "1", "--no-deps"], cwd=ROOT))
    deps = {}
    dirs = {}
    for p in meta["packages"]:
        deps[p["name"]] = {d["name"] for d in p["dependencies"] if d["name"].startswith("ecoroute") and d.get("kind") in (None, "build")}
        dirs[p["name"]] = os.path.dirname(p["manifest_path"])
    return deps, dirs


def closure(deps, name):
    seen, todo = set(), [name]
    while todo:
        for d in deps.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def strip_tests(text):
    """The source without `#[cfg(test)] mod x { ... }` blocks and comments."""
    text = re.sub(r"//[^\n]*", "", text)
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text):
        if m.start() < i:
            continue
        out.append(text[i:m.start()])
        depth, j = 1, m.end()
        while j < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            j += 1
        i = j
    out.append(text[i:])
    return "".join(out)


def module_graph(src):
    """Edges between a crate's top-level modules (file or folder under src/)."""
    mods = {}
    for dirpath, _, files in os.walk(src):
        for f in files:
            if not f.endswith(".rs"):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), src)
            top = rel.split(os.sep)[0].removesuffix(".rs")
            if top in ("lib", "main", "bin"):
                continue
            mods.setdefault(top, []).append(os.path.join(dirpath, f))
    edges = {m: set() for m in mods}
    for m, files in mods.items():
        for f in files:
            text = strip_tests(open(f, encoding="utf-8").read())
            for other in re.findall(r"\bcrate::(\w+)", text):
                if other in mods and other != m:
                    edges[m].add(other)
            # `super::x` from a top-level file names a sibling through the root.
            if os.path.dirname(f) == src:
                for other in re.findall(r"\bsuper::(\w+)", text):
                    if other in mods and other != m:
                        edges[m].add(other)
    return edges


def cycles(edges):
    found, state = [], {}
    def visit(n, path):
        state[n] = 1
        for d in sorted(edges[n]):
            if state.get(d) == 1:
                found.append(path[path.index(d):] + [d])
            elif d not in state:
                visit(d, path + [d])
        state[n] = 2
    for n in sorted(edges):
        if n not in state:
            visit(n, [n])
    return found


def main():
    bad = []
    deps, dirs = crate_deps()
    for name, ds in sorted(deps.items()):
        if name not in ALLOWED:
            bad.append(f"{name}: not in scripts/layers.py's table of layers")
            continue
        for d in sorted(ds - ALLOWED[name]):
            bad.append(f"{name} depends on {d}, which its layer does not allow")
        for d in sorted(closure(deps, name) & FORBIDDEN_CLOSURE.get(name, set())):
            bad.append(f"{name} reaches {d} through its dependencies")
    n_edges = 0
    for name, d in sorted(dirs.items()):
        src = os.path.join(d, "src")
        if not os.path.isdir(src):
            continue
        edges = module_graph(src)
        n_edges += sum(len(v) for v in edges.values())
        for c in cycles(edges):
            bad.append(f"{name}: module cycle {' -> '.join(c)}")
    for b in bad:
        print("layers:", b)
    print(f"layers: {len(deps)} crates, {n_edges} module edges, {len(bad)} problems")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()

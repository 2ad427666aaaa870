#!/usr/bin/env python3
"""Checks that includes run only down the floors of docs/architecture.md.

The floors are read from the ```layers block of docs/architecture.md (the one
source of the order): one floor per line, lowest first, `name: module ...`.
For every C++ file under engine/, tools/ and tests/ (and fuzz/, bench/):

  1. each `#include "lsmap/<module>/..."` names a module on a lower floor than
     the file's own module (or the module itself); engine modules include no
     quoted header outside `lsmap/` that is not their own;
  2. an engine module's CMake target (lsmap_add_module in
     engine/<module>/CMakeLists.txt) links every module it links directly
     because it includes it (no stale link), and every module it includes is
     reachable through its links; a module included from a public header
     (engine/<module>/include) must be reachable through PUBLIC_DEPS;
  3. tests/<dir> (lsmap_add_test LIBS, or target_link_libraries in
     tests/<dir>/CMakeLists.txt) and tools/experiments link, directly or
     through other modules, every engine module they include.

Usage: check_layers.py [--root DIR]. Exit 0 when clean, 1 with one line per
violation ("file:line: ..."), 2 when the floors cannot be read.
"""

import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
MODULE_CALL = re.compile(r"lsmap_add_module\s*\((.*?)\)\s*$", re.S | re.M)
TOKEN = re.compile(r"lsmap::(\w+)")
SOURCE_SUFFIXES = {".h", ".hpp", ".cpp", ".cc"}
TOP_FOLDERS = ("engine", "tools", "tests", "fuzz", "bench")


def read_floors(root):
    """Module -> floor number, from the ```layers block of docs/architecture.md."""
    doc = root / "docs" / "architecture.md"
    try:
        text = doc.read_text(encoding="utf-8")
    except OSError as e:
        sys.exit(f"check_layers: cannot read {doc}: {e}")
    block = re.search(r"^```layers\n(.*?)^```", text, re.S | re.M)
    if not block:
        print(f"check_layers: {doc}: no ```layers block (the floors, lowest first)", file=sys.stderr)
        sys.exit(2)
    floors = {}
    for number, line in enumerate(l for l in block.group(1).splitlines() if l.strip()):
        if ":" not in line:
            print(f"check_layers: {doc}: floor line '{line}' lacks 'name: modules'", file=sys.stderr)
            sys.exit(2)
        for module in line.split(":", 1)[1].split():
            if module in floors:
                print(f"check_layers: {doc}: module '{module}' is on two floors", file=sys.stderr)
                sys.exit(2)
            floors[module] = number
    return floors


def owner(rel):
    """The module a file belongs to: engine/<m>/... -> m, tools/... -> tools, ..."""
    parts = rel.parts
    if parts[0] == "engine" and len(parts) > 2:
        return parts[1]
    return parts[0]


def includes_of(path):
    """(line number, included path) of every quoted include of a file."""
    out = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                out.append((number, m.group(1)))
    return out


def cmake_deps(cmake_file):
    """(public, private) lsmap:: dependencies of an lsmap_add_module call."""
    text = re.sub(r"#[^\n]*", "", cmake_file.read_text(encoding="utf-8"))
    call = MODULE_CALL.search(text)
    if not call:
        return None
    public, private, current = set(), set(), None
    for word in call.group(1).split():
        if word in ("SOURCES", "PUBLIC_DEPS", "PRIVATE_DEPS"):
            current = word
            continue
        for dep in TOKEN.findall(word):
            if current == "PUBLIC_DEPS":
                public.add(dep)
            elif current == "PRIVATE_DEPS":
                private.add(dep)
    return public, private


def closure(start, graph):
    seen, todo = set(), list(start)
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo.extend(graph.get(m, ()))
    return seen


def test_links(root):
    """tests/<dir> or tools/experiments -> engine modules its target links."""
    links = {}
    tests_cmake = root / "tests" / "CMakeLists.txt"
    if tests_cmake.exists():
        text = re.sub(r"#[^\n]*", "", tests_cmake.read_text(encoding="utf-8"))
        for m in re.finditer(r"lsmap_add_test\s*\(\s*(\w+)(.*?)\)", text, re.S):
            links["tests/" + m.group(1)] = set(TOKEN.findall(m.group(2)))
        support = re.search(r"target_link_libraries\s*\(\s*lsmap_test_support(.*?)\)", text, re.S)
        links["tests/support"] = set(TOKEN.findall(support.group(1))) if support else set()
    for cmake in list((root / "tests").glob("*/CMakeLists.txt")) + [
        root / "tools" / "experiments" / "CMakeLists.txt"
    ]:
        if not cmake.exists():
            continue
        text = re.sub(r"#[^\n]*", "", cmake.read_text(encoding="utf-8"))
        found = set()
        for m in re.finditer(r"target_link_libraries\s*\((.*?)\)", text, re.S):
            found |= set(TOKEN.findall(m.group(1)))
        if found:
            links.setdefault(cmake.parent.relative_to(root).as_posix(), set()).update(found)
    return links


def check(root):
    floors = read_floors(root)
    problems = []
    engine_modules = sorted(p.name for p in (root / "engine").iterdir() if (p / "CMakeLists.txt").exists())
    for m in engine_modules:
        if m not in floors:
            problems.append(f"engine/{m}: module is on no floor of docs/architecture.md")
    for top in ("tools", "tests"):
        if top not in floors:
            problems.append(f"docs/architecture.md: '{top}' is on no floor")

    # Per file: rule 1. Collect what each engine module (and each test folder) includes.
    included = {}  # engine module -> {dep: first (file, line)}
    included_public = {}
    folder_included = {}  # tests/<dir>, tools/experiments -> {dep: (file, line)}
    for top in TOP_FOLDERS:
        base = root / top
        if not base.exists():
            continue
        for path in sorted(base.rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or "node_modules" in path.parts:
                continue
            rel = path.relative_to(root)
            me = owner(rel)
            my_floor = floors.get(me, floors.get("tests") if top in ("fuzz", "bench") else None)
            for number, target in includes_of(path):
                where = f"{rel.as_posix()}:{number}"
                if target.startswith("lsmap/"):
                    dep = target.split("/")[1]
                    if dep not in floors:
                        problems.append(f"{where}: includes {target}: module '{dep}' is on no floor")
                        continue
                    if dep != me and my_floor is not None and floors[dep] >= my_floor:
                        problems.append(
                            f"{where}: {me} (floor {my_floor}) includes {target} "
                            f"({dep}, floor {floors[dep]}): only lower floors may be included"
                        )
                    if top == "engine" and dep != me:
                        included.setdefault(me, {}).setdefault(dep, where)
                        if rel.parts[2] == "include":
                            included_public.setdefault(me, {}).setdefault(dep, where)
                    if top in ("tests", "tools") and dep in engine_modules:
                        folder = "/".join(rel.parts[:2]) if len(rel.parts) > 2 else rel.parts[0]
                        folder_included.setdefault(folder, {}).setdefault(dep, where)
                elif top == "engine":
                    local = [path.parent / target, root / "engine" / me / "src" / target]
                    if not any(p.exists() for p in local):
                        problems.append(f"{where}: engine/{me} includes \"{target}\", which is not its own")

    # Rule 2: engine modules' CMake links.
    public_graph, full_graph = {}, {}
    for m in engine_modules:
        deps = cmake_deps(root / "engine" / m / "CMakeLists.txt")
        if deps is None:
            problems.append(f"engine/{m}/CMakeLists.txt: no lsmap_add_module call")
            continue
        public_graph[m], full_graph[m] = deps[0], deps[0] | deps[1]
    for m in engine_modules:
        if m not in full_graph:
            continue
        cmake = f"engine/{m}/CMakeLists.txt"
        uses = included.get(m, {})
        for dep in sorted(full_graph[m]):
            if dep in engine_modules and dep not in uses:
                problems.append(f"{cmake}: links lsmap::{dep} but no file of engine/{m} includes lsmap/{dep}/")
        reach = closure(full_graph[m], full_graph)
        for dep, where in sorted(uses.items()):
            if dep not in reach:
                problems.append(f"{where}: engine/{m} includes lsmap/{dep}/ but {cmake} does not link lsmap::{dep}")
        public_reach = closure(public_graph[m], public_graph)
        for dep, where in sorted(included_public.get(m, {}).items()):
            if dep in reach and dep not in public_reach:
                problems.append(
                    f"{where}: a public header of engine/{m} includes lsmap/{dep}/ but {cmake} "
                    f"links lsmap::{dep} only privately"
                )

    # Rule 3: test folders and tools/experiments.
    links = test_links(root)
    support = links.get("tests/support", set())
    for folder, uses in sorted(folder_included.items()):
        if folder not in links or folder == "tools" or folder.startswith("tools/pick"):
            continue  # lsmap and lsmap_pick link lsmap::engine, every module
        linked = links[folder] | (support if folder.startswith("tests/") else set())
        if "engine" in linked:
            continue
        reach = closure(linked, full_graph)
        for dep, where in sorted(uses.items()):
            if dep not in reach:
                problems.append(f"{where}: {folder} includes lsmap/{dep}/ but its target does not link lsmap::{dep}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path)
    args = parser.parse_args()
    problems = check(args.root.resolve())
    for p in problems:
        print(p)
    if problems:
        print(f"check_layers: {len(problems)} violation(s) of the floors in docs/architecture.md", file=sys.stderr)
        return 1
    print("check_layers: includes and links follow the floors of docs/architecture.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())

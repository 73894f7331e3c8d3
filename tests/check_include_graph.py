#!/usr/bin/python3
"""The arrows between the project's C++ files (docs/architecture.md), checked from their #include lines.

A module is a header and the sources that implement it: engine/config.hpp and config.cpp are the
module `engine/config`; a file named X_something.cpp, or the private header X_internal.hpp, belongs
to module X when X.hpp exists (simulation_setup.cpp is part of engine/simulation). The rules:

- no cycle of modules: when module A includes B, nothing B includes may lead back to A;
- the rooms stay apart: common/ includes only common/; engine/ and analysis/ include common/ and
  themselves, never each other; study/ includes common/ and itself; tests/ may include anything.

Usage: check_include_graph.py SOURCE_DIR. Exit 0 when the rules hold, 1 with every broken one named.
"""
import pathlib
import re
import sys

ROOMS = ("common", "engine", "analysis", "study")
MAY_INCLUDE = {"common": {"common"}, "engine": {"common", "engine"}, "analysis": {"common", "analysis"},
               "study": {"common", "study"}}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)


def module_of(path, headers):
    """The module a file belongs to: its room and the stem of the header it implements."""
    room, stem = path.parent.name, path.stem
    if stem.endswith("_internal") and (room, stem[:-len("_internal")]) in headers:
        return room, stem[:-len("_internal")]  # a module's private header
    if (room, stem) in headers:
        return room, stem
    for cut in range(stem.count("_"), 0, -1):  # simulation_setup -> simulation; a_b_c -> a_b, then a
        head = stem.rsplit("_", cut)[0]
        if (room, head) in headers:
            return room, head
    return room, stem


def main(source_dir):
    root = pathlib.Path(source_dir)
    files = [p for room in ROOMS for p in sorted((root / room).glob("*.[ch]pp"))]
    headers = {(p.parent.name, p.stem) for p in files if p.suffix == ".hpp"}
    by_name = {}
    for p in files:
        if p.suffix == ".hpp":
            by_name.setdefault(p.name, []).append(p)
    arrows, problems = {}, []
    for p in files:
        source = module_of(p, headers)
        arrows.setdefault(source, set())
        for name in INCLUDE.findall(p.read_text()):
            # The compiler looks in the file's own room first, then in common/; a name found only in
            # another room is an arrow into that room.
            order = {p.parent.name: 0, "common": 1}
            candidates = sorted(by_name.get(pathlib.Path(name).name, []), key=lambda q: order.get(q.parent.name, 2))
            if not candidates:
                continue  # a generated header (version.hpp) or a library's
            target = module_of(candidates[0], headers)
            if target[0] not in MAY_INCLUDE[source[0]]:
                problems.append(f"{p.relative_to(root)} includes {candidates[0].relative_to(root)}: "
                                f"{source[0]}/ may include only {sorted(MAY_INCLUDE[source[0]])}")
            if target != source:
                arrows[source].add(target)
    # Cycles: a depth-first search that reports each back arrow with the path it closes.
    state, stack = {}, []

    def visit(module):
        state[module] = "open"
        stack.append(module)
        for target in sorted(arrows.get(module, ())):
            if state.get(target) == "open":
                loop = stack[stack.index(target):] + [target]
                problems.append("include cycle: " + " -> ".join("/".join(m) for m in loop))
            elif target not in state:
                visit(target)
        stack.pop()
        state[module] = "done"

    for module in sorted(arrows):
        if module not in state:
            visit(module)
    for problem in problems:
        print(problem)
    count = sum(len(t) for t in arrows.values())
    print(f"{len(arrows)} modules, {count} arrows between them, {len(problems)} broken rules")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))

#!/usr/bin/env python3
"""The house has no arrow running back up: every #include "pbdvr/<module>/..." in src/pbdvr
names the file's own module or one before it in the module order of CONTRIBUTING.md, and inside
robot/ a sub-folder includes only the sub-folders before it (mobile/ and sim/ not each other).

Prints one line per include that breaks the order and exits 1; silent and 0 when there is none.
Run from anywhere: /usr/bin/python3 scripts/check_module_order.py
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# The order written in CONTRIBUTING.md ("Module order"); read from there so the two never differ.
ORDER_RE = re.compile(r"Module order \(a module may use only those before it\):(.*?)\.\s", re.S)
# robot/'s sub-folders: each may use the ranks below its own (mobile and sim share one rank).
ROBOT_RANK = {"common": 0, "gripper": 1, "arm": 2, "mobile": 3, "sim": 3, "repair": 4}
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"pbdvr/([a-z_]+)/(?:([a-z_]+)/)?', re.M)


def module_order():
    text = (ROOT / "CONTRIBUTING.md").read_text(encoding="utf-8")
    match = ORDER_RE.search(text)
    if not match:
        sys.exit("check_module_order: CONTRIBUTING.md has no 'Module order (...)' sentence")
    names = [n.strip() for n in " ".join(match.group(1).split()).split(",")]
    return {name: rank for rank, name in enumerate(names)}


def problems(order):
    src = ROOT / "src" / "pbdvr"
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".h", ".cc"):
            continue
        parts = path.relative_to(src).parts
        own = parts[0]
        if own not in order:
            yield f"{path.relative_to(ROOT)}: module '{own}' is not in CONTRIBUTING.md's order"
            continue
        own_sub = parts[1] if own == "robot" and len(parts) > 2 else None
        text = path.read_text(encoding="utf-8", errors="replace")
        for m in INCLUDE_RE.finditer(text):
            used, sub = m.group(1), m.group(2)
            line = text.count("\n", 0, m.start()) + 1
            where = f"{path.relative_to(ROOT)}:{line}"
            if used not in order:
                yield f"{where}: includes unknown module '{used}'"
            elif order[used] > order[own]:
                yield f"{where}: {own} includes {used}, which comes after it"
            elif used == own == "robot" and own_sub and sub in ROBOT_RANK:
                if sub != own_sub and ROBOT_RANK[sub] >= ROBOT_RANK[own_sub]:
                    yield f"{where}: robot/{own_sub} includes robot/{sub}, not before it"


def main():
    found = list(problems(module_order()))
    for p in found:
        print(p)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Names defined at file scope in anonymous namespaces of two .cc files of one target.

A unity build (PBDVR_UNITY_BUILD) compiles the .cc files of a target as batches of 16, so two
files of one library or test binary that each define, say, `kPi` or `TempPath(...)` in an
anonymous namespace compile alone but not together, and only when a new file moves them into
the same batch. This finds them before the compiler does, whatever the batches. Exit 1 with one
line per clash.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# One folder per target, with its sub-folders (src/pbdvr/robot/arm, ...): the module libraries,
# their tests, the CLI tests (one executable), the Python module. tests/bench builds one
# executable per file.
TARGET_DIRS = sorted(
    [p for p in (ROOT / "src/pbdvr").iterdir() if p.is_dir()]
    + [p for p in (ROOT / "tests").iterdir() if p.is_dir() and p.name not in ("bench", "fuzz")]
    + [ROOT / "python/src", ROOT / "apps/pbdvr"])
# A name qualified by its class (`Fixture::dir_ = ...`) is the class's, not the file's.
DEF = re.compile(
    r"^(?:template\s*<[^>]*>\s*)?(?:(?:static|inline|constexpr|const|struct|class|enum)\s+)*"
    r"[\w:<>,\s\*&]*?(?<!:)\b([A-Za-z_]\w*)\s*(?:\(|=|\{|;)")
TYPE = re.compile(r"^(?:template\s*<[^>]*>\s*)?(?:struct|class|enum(?:\s+class)?|union)\s+([A-Za-z_]\w*)")
SKIP = {"if", "for", "while", "switch", "return", "namespace", "TEST", "TEST_F", "TEST_P",
        "INSTANTIATE_TEST_SUITE_P", "main"}


def anonymous_names(path):
    """Names defined at column 0 inside `namespace {` ... `}  // namespace`."""
    names, depth_anon = set(), False
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith("namespace {"):
            depth_anon = True
            continue
        if depth_anon and line.startswith("}  // namespace"):
            depth_anon = False
            continue
        if not depth_anon or not line or line[0] in " \t}#/":
            continue
        # Aliases and using-declarations may be repeated in one translation unit.
        if line.startswith(("namespace ", "using ")):
            continue
        m = TYPE.match(line) or DEF.match(line)
        if m and m.group(1) not in SKIP:
            names.add(m.group(1))
    return names


def main():
    clashes = []
    for d in TARGET_DIRS:
        if not d.exists():
            continue
        seen = {}
        for f in sorted(d.rglob("*.cc")):
            if "node_modules" in f.parts:
                continue
            for n in anonymous_names(f):
                seen.setdefault(n, []).append(f.relative_to(ROOT).as_posix())
        for n, files in sorted(seen.items()):
            if len(files) > 1:
                clashes.append(f"{n}: {', '.join(files)}")
    for c in clashes:
        print(f"unity-name clash: {c}")
    return 1 if clashes else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Every C++ source in src/, apps/, tests/ and python/ is named in the CMakeLists.txt that
builds it (the nearest one above it). CMake lists its sources explicitly (no GLOB), so a file
that nobody lists would silently not be built or, for a test, not be run; this catches it
before the build. Exit 1 and one line per unlisted file."""
import os
import re
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
files = subprocess.run(["git", "ls-files", "src", "apps", "tests", "python"], cwd=root,
                       capture_output=True, text=True, check=True).stdout.split()
unlisted = []
for f in files:
    if not f.endswith(".cc"):
        continue
    d = os.path.dirname(f)
    while d and not os.path.exists(os.path.join(root, d, "CMakeLists.txt")):
        d = os.path.dirname(d)
    cmake = os.path.join(root, d, "CMakeLists.txt")
    text = open(cmake, encoding="utf-8").read()
    rel = os.path.relpath(f, d)
    if not re.search(r"(^|[\s(/])" + re.escape(rel) + r"($|[\s)])", text, re.M):
        unlisted.append(f"{f}: not named in {os.path.relpath(cmake, root)}")
for line in unlisted:
    print(line, file=sys.stderr)
sys.exit(1 if unlisted else 0)

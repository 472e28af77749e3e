#!/usr/bin/env python3
"""Writes the seed corpus of each fuzz target from the tests: scripts/fuzz calls it.

Usage: fuzz/seeds.py OUT_DIR. OUT_DIR/<target>/ gets one file per seed:
  fuzz_equation: every equation string in the catalogue (surfaces/), the example and test
                 scenes, and the string literals passed to compile() in tests/expr;
  fuzz_scene:    the example and test scene files, including the bad-input catalogue;
  fuzz_off:      the OFF files of the examples, the bad-input catalogue and the small
                 CGAL meshes fetched into build/data (when present).
"""
import hashlib
import pathlib
import re
import sys
import tomllib

root = pathlib.Path(__file__).resolve().parent.parent
out = pathlib.Path(sys.argv[1])


def put(target, data):
    d = out / target
    d.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    (d / hashlib.sha1(data).hexdigest()).write_bytes(data)


def equations(value):
    if isinstance(value, dict):
        for k, v in value.items():
            if k == "equation" and isinstance(v, str):
                yield v
            else:
                yield from equations(v)
    elif isinstance(value, list):
        for v in value:
            yield from equations(v)


scene_files = [p for d in ("examples", "tests", "surfaces") for p in (root / d).rglob("*.toml")]
for path in scene_files:
    text = path.read_bytes()
    if not path.is_relative_to(root / "surfaces"):
        put("fuzz_scene", text)
    try:
        for eq in equations(tomllib.loads(text.decode())):
            put("fuzz_equation", eq)
    except (tomllib.TOMLDecodeError, UnicodeDecodeError):
        pass
literal = re.compile(r'compile\("((?:[^"\\]|\\.)*)"')
for path in (root / "tests" / "expr").glob("*.cpp"):
    for m in literal.finditer(path.read_text()):
        put("fuzz_equation", m.group(1).encode().decode("unicode_escape"))
for d in (root / "examples", root / "tests", root / "build" / "data"):
    for path in d.rglob("*.off"):
        if path.stat().st_size <= 64 * 1024:
            put("fuzz_off", path.read_bytes())
for target in ("fuzz_equation", "fuzz_scene", "fuzz_off"):
    n = len(list((out / target).iterdir())) if (out / target).exists() else 0
    print(f"{target}: {n} seeds")

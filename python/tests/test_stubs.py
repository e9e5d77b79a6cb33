"""The type stubs list exactly the module's public names, and everything public has a
docstring."""

import ast
from pathlib import Path

import pbdvr
from pbdvr import _pbdvr

STUB = Path(__file__).resolve().parents[1] / "pbdvr" / "_pbdvr.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    return names


def public():
    return {n for n in dir(_pbdvr) if not n.startswith("_")} | {"__version__"}


def test_stubs_cover_the_module():
    assert stub_names() == public()


def test_stub_methods_exist():
    tree = ast.parse(STUB.read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            cls = getattr(_pbdvr, node.name)
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
                    assert hasattr(cls, item.name), f"{node.name}.{item.name}"


def test_docstrings():
    for name in public() - {"__version__", "Error", "UsageError"}:
        assert getattr(pbdvr, name).__doc__, name

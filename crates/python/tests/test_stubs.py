"""The type stubs name what the native module exports, with the same parameters."""

import ast
import inspect
import pathlib

import tetcloud
from tetcloud import _tetcloud

STUBS = pathlib.Path(tetcloud.__file__).with_name("_tetcloud.pyi")


def stub_tree():
    return ast.parse(STUBS.read_text())


def test_every_export_has_a_stub():
    tree = stub_tree()
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    exported = {n for n in dir(_tetcloud) if not n.startswith("_")}
    assert exported <= names, exported - names


def test_function_parameters_match():
    tree = stub_tree()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            sig = inspect.signature(getattr(_tetcloud, node.name))
            stub = [a.arg for a in node.args.args + node.args.kwonlyargs]
            assert list(sig.parameters) == stub, node.name
        if isinstance(node, ast.ClassDef):
            cls = getattr(_tetcloud, node.name)
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
                    assert hasattr(cls, item.name), f"{node.name}.{item.name}"
                    member = getattr(cls, item.name)
                    if callable(member) and not isinstance(inspect.getattr_static(cls, item.name), property):
                        try:
                            sig = inspect.signature(member)
                        except (TypeError, ValueError):
                            continue
                        stub = [a.arg for a in item.args.args + item.args.kwonlyargs]
                        params = [p for p in sig.parameters if p not in ("self", "cls")]
                        assert params == [a for a in stub if a != "self"], f"{node.name}.{item.name}"


def test_package_is_typed():
    assert pathlib.Path(tetcloud.__file__).with_name("py.typed").exists()

"""The type stubs say what the package has: every public name, and pack's parameters with
the parameter table's defaults; every argument has its docstring."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import fbpack
from fbpack import _fbpack

PKG = Path(fbpack.__file__).parent


def _stub(name: str) -> ast.Module:
    return ast.parse((PKG / name).read_text())


def _defs(tree: ast.Module) -> dict:
    return {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}


def test_the_package_is_typed():
    assert (PKG / "py.typed").exists()


def test_the_stub_of_the_package_has_its_public_names_and_packs_signature():
    defs = _defs(_stub("__init__.pyi"))
    for name in fbpack.__all__:
        if name not in ("NoPacking", "DatabaseError", "__version__"):
            assert name in defs, name
    stub = defs["pack"].args
    names = [a.arg for a in stub.kwonlyargs]
    real = inspect.signature(fbpack.pack).parameters
    assert names == list(real), (names, list(real))
    for arg, default in zip(stub.kwonlyargs, stub.kw_defaults):
        assert ast.literal_eval(default) == real[arg.arg].default, arg.arg
    for cls in ("Packing", "Database"):
        stub_members = {n.name for n in defs[cls].body if isinstance(n, ast.FunctionDef)}
        real_members = {m for m in dir(getattr(fbpack, cls)) if not m.startswith("_")}
        assert real_members <= stub_members, real_members - stub_members


def test_the_stub_of_the_native_module_has_its_names():
    defs = _defs(_stub("_fbpack.pyi"))
    public = {m for m in dir(_fbpack) if not m.startswith("_") and m != "DEFAULT_SORT_PERIOD"}
    assert public <= set(defs), public - set(defs)


def test_every_argument_is_explained():
    doc = fbpack.pack.__doc__
    for name in inspect.signature(fbpack.pack).parameters:
        assert f"    {name}: " in doc, name
    for f in (fbpack.run, fbpack.analyze, fbpack.Database.query, fbpack.Database.jobs):
        for name in inspect.signature(f).parameters:
            if name not in ("self", "packing"):
                assert f"{name}:" in f.__doc__, (f.__name__, name)

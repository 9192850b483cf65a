# SPDX-License-Identifier: BSD-3-Clause
# The type stubs (python/dexplan/__init__.pyi) describe exactly the module's API.
import ast
import inspect
import pathlib

import dexplan
from dexplan import _core


def stub_tree():
    path = pathlib.Path(dexplan.__file__).with_name("__init__.pyi")
    return ast.parse(path.read_text())


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_stubs_name_every_function_and_class():
    tree = stub_tree()
    stubbed = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            stubbed.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            stubbed.add(node.target.id)
    module = public(dir(_core)) | {"__version__"}
    aliases = {"StrPath", "Finger", "ContactModel"}
    assert module == stubbed - aliases
    assert set(dexplan.__all__) == module


def test_stubs_name_every_member():
    tree = stub_tree()
    for node in tree.body:
        if not isinstance(node, ast.ClassDef) or node.name == "InputError":
            continue
        stubbed = set()
        for item in node.body:
            if isinstance(item, ast.FunctionDef):
                stubbed.add(item.name)
            elif isinstance(item, ast.AnnAssign):
                stubbed.add(item.target.id)
        cls = getattr(_core, node.name)
        members = {n for n, _ in inspect.getmembers(cls) if not n.startswith("_")}
        assert public(stubbed) == members, node.name

# SPDX-License-Identifier: BSD-3-Clause
# The type stubs (python/dexplan/__init__.pyi) describe exactly the module's API.
import ast
import re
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


def signature_names(doc):
    """Parameter names of a pybind11 docstring's first line, `name(a: T, *, b: T = d, **kwargs)`."""
    first = doc.splitlines()[0]
    inside = first[first.index("(") + 1:first.rindex(")")]
    names = re.findall(r"(?:^|, )(\w+): ", inside)
    if "**kwargs" in inside:
        names.append("**kwargs")
    return [n for n in names if n != "self"]


def stub_names(function):
    a = function.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg != "self"]
    if a.kwarg is not None:
        names.append("**" + a.kwarg.arg)
    return names


def test_stubs_have_the_parameters_of_every_function_and_method():
    checked = 0
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            pairs = [(node, getattr(_core, node.name))]
        elif isinstance(node, ast.ClassDef) and node.name != "InputError":
            cls = getattr(_core, node.name)
            pairs = [(item, getattr(cls, item.name)) for item in node.body
                     if isinstance(item, ast.FunctionDef) and item.name != "__bool__"
                     and not any(getattr(d, "id", "") == "property" for d in item.decorator_list)]
        else:
            continue
        for stub, real in pairs:
            assert stub_names(stub) == signature_names(real.__doc__), stub.name
            checked += 1
    assert checked >= 20

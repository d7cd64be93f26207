"""The package's surface: the stubs match the module, every public name has a docstring,
set_threads, and the GIL is released while the Rust code works."""

from __future__ import annotations

import ast
import threading
from pathlib import Path

import numpy as np
import pytest

import gvcover
from conftest import CASE_5_2_1

STUB = Path(gvcover.__file__).with_name("__init__.pyi")
STUB_ONLY = {"Problem", "StepInfo", "Tie", "FloatArray", "ArrayLike"}


def stub_names():
    tree = ast.parse(STUB.read_text())
    classes = {}
    functions = set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("__")
            } | {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def test_py_typed_and_stubs_ship_with_the_package():
    assert STUB.is_file()
    assert STUB.with_name("py.typed").is_file()


def test_stubs_and_module_name_the_same_things():
    classes, functions = stub_names()
    for name in functions:
        assert callable(getattr(gvcover, name)), name
    for name, members in classes.items():
        if name in STUB_ONLY:
            continue
        cls = getattr(gvcover, name)
        public = {m for m in dir(cls) if not m.startswith("_")}
        if issubclass(cls, BaseException):
            public = {"problems"} if name == "ScenarioError" else set()
        assert public == members, f"{name}: only at run time {public - members}, only in the stub {members - public}"
    exported = set(gvcover.__all__) - {"__version__"}
    assert exported == (set(classes) - STUB_ONLY) | functions


def test_every_public_name_has_a_docstring():
    for name in gvcover.__all__:
        obj = getattr(gvcover, name)
        if name == "__version__":
            continue
        assert obj.__doc__ and obj.__doc__.strip(), name
        if isinstance(obj, type):
            for member in dir(obj):
                if member.startswith("_") or issubclass(obj, BaseException):
                    continue
                doc = getattr(obj, member).__doc__ if not isinstance(getattr(obj, member, None), property) else getattr(obj, member).__doc__
                attr = obj.__dict__.get(member)
                doc = getattr(attr, "__doc__", None) or doc
                assert doc and doc.strip(), f"{name}.{member}"


def test_set_threads_does_not_change_results():
    sc = gvcover.Scenario.load(CASE_5_2_1)
    gvcover.set_threads(1)
    try:
        assert gvcover.get_threads() == 1
        one = sc.evaluate().to_json()
        g1 = sc.gradient()
        gvcover.set_threads(2)
        assert gvcover.get_threads() == 2
        assert sc.evaluate().to_json() == one
        assert np.array_equal(sc.gradient(), g1)
    finally:
        gvcover.set_threads(None)
    with pytest.raises(ValueError, match="at least 1"):
        gvcover.set_threads(0)


def big_disk_scenario(n=3000):
    rng = np.random.default_rng(7)
    agents = "".join(
        f"[[agents]]\nposition = [{x!r}, {y!r}]\nradius = 0.6\nuncertainty = {{ horizontal = 0.05 }}\n"
        for x, y in rng.uniform(0, 100, size=(n, 2)).tolist()
    )
    return gvcover.Scenario.from_toml(
        'name = "many"\n[region]\nouter = [[0, 0], [100, 0], [100, 100], [0, 100]]\n'
        '[sensor]\nkind = "disk"\n' + agents
    )


def test_evaluate_releases_the_gil():
    """While one thread evaluates, another runs Python: it could not if the GIL were held."""
    sc = big_disk_scenario()
    started, done = threading.Event(), threading.Event()

    def work():
        started.set()
        for _ in range(3):
            sc.evaluate()
        done.set()

    thread = threading.Thread(target=work)
    thread.start()
    started.wait()
    count = 0
    while not done.is_set():
        count += 1
    thread.join()
    assert count > 10_000, count

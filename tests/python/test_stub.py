"""The committed stub of libtofu._core (bindings/python/src/libtofu/_core.pyi,
written by hand for its exact types) is current: pybind11-stubgen's stub of
the built module (bindings/python/tools/stubgen.py) has no class, function,
member or parameter that the committed one lacks or names differently."""

import ast
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import REPO

STUBGEN = REPO / "bindings" / "python" / "tools" / "stubgen.py"

COMMITTED = REPO / "bindings" / "python" / "src" / "libtofu" / "_core.pyi"
# What a stub need not repeat: pybind11's defaults for every class.
IGNORED = {"__repr__", "__eq__", "__hash__", "__getstate__", "__setstate__", "__all__"}


def _signature(f: ast.FunctionDef):
    """Parameter names (pybind11's unnamed argN as '*'), keyword-only names,
    the names with defaults, and whether *args / **kwargs are taken."""
    a = f.args
    positional = [x.arg for x in a.posonlyargs + a.args]
    with_default = positional[len(positional) - len(a.defaults):] if a.defaults else []
    with_default += [x.arg for x, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None]
    return (
        tuple("*" if re.fullmatch(r"arg\d+", p) else p for p in positional),
        tuple(x.arg for x in a.kwonlyargs),
        frozenset(with_default),
        a.vararg is not None,
        a.kwarg is not None,
    )


def _is_setter(f: ast.FunctionDef) -> bool:
    return any(isinstance(d, ast.Attribute) and d.attr == "setter" for d in f.decorator_list)


def _surface(path: pathlib.Path):
    """{'World.step': {signatures}, 'World': {'class'}, 'Report.tick': {'attribute'}, ...};
    property setters under 'World.tool=' ."""
    out = {}

    def walk(body, prefix):
        for n in body:
            if isinstance(n, ast.FunctionDef) and n.name not in IGNORED:
                key = prefix + n.name + ("=" if _is_setter(n) else "")
                out.setdefault(key, set()).add(_signature(n))
            elif isinstance(n, ast.ClassDef):
                out.setdefault(prefix + n.name, set()).add("class")
                walk(n.body, prefix + n.name + ".")
            elif isinstance(n, (ast.AnnAssign, ast.Assign)):
                for t in [n.target] if isinstance(n, ast.AnnAssign) else n.targets:
                    if isinstance(t, ast.Name) and t.id not in IGNORED:
                        out.setdefault(prefix + t.id, set()).add("attribute")

    walk(ast.parse(path.read_text()).body, "")
    return out


@pytest.fixture(scope="module")
def surfaces(tmp_path_factory):
    # in a process of its own: this one imported libtofu, whose __init__
    # wraps the module's functions (their signatures then read *args, **kwargs)
    out = tmp_path_factory.mktemp("stubgen")
    subprocess.run([sys.executable, str(STUBGEN), str(out)], check=True, capture_output=True, text=True)
    generated = out / "libtofu" / "_core.pyi"
    return _surface(generated), _surface(COMMITTED)


def test_every_generated_name_is_in_the_committed_stub(surfaces):
    generated, committed = surfaces
    missing = []
    for name, kinds in generated.items():
        if name.startswith("_") or ("._" in name and not re.search(r"\.__\w+__=?$", name)):
            continue  # private
        if name.endswith("="):
            continue  # setters: a frozen class's raise FrozenError, so its stub shows none
        if name.endswith(".__init__") and kinds == {((("self",), (), frozenset(), True, True))}:
            continue  # not made by calling it (its docstring says how)
        if name not in committed:
            missing.append(name)
    assert not missing, f"in the module but not in {COMMITTED.name}: {sorted(missing)}"


def test_parameters_match_the_module(surfaces):
    generated, committed = surfaces
    differ = []
    for name in sorted(set(generated) & set(committed)):
        gen = {s for s in generated[name] if isinstance(s, tuple)}
        com = {s for s in committed[name] if isinstance(s, tuple)}
        if not gen or not com:
            continue
        # the committed stub may spell out the keywords pybind11 passes as
        # **kwargs (Material(model, *, total_mass=..., ...)): compare the rest
        if any(g[4] for g in gen):
            gen = {g[:1] for g in gen}
            com = {c[:1] for c in com}
        for g in gen:
            if not any(len(g[0]) == len(c[0]) and all(a == "*" or a == b for a, b in zip(g[0], c[0])) and g[1:] == c[1:]
                       for c in com):
                differ.append(f"{name}: module {g}, stub {sorted(com)}")
    assert not differ, "\n".join(differ)

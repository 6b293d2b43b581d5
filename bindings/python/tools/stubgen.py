#!/usr/bin/env python3
"""The stub of libtofu._core as pybind11-stubgen sees the module.

    python bindings/python/tools/stubgen.py OUTDIR   writes OUTDIR/libtofu/_core.pyi

The committed stub (bindings/python/src/libtofu/_core.pyi) is written by hand:
the binding takes every argument as a Python object and converts it itself
(to name the argument in its errors), so the generated stub types every
parameter as typing.Any, where the committed one says Vec3, ArrayLike, int.
tests/python/test_stub.py checks that both describe the same API: the same
classes, functions, members and parameters.

The extension is loaded on its own: the package's __init__ wraps its
functions (libtofu/_signatures.py), which would hide their signatures.
"""
import importlib.util
import pathlib
import sys
import types


def load_raw_core():
    """libtofu._core without running libtofu/__init__.py."""
    spec = importlib.util.find_spec("libtofu")
    if spec is None or spec.origin is None:
        sys.exit("stubgen.py: libtofu is not installed in this python (make python)")
    if "libtofu" in sys.modules:
        sys.exit("stubgen.py: libtofu is imported already (its functions are wrapped): run this in a process of its own")
    package = types.ModuleType("libtofu")
    package.__path__ = [str(pathlib.Path(spec.origin).parent)]
    sys.modules["libtofu"] = package
    import libtofu._core as core

    return core


def generate(out_dir):
    """Writes out_dir/libtofu/_core.pyi; returns its path."""
    import pybind11_stubgen

    load_raw_core()
    argv = sys.argv
    sys.argv = ["pybind11-stubgen", "libtofu._core", "-o", str(out_dir)]
    try:
        pybind11_stubgen.main()
    finally:
        sys.argv = argv
    return pathlib.Path(out_dir) / "libtofu" / "_core.pyi"


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print(generate(sys.argv[1]))

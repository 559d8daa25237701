"""The examples in the docstrings run: every module of the sandswim package,
the compiled ones included, is collected and its doctests must pass (an
example that cannot run in a test is shown as a ``::`` block, not ``>>>``)."""

import doctest
import importlib
import pkgutil

import pytest

sandswim = pytest.importorskip("sandswim")

# every module, those of the subpackages (scene, sweep, crosscheck) included;
# __main__ modules run their command line on import and are left out
MODULES = sorted(["sandswim"] + [m.name for m in
                                 pkgutil.walk_packages(sandswim.__path__, "sandswim.")
                                 if not m.name.endswith("__main__")])


def test_every_module_is_collected():
    # the package's modules, pure-Python and compiled (a missing one would
    # silently drop its examples)
    assert {"sandswim.beds", "sandswim.datafile", "sandswim.edmd", "sandswim.presets",
            "sandswim.strokes", "sandswim._lammps", "sandswim._model",
            "sandswim._edmd"} <= set(MODULES)


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS, verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed"

"""robodyn/__init__.py re-exports its public names explicitly, and only those."""

from __future__ import annotations

import types

import robodyn


def test_all_matches_public_names():
    public = {
        name
        for name, value in vars(robodyn).items()
        if not name.startswith("_")
        and not (isinstance(value, types.ModuleType) and name not in robodyn.__all__)
    }
    public.add("__version__")
    public |= set(robodyn._LAZY)  # loaded on first use
    assert set(robodyn.__all__) == public


def test_every_exported_name_exists_and_has_a_docstring():
    for name in robodyn.__all__:
        value = getattr(robodyn, name)
        if callable(value) or isinstance(value, types.ModuleType):
            assert value.__doc__, f"robodyn.{name} has no docstring"


def test_lazy_names_load_on_use():
    import robodyn.symbolic

    assert robodyn.symbolic is robodyn.__getattr__("symbolic")
    assert robodyn.compile_dynamics is robodyn.symbolic.compile_dynamics
    assert "compile" not in robodyn.__all__  # would shadow the builtin on import *
    try:
        robodyn.no_such_name  # noqa: B018
    except AttributeError as e:
        assert "no_such_name" in str(e)
    else:
        raise AssertionError("an unknown attribute must raise AttributeError")

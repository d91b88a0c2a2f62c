"""The public surface of robodyn, walked from the ``__all__`` lists.

Shared by docs/conf.py (which writes one API page per public module and fails the
build on a public name without a docstring) and tests/test_docs_config.py (which checks
the same without building). Nothing here imports Sphinx.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import types

# Modules documented even though no ``__all__`` above them lists them as a module:
# robodyn.dynamics and robodyn.kinematics are reachable as attributes (``_INTERNAL``)
# and group most of the top-level functions; the readers have their own options.
EXTRA_ROOTS = (
    "robodyn.dynamics",
    "robodyn.kinematics",
    "robodyn.statics",
    "robodyn.io.dh",
    "robodyn.io.urdf",
    "robodyn.io.mjcf",
)


def public_modules(root: str = "robodyn") -> list[str]:
    """Every public module's dotted name: ``root``, the modules its ``__all__`` lists
    (recursively, under their own ``__name__``) and :data:`EXTRA_ROOTS`; sorted, with
    ``root`` first."""
    seen: set[str] = set()
    todo = [root, *EXTRA_ROOTS]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        module = importlib.import_module(name)
        for member in getattr(module, "__all__", ()):
            value = getattr(module, member)
            if isinstance(value, types.ModuleType):
                todo.append(value.__name__)
    return [root, *sorted(seen - {root})]


def members(module_name: str) -> list[tuple[str, object]]:
    """(name, object) for each name of ``module_name.__all__``, in that order."""
    module = importlib.import_module(module_name)
    return [(name, getattr(module, name)) for name in getattr(module, "__all__", ())]


def _generated_doc(obj: object) -> bool:
    """True where ``__doc__`` is the one dataclasses or NamedTuple write (``Name(a, b)``),
    which says nothing a reader did not see in the signature."""
    doc = obj.__doc__ or ""
    name = getattr(obj, "__name__", "")
    auto = dataclasses.is_dataclass(obj) or (isinstance(obj, type) and hasattr(obj, "_fields"))
    return auto and doc.startswith(f"{name}(")


def needs_docstring(obj: object) -> bool:
    """Whether ``obj`` is a kind of object that carries its own docstring: a module, a
    class or a callable; constants (``REVOLUTE``, ``__version__``) do not."""
    return inspect.ismodule(obj) or inspect.isclass(obj) or callable(obj)


def undocumented(root: str = "robodyn") -> list[str]:
    """``module.name`` of every public module or name that has no docstring of its own
    (an empty one, none, or only the one dataclasses generate); [] when all have one."""
    missing = []
    for module_name in public_modules(root):
        module = importlib.import_module(module_name)
        if not (module.__doc__ or "").strip():
            missing.append(module_name)
        for name, obj in members(module_name):
            if not needs_docstring(obj):
                continue
            doc = obj.__doc__ if inspect.isclass(obj) else inspect.getdoc(obj)
            if not (doc or "").strip() or _generated_doc(obj):
                missing.append(f"{module_name}.{name}")
    return missing

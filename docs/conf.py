"""Sphinx configuration of the robodyn documentation site.

Build (from the repository root): ``pip install -e ".[docs]" && make -C docs html``,
which runs ``sphinx-build -W --keep-going -n -b html docs docs/_build/html``. The build
is offline (no intersphinx inventory is fetched) and fails, warnings being errors, on:

- a broken cross-reference to a robodyn name (``-n``; third-party names are ignored by
  ``nitpick_ignore_regex``, robodyn's never: see :func:`_resolve_robodyn`),
- a tutorial or how-to script that raises (sphinx-gallery, ``abort_on_example_error``),
- a public name without a docstring (:func:`_check_docstrings`, on ``builder-inited``).

Toolchain: Sphinx, the PyData theme, sphinx-gallery for the tutorials (examples/ at the
repository root, rendered into docs/tutorials/ and docs/howto/, both generated),
myst-parser for the Markdown pages (docs/*.md), autodoc + autosummary for the API
reference (one page per public module, written below from the ``__all__`` lists into
docs/api/modules/, generated), and ``sphinx.ext.napoleon`` for the docstrings.

Why napoleon and not numpydoc: robodyn's docstrings are written in Google style
(``Args:``, ``Returns:``, ``Raises:``, ``Attributes:``, ``Examples:``) throughout;
numpydoc parses only the NumPy style (underlined ``Parameters`` headings), so it would
mean rewriting nearly every docstring in src/. Napoleon reads the Google sections and
renders them as the same Parameters / Returns / Raises / Examples fields that numpydoc
produces, so the reference reads the same with no change to the sources.
"""

from __future__ import annotations

import builtins
import importlib
import inspect
import pathlib
import re
import sys
import types

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "_ext"))
sys.path.insert(0, str(ROOT / "src"))  # the sources, even without an editable install

import google_sections  # noqa: E402  (docs/_ext)
import public_names  # noqa: E402  (docs/_ext, shared with tests/test_docs_config.py)

import robodyn  # noqa: E402

project = "robodyn"
author = "robodyn developers"
copyright = "robodyn developers"
release = robodyn.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store", "**/GALLERY_HEADER.rst"]
templates_path = ["_templates"]
html_theme = "pydata_sphinx_theme"
html_title = f"robodyn {release}"
html_theme_options = {
    "navigation_with_keys": False,
    # Tutorials, How-to, API reference in the header; the topic pages under "More"
    "header_links_before_dropdown": 3,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False
# MathJax comes from its CDN when a reader opens a page; the build itself is offline.

# The Markdown pages use $...$ math, ```{directive} blocks and heading anchors.
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3

# Google-style docstrings (see the header). The types in Args are prose ("(n,) array"),
# so they are not turned into cross-references.
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False
# Attributes as fields of the class, not as objects of their own: a NamedTuple's or a
# dataclass's fields would otherwise be described twice (napoleon and autodoc).
napoleon_use_ivar = True
napoleon_preprocess_types = False

autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True}  # a key present is an option set, even False
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_class_signature = "mixed"

# -- API pages: one per public module, written from the __all__ lists ----------------

API_DIR = HERE / "api" / "modules"


def _module_page(module_name: str, modules: list[str], seen: dict[int, str]) -> str:
    """The reST of ``module_name``'s page: its docstring, a summary table of its
    functions and classes, and links to its modules. A name whose object an earlier page
    documents (``robodyn.kinematics.jacobian`` is ``robodyn.jacobian``) links there
    instead of being documented twice; ``seen`` maps id(object) -> that dotted name."""
    rows, again, links, data = [], [], [], []
    for name, obj in public_names.members(module_name):
        if isinstance(obj, types.ModuleType):
            if obj.__name__ in modules:
                links.append(f"- :mod:`{name} <{obj.__name__}>`")
        elif not (inspect.isclass(obj) or callable(obj)):
            data.append(name)
        elif id(obj) in seen:
            again.append(f"   ~{seen[id(obj)]}")
        else:
            seen[id(obj)] = f"{module_name}.{name}"
            rows.append(f"   {name}")
    out = [module_name, "=" * len(module_name), ""]
    out += [f".. automodule:: {module_name}", "   :no-members:", ""]
    out += [f".. currentmodule:: {module_name}", ""]
    if rows:
        out += [".. autosummary::", "   :toctree: ../generated", "", *rows, ""]
    if again:
        out += ["Also here, documented with the top-level names:", ""]
        out += [".. autosummary::", "", *again, ""]
    if data:
        out += ["Constants", "---------", ""]
        out += [f".. autodata:: {name}\n   :no-value:\n" for name in data]
    if links:
        out += ["Modules", "-------", "", *links, ""]
    return "\n".join(out)


def _write_api_pages() -> None:
    """Write docs/api/modules/<module>.rst for every public module (only files whose
    text changed, so an unchanged page is not rebuilt) and remove stale ones."""
    API_DIR.mkdir(parents=True, exist_ok=True)
    modules, seen = public_names.public_modules(), {}
    wanted = {}
    for module_name in modules:
        wanted[API_DIR / f"{module_name}.rst"] = _module_page(module_name, modules, seen)
    for path in API_DIR.glob("*.rst"):
        if path not in wanted:
            path.unlink()
    for path, text in wanted.items():
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


_write_api_pages()

# -- Tutorials and how-to pages (sphinx-gallery) -------------------------------------

GALLERIES = ["lecture_001", "lecture_002", "lecture_003", "lecture_004"]
sphinx_gallery_conf = {
    "examples_dirs": [f"../examples/{name}" for name in GALLERIES] + ["../examples/howto"],
    "gallery_dirs": [f"tutorials/{name}" for name in GALLERIES] + ["howto"],
    "filename_pattern": r"\.py$",  # run every script, not only plot_*.py
    "ignore_pattern": r"__init__\.py$",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "image_scrapers": ("matplotlib",),
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "plot_gallery": "True",
    "show_memory": False,
    "show_signature": False,
}

# -- Cross-references ----------------------------------------------------------------

nitpicky = True
# Third-party and standard-library names only (no intersphinx: the build is offline).
# robodyn's own names are never ignored: they must resolve (see _resolve_robodyn).
_THIRD_PARTY = r"(numpy|np|scipy|sympy|sp|matplotlib|plt|numba|pandas|pd|pyarrow|dask"
_THIRD_PARTY += r"|distributed|control|mujoco|tqdm|typing|typing_extensions|collections"
_THIRD_PARTY += r"|collections\.abc|os|pathlib|io|enum|dataclasses|concurrent|types|abc)"
nitpick_ignore_regex = [
    (r"py:.*", _THIRD_PARTY + r"(\..*)?"),
    (r"py:.*", r"(NDArray|ArrayLike|DTypeLike|ndarray|Axes|Figure|Expr|Matrix|Symbol)"),
    (r"py:.*", r"(Callable|Iterable|Iterator|Sequence|Mapping|MutableMapping|Any)"),
    (r"py:.*", r"(Literal|Optional|Union|Self|TypeAlias|Path|PathLike|Generator)"),
    (r"py:.*", r"(Client|DataFrame|Table|StateSpace|TransferFunction|Future)"),
    (r"py:.*", "(" + "|".join(n for n in dir(builtins) if not n.startswith("_")) + ")"),
]


def _lookup(target: str, module: str | None) -> object | None:
    """The object a dotted ``target`` names, absolute or relative to ``module``
    (``PD`` in robodyn.simulation.control), or None when none exists."""
    candidates = [target]
    if module:
        parts = module.split(".")
        candidates += [".".join([*parts[:i], target]) for i in range(len(parts), 0, -1)]
    for name in candidates:
        if not name.startswith("robodyn"):
            continue
        pieces = name.split(".")
        for cut in range(len(pieces), 0, -1):
            try:
                obj = importlib.import_module(".".join(pieces[:cut]))
            except ImportError:
                continue
            try:
                for attr in pieces[cut:]:
                    obj = getattr(obj, attr)
            except AttributeError:
                break
            return obj
    return None


def _documented(app) -> dict[int, str]:
    """id(object) -> the dotted name it is documented under (the top-level name first,
    then the shortest), from the Python domain's objects."""
    cache = getattr(app.env, "_robodyn_documented", None)
    if cache is not None:
        return cache
    names = sorted(app.env.get_domain("py").objects, key=lambda n: (n.count("."), n))
    cache = {}
    for name in names:
        obj = _lookup(name, None)
        if obj is not None and not isinstance(obj, (int, float, str)):
            cache.setdefault(id(obj), name)
    app.env._robodyn_documented = cache
    return cache


def _unique_short_name(app, target: str) -> object | None:
    """The one object documented under a name ending in ``.target`` (``SweepTable`` ->
    ``robodyn.sizing.SweepTable``), or None when none or several different ones are."""
    found = {
        id(_lookup(name, None)): _lookup(name, None)
        for name in app.env.get_domain("py").objects
        if name.endswith(f".{target}") and name.startswith("robodyn")
    }
    return next(iter(found.values())) if len(found) == 1 else None


def _field_owner(target: str, context: str | None, klass: str | None) -> type | None:
    """The class that names ``target`` as one of its fields or instance attributes
    without a docstring of its own (``LookupTable.memory_bytes``; ``first`` written
    inside ``ElasticModes``): its Attributes section describes it, so the link goes to
    the class. None when no such class is found."""
    owner_name, _, field = target.rpartition(".")
    if owner_name:
        owners = [_lookup(owner_name, context)]
    else:  # the classes around the docstring: its own path, then the py:class context
        parts = (context or "").split(".")
        owners = [_lookup(".".join(parts[:i]), None) for i in range(len(parts), 1, -1)]
        owners += [_lookup(klass, context)] if klass else []
    for owner in owners:
        if not isinstance(owner, type):
            continue
        doc = owner.__doc__ or ""
        if field in getattr(owner, "__annotations__", {}) or re.search(rf"\b{field}\b", doc):
            return owner
    return None


def _resolve_robodyn(app, env, node, contnode):
    """``missing-reference``: a robodyn name that exists resolves to the page where that
    same object is documented (``robodyn.model.Model`` -> ``robodyn.Model``); an
    existing internal object (``robodyn._progress.reporter``) renders as code without a
    link. A name that names nothing is left missing, so ``-n -W`` fails the build."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "").lstrip("~.")
    module = node.get("py:module")
    if not (target.startswith("robodyn") or (module or "").startswith("robodyn")):
        return None
    source = re.search(r"docstring of (robodyn[\w.]*)", node.source or "")
    obj = _lookup(target, source.group(1) if source else None) or _lookup(target, module)
    if obj is None:
        obj = _unique_short_name(app, target)
    if obj is None:
        obj = _field_owner(target, source.group(1) if source else module, node.get("py:class"))
    if obj is None:
        return None
    name = _documented(app).get(id(obj))
    if name is not None:
        found = env.get_domain("py").resolve_any_xref(
            env, node["refdoc"], app.builder, name, node, contnode
        )
        if found:
            return found[0][1]
    return contnode


def _skip_fields(app, what, name, obj, skip, options):
    """``autodoc-skip-member``: a class's plain data fields are skipped (its docstring's
    Attributes section describes them, rendered as the class's Variables); methods and
    properties are kept. None elsewhere: autodoc decides."""
    if what != "class" or skip:
        return None
    if inspect.isroutine(obj) or isinstance(obj, (property, classmethod, staticmethod)):
        return None
    return True


def _check_docstrings(app) -> None:
    """``builder-inited``: warn (an error under -W) for each public module or name of an
    ``__all__`` without a docstring of its own."""
    from sphinx.util import logging

    logger = logging.getLogger("robodyn.docs")
    for name in public_names.undocumented():
        logger.warning("public name without a docstring: %s", name)


def setup(app):
    """Connect the docstring check and the robodyn reference resolver."""
    app.connect("builder-inited", _check_docstrings)
    # before napoleon (priority 500): it must see the normalised sections
    app.connect("autodoc-process-docstring", google_sections.process_docstring, priority=400)
    app.connect("autodoc-process-docstring", google_sections.restore_attribute_text, priority=600)
    app.connect("missing-reference", _resolve_robodyn)
    app.connect("autodoc-skip-member", _skip_fields)
    return {"parallel_read_safe": True}

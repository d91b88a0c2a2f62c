"""Normalise robodyn's Google-style sections before napoleon parses them.

robodyn's docstrings write shapes where napoleon expects a type (``q (n,): joint
positions (rad)``) and wrap an entry's text at the entry's own indentation::

    Raises:
        ValueError: a bad argument, or a controller whose
        ``torque`` returned something else.

Napoleon would read ``n,`` as a type to cross-reference and each wrapped line as a new
exception. :func:`normalise` re-indents the wrapped lines under their entry and moves a
shape into the text (``q: (n,) joint positions (rad)``), so the page reads as the source
does. The sources are not edited; nothing else changes.
"""

from __future__ import annotations

import re

SECTIONS = ("Args", "Arguments", "Parameters", "Attributes", "Raises", "Keyword Args")
_HEADER = re.compile(r"^(\s*)(" + "|".join(SECTIONS) + r")(\s*\(([^()]*)\))?:\s*$")
_ANY_HEADER = re.compile(r"^\s*[A-Z][A-Za-z ]*:\s*$")
_RAISES_ENTRY = re.compile(r"^[A-Za-z_][\w.]*(\s*,\s*[A-Za-z_][\w.]*)*\s*:(\s|$)")
_NAMES = r"\*{0,2}[A-Za-z_]\w*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*"
_ARG_ENTRY = re.compile(
    r"^(" + _NAMES + r")(\s*\(([^()]*(\([^()]*\))?[^()]*)\))?([\w ,]{0,24}?)\s*:(\s|$)"
)
# |x| written for a magnitude is a reST substitution reference: escape the bars.
_BARS = re.compile(r"(?<![\\|`])\|(?=[^\s|`])([^|`\n]*?[^\s|`\\])\|(?![|`])")
_TYPE_TOKEN = re.compile(r"^[A-Za-z_][\w.]+(\[.*\])?$|^optional$")


def _is_type(text: str) -> bool:
    """Whether an entry's parenthesis holds a type (``float``, ``Model, optional``)
    rather than a shape or prose (``n,``, ``2, 2``, ``N, n``, ``s, 3``)."""
    tokens = [t.strip() for t in re.split(r",|\bor\b|\|", text)]
    return all(t and _TYPE_TOKEN.match(t) for t in tokens)


def _entry(line: str, raises: bool) -> str | None:
    """``line`` (stripped of its indentation) rewritten if it starts an entry, else None."""
    if raises:
        return line if _RAISES_ENTRY.match(line) else None
    m = _ARG_ENTRY.match(line)
    if m is None:
        return None
    name, paren, inside, words = m.group(1), m.group(2), m.group(3), m.group(5).strip()
    rest = line[m.end() :].strip()
    # "a, b: ..." -> "a,b: ...": Sphinx reads ":param a, b:" as type "a," and name "b"
    name = re.sub(r"\s*,\s*", ",", name)
    line = name + line[len(m.group(1)) :]
    if paren is None and not words:
        return line
    if paren is not None and not words and _is_type(inside):
        return line
    shape = f"({inside}) " if paren is not None else ""
    return f"{name}: {shape}{words + ' — ' if words else ''}{rest}".rstrip()


def _sentence(text: str) -> str:
    """``text`` as a sentence: capital first letter, final full stop."""
    text = text.strip()
    return text[:1].upper() + text[1:] + ("" if text.endswith(".") else ".")


def normalise(lines: list[str]) -> list[str]:
    """The docstring ``lines`` with every Args/Attributes/Raises section normalised."""
    out, i = [], 0
    while i < len(lines):
        head = _HEADER.match(lines[i])
        if head is not None and head.group(3):
            # "Attributes (leading axes ...):" -> the remark, then a plain header
            out += [f"{head.group(1)}{_sentence(head.group(4))}", ""]
            out.append(f"{head.group(1)}{head.group(2)}:")
        else:
            out.append(lines[i])
        i += 1
        if head is None:
            continue
        raises, base = head.group(2) == "Raises", None
        while i < len(lines):
            line = lines[i]
            indent = len(line) - len(line.lstrip())
            if line.strip() and (indent <= len(head.group(1)) or _ANY_HEADER.match(line)):
                break
            if line.strip():
                base = indent if base is None else base
                entry = _entry(line.strip(), raises) if indent == base else None
                if indent == base and entry is None:
                    line = " " * (base + 4) + line.strip()
                elif entry is not None:
                    line = " " * base + entry
            out.append(line)
            i += 1
    return out


def escape_bars(line: str) -> str:
    """``line`` with each ``|x|`` outside inline literals written ``\\|x\\|``."""
    parts = line.split("``")
    parts[::2] = [_BARS.sub(r"\\|\1\\|", p) for p in parts[::2]]
    return "``".join(parts)


def process_docstring(app, what, name, obj, options, lines):
    """``autodoc-process-docstring`` (before napoleon): normalise ``lines`` in place; a
    constant's type's docstring (``dict``'s for ``PLANES``) is dropped."""
    if what == "data" and lines and type(obj).__doc__:
        own = " ".join(" ".join(lines).split())
        if own == " ".join(type(obj).__doc__.split()):
            lines[:] = []
    lines[:] = [escape_bars(line) for line in normalise(lines)]


def restore_attribute_text(app, what, name, obj, options, lines):
    """``autodoc-process-docstring`` (after napoleon): napoleon reads "text: more"
    opening an attribute's or property's docstring as "type: more"; where that "type"
    is prose (``J_m = N² I_m (n,) (kg·m², kg)``), put it back in front of the text."""
    if what not in ("attribute", "property", "data"):
        return
    typed = [i for i, line in enumerate(lines) if line.startswith(":type: ")]
    if len(typed) != 1 or _is_type(lines[typed[0]][len(":type: ") :]):
        return
    prose = lines.pop(typed[0])[len(":type: ") :]
    first = next((i for i, line in enumerate(lines) if line.strip()), None)
    if first is None:
        lines.append(prose)
    else:
        lines[first] = f"{prose}: {lines[first]}"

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
_HEADER = re.compile(r"^(\s*)(" + "|".join(SECTIONS) + r"):\s*$")
_ANY_HEADER = re.compile(r"^\s*[A-Z][A-Za-z ]*:\s*$")
_RAISES_ENTRY = re.compile(r"^[A-Za-z_][\w.]*(\s*,\s*[A-Za-z_][\w.]*)*\s*:(\s|$)")
_ARG_ENTRY = re.compile(r"^(\*{0,2}[A-Za-z_]\w*)(\s*\(([^()]*(\([^()]*\))?[^()]*)\))?\s*:(\s|$)")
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
    name, paren, inside = m.group(1), m.group(2), m.group(3)
    rest = line[m.end() :].strip()
    if paren is None or _is_type(inside):
        return line
    return f"{name}: ({inside}) {rest}".rstrip()


def normalise(lines: list[str]) -> list[str]:
    """The docstring ``lines`` with every Args/Attributes/Raises section normalised."""
    out, i = [], 0
    while i < len(lines):
        out.append(lines[i])
        head = _HEADER.match(lines[i])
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


def process_docstring(app, what, name, obj, options, lines):
    """``autodoc-process-docstring`` (before napoleon): normalise ``lines`` in place."""
    lines[:] = normalise(lines)

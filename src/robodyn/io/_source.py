"""Reading an XML robot description safely: the bytes of a file or text, and expat.

Shared by the readers of :mod:`robodyn.io`. Every failure is a :class:`ModelError` whose
message starts with the file (``"<string>"`` for XML text): a path that is empty, blank,
holds a NUL byte, names a directory, a missing, unreadable or non-regular file, or a
file or text over :data:`MAX_BYTES`; text that is not Unicode; an encoding that cannot
be read; malformed XML; and any DTD or entity declaration (refused as unsafe, so
entity-expansion bombs and external entities never expand).
"""

from __future__ import annotations

import os
import stat
from xml.etree.ElementTree import Element, TreeBuilder
from xml.parsers import expat

from ..errors import ModelError

__all__ = ["MAX_BYTES", "Document", "parse_xml", "read_source"]

MAX_BYTES = 16 * 2**20  # the largest description a reader accepts, bytes (a file or text)


class Document:
    """The parsed XML tree, the line of each element and the label used in messages."""

    def __init__(self, root: Element, lines: dict, label: str):
        self.root = root
        self.lines = lines
        self.label = label

    def where(self, what: str, elem: Element) -> str:
        """``"<label>: <what> (line N)"``: the prefix of every message about ``elem``."""
        return f"{self.label}: {what} (line {self.lines.get(elem, '?')})"


def parse_xml(data, label: str) -> Document:
    """Parse XML bytes or text with expat, refusing DTDs and entities; keep line numbers."""
    builder = TreeBuilder()
    lines: dict = {}
    parser = expat.ParserCreate()

    def start(tag, attrs):
        lines[builder.start(tag, attrs)] = parser.CurrentLineNumber

    def end(tag):
        builder.end(tag)

    def forbidden(*_args):
        raise ModelError(
            f"{label}: line {parser.CurrentLineNumber}: DTDs and entities (<!DOCTYPE ...>, "
            "<!ENTITY ...>) are not allowed in a URDF; the document is refused as unsafe"
        )

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = forbidden
    parser.EntityDeclHandler = forbidden
    parser.UnparsedEntityDeclHandler = forbidden
    parser.ExternalEntityRefHandler = forbidden
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    try:
        parser.Parse(data, True)
    except ModelError:
        raise
    except expat.ExpatError as e:
        raise ModelError(
            f"{label}: line {e.lineno}, column {e.offset + 1}: malformed XML "
            f"({expat.ErrorString(e.code)})"
        ) from None
    except (LookupError, ValueError) as e:  # an unknown or a multi-byte declared encoding
        raise ModelError(
            f"{label}: the encoding in the XML declaration cannot be read ({e}); "
            "write the URDF in UTF-8"
        ) from None
    return Document(builder.close(), lines, label)


def _path_label(text: str) -> str:
    """``text`` as it appears in messages: itself, or its ``repr`` when it holds characters
    that cannot be printed (a NUL byte, a lone surrogate, a newline, blanks only)."""
    return text if text.isprintable() and text.strip() == text and text else repr(text)


def _too_big(label: str, size: int) -> ModelError:
    return ModelError(
        f"{label}: {size} bytes is larger than the {MAX_BYTES // 2**20} MiB a URDF may have"
    )


def _read_file(source) -> tuple[str, bytes]:
    """(label, bytes) of the file at path ``source``; every failure a :class:`ModelError`."""
    text = os.fsdecode(os.fspath(source))
    label = _path_label(text)
    if not text.strip():
        raise ModelError(f"{label}: not a file path (empty or blank); give a URDF file or its XML")
    if "\0" in text:
        raise ModelError(f"{label}: a file path cannot contain a NUL byte")
    try:
        info = os.stat(text)
        if stat.S_ISDIR(info.st_mode):
            raise ModelError(f"{label}: is a directory, not a URDF file")
        if not stat.S_ISREG(info.st_mode):
            raise ModelError(f"{label}: is not a regular file")
        if info.st_size > MAX_BYTES:
            raise _too_big(label, info.st_size)
        with open(text, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as e:
        raise ModelError(f"{label}: cannot read the file ({e.strerror or e})") from None
    except UnicodeError:
        raise ModelError(f"{label}: the path cannot be encoded for the file system") from None
    if len(data) > MAX_BYTES:
        raise _too_big(label, len(data))
    return label, data


def read_source(source) -> tuple[str, bytes | str]:
    """(label for messages, XML bytes or text) of a ``load_urdf`` source."""
    if isinstance(source, (bytes, bytearray)):
        label, data = "<string>", bytes(source).lstrip()
    elif isinstance(source, str) and source.lstrip().lstrip("\ufeff").startswith("<"):
        label, data = "<string>", source.lstrip().lstrip("\ufeff")
        try:
            data.encode("utf-8")
        except UnicodeEncodeError as e:
            raise ModelError(
                f"<string>: character {e.start} ({data[e.start]!r}) is not valid Unicode "
                "(a lone surrogate)"
            ) from None
    elif isinstance(source, (str, os.PathLike)):
        return _read_file(source)
    else:
        raise ValueError(
            f"source must be a path or URDF XML (str, bytes or path-like), "
            f"got {type(source).__name__}"
        )
    if len(data) > MAX_BYTES:
        raise _too_big(label, len(data))
    return label, data

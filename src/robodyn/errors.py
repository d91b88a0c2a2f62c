"""The exceptions robodyn raises: the one place that defines them.

The contract every public function keeps (docs/errors.md gives examples):

``ModelError`` (a subclass of :class:`ValueError`)
    A robot description is invalid: a URDF, a DH table, a ``ModelBuilder`` call or a
    ``Model`` field. The message names the file (when there is one) and the element,
    row or joint at fault, e.g. ``"arm.urdf: link 'l2': mass -1 must be >= 0"``.
    Being a ``ValueError``, ``except ValueError`` also catches it.

``ValueError``
    A bad argument (wrong shape, non-finite or non-real values, an unknown frame or
    option) or an impossible request on a valid model (e.g. the direct model of a
    model whose moving subtree is massless). The message names the argument, what it
    got and what was expected.

Warnings (:class:`robodyn.inertia.InertiaWarning`, a ``UserWarning``) report what a
loader repaired; they never replace an error.

Anything else escaping a public function (``TypeError``, ``ZeroDivisionError``,
``IndexError``, ``LinAlgError``, Numba's ``SystemError`` ...) is a bug, and so is a
NaN or inf returned for finite accepted input. The fuzz harness in ``tests/fuzz``
checks this contract.

The command line turns every error (these two, an unreadable file, and any other
exception) into one line on stderr and exit status 2, prints each warning as one line,
and shows the traceback only with ``robodyn --debug``; Ctrl-C gives one line and exit
status 130.
"""

from __future__ import annotations

__all__ = ["ModelError"]


class ModelError(ValueError):
    """A robot description is invalid; the message names the element at fault."""

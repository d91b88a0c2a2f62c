"""Replay the fuzz corpus: no public function lets an undocumented exception escape.

Every file of ``tests/fuzz/corpus/<target>/`` goes through the same target function
the atheris harness runs (``targets.py``; URDFs by bytes, ``str`` and path). Allowed
outcomes: finite results, or ``ModelError`` / ``ValueError`` with a message
(docs/errors.md). Every replay is strict: an input that breaks the contract fails.

File names: ``hand-*`` written by hand for one defect class each, ``found-*`` inputs
with which the fuzzer broke the contract, ``cov-*`` inputs that reached new coverage
in a 60 s run (``tests/fuzz/run.py``), kept few and small.
"""

from __future__ import annotations

import pathlib

import pytest
import targets

CORPUS = pathlib.Path(__file__).resolve().parent / "corpus"


def _cases():
    for target in sorted(targets.TARGETS):
        for path in sorted((CORPUS / target).iterdir()):
            yield pytest.param(target, path, id=f"{target}/{path.name}")


def test_corpus_is_small():
    """The corpus stays reviewable: a few dozen files, each under 10 kB."""
    files = [p for t in targets.TARGETS for p in (CORPUS / t).iterdir()]
    assert 10 <= len(files) <= 120
    assert max(p.stat().st_size for p in files) < 10_000


@pytest.mark.parametrize(("target", "path"), list(_cases()))
def test_replay(target, path):
    """The input gives finite results or a documented error (a Finding fails)."""
    targets.TARGETS[target](path.read_bytes(), modes={"bytes", "str", "path"})


def test_finding_is_raised_for_an_undocumented_error():
    """The harness itself can fail: a TypeError is a Finding, a ValueError is not."""

    def bad():
        raise TypeError("boom")

    def documented():
        raise ValueError("q: got 2 values, expected 3")

    with pytest.raises(targets.Finding, match="TypeError"):
        targets.call("bad", bad)
    assert targets.call("documented", documented) is None
    with pytest.raises(targets.Finding, match="non-finite"):
        targets.call("nan", lambda: [1.0, float("nan")])
    with pytest.raises(targets.Finding, match="ValueError"):
        targets.call("empty message", lambda: (_ for _ in ()).throw(ValueError("")))

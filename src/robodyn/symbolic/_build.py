"""Building generated code: the C compiler, the cache directory of generated Numba modules,
and the runners :meth:`robodyn.symbolic.codegen.GeneratedCode.compile` wraps."""

from __future__ import annotations

import ctypes
import hashlib
import importlib.util
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

from .. import _validate

__all__ = ["c_runner", "cache_dir", "find_c_compiler", "load_module", "numba_runner"]


def find_c_compiler() -> str | None:
    """The C compiler :meth:`GeneratedCode.compile` uses (``$CC``, cc, gcc, clang), or None."""
    for cand in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cand:
            path = shutil.which(cand)
            if path:
                return path
    return None


def numba_runner(module, function):
    """``run(*arrays)``: the module's serial or prange batch loop, by batch size."""
    serial = getattr(module, f"{function}_serial")
    parallel = getattr(module, f"{function}_parallel")

    def run(*arrays):
        if arrays[0].shape[0] < _validate.PARALLEL_THRESHOLD:
            serial(*arrays)
        else:
            parallel(*arrays)

    return run


def c_runner(source: str, function: str, nargs: int):
    """``run(*arrays)`` calling ``{function}_batch`` of ``source`` compiled by the system
    compiler into a shared library (``nargs`` input arrays, then the output)."""
    cc = find_c_compiler()
    if cc is None:
        raise RuntimeError("no C compiler found (set $CC, or install cc/gcc/clang)")
    with tempfile.TemporaryDirectory(prefix="robodyn-c-") as tmp:
        src = pathlib.Path(tmp, "model.c")
        lib = pathlib.Path(tmp, "model.so")
        src.write_text(source)
        cmd = [cc, "-O2", "-shared", "-fPIC", "-o", str(lib), str(src), "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stderr}")
        handle = ctypes.CDLL(str(lib))  # the mapping outlives the deleted file
    fn = getattr(handle, f"{function}_batch")
    fn.argtypes = [ctypes.c_long] + [ctypes.c_void_p] * (nargs + 1)
    fn.restype = None

    def run(*arrays):
        fn(arrays[0].shape[0], *(a.ctypes.data for a in arrays))

    run.library = handle
    return run


_MODULES: dict[str, object] = {}


def cache_dir() -> pathlib.Path:
    """Where generated Numba modules live (see the module docstring); created 0700."""
    base = os.environ.get("ROBODYN_CACHE_DIR")
    if base:
        path = pathlib.Path(base)
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        path = (pathlib.Path(xdg) if xdg else pathlib.Path.home() / ".cache") / "robodyn"
    path = path / "generated"
    try:
        path.mkdir(parents=True, exist_ok=True, mode=0o700)
        probe = path / f".probe-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
    except OSError:
        path = pathlib.Path(tempfile.mkdtemp(prefix="robodyn-generated-"))
    return path


def load_module(source: str, label: str = "model"):
    """Import generated source as a module from a file named by its hash (cached)."""
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    mod = _MODULES.get(digest)
    if mod is not None:
        return mod
    safe = "".join(ch if ch.isalnum() else "_" for ch in label)[:40]
    name = f"robodyn_generated_{safe}_{digest}"
    path = cache_dir() / f"{name}.py"
    if not path.is_file() or path.read_text() != source:
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(source)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    _MODULES[digest] = mod
    return mod

"""Machine code for CasADi Functions: compiled once per user, kept on disk, loaded after.

CasADi generates C for a set of Functions (:class:`casadi.CodeGenerator`);
:func:`compiled_library` compiles it with the system C compiler into a shared
library named by a hash of the code (and of the compiler, its flags, CasADi's
version and the platform), kept in the ``jit`` folder of
:func:`rvcomp.caching.cache_folder`. A later process that generates the same
code finds the library there and only loads it (:class:`casadi.Importer`),
so only the very first run of a model structure pays the compilation.

- Several processes compiling the same code at once each write their own
  temporary file and rename it into place: a reader sees either no library
  or a whole one.
- A library that cannot be loaded (truncated, corrupt) is compiled again.
- With the disk caches off (``RVCOMP_CACHE_DIR`` set empty), or a cache
  folder that cannot be written, libraries go to a temporary folder of the
  process, removed at exit.
- Where no compiler is found or compiling fails, :func:`compiled_library`
  returns None after one :class:`RuntimeWarning` per process, and the
  callers evaluate the CasADi virtual machine instead. ``RVCOMP_JIT=0``
  turns compilation off; ``CC`` names the compiler (default ``cc``).
"""

from __future__ import annotations

import atexit
import hashlib
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import tempfile
import threading
import warnings

import casadi as ca

from ..caching import cache_folder

__all__ = ["COMPILE_FLAGS", "c_compiler", "jit_enabled", "generate_source",
           "compiled_library", "load_functions", "warn_once"]

#: Flags of every compilation: optimised, position-independent, shared. No -march=native,
#: so that a cache folder shared between machines never holds code another CPU cannot run,
#: and no fast-math, so compiled and interpreted results agree to round-off.
COMPILE_FLAGS = ("-O3", "-fPIC", "-shared")

_LOCK = threading.RLock()
_WARNED = set()
_LOADED = {}
_PROCESS_FOLDER = []


def warn_once(key: str, message: str) -> None:
    """Issue ``message`` as a RuntimeWarning the first time ``key`` is seen in this process.

    Parameters
    ----------
    key : str
        What the warning is about (one warning per key).
    message : str
        The warning.
    """
    with _LOCK:
        if key in _WARNED:
            return
        _WARNED.add(key)
    warnings.warn(message, RuntimeWarning, stacklevel=3)


def jit_enabled() -> bool:
    """False when ``RVCOMP_JIT`` is set to ``0``, ``false``, ``no`` or ``off``."""
    return os.environ.get("RVCOMP_JIT", "1").strip().lower() not in ("0", "false", "no", "off")


def c_compiler() -> str | None:
    """The C compiler: ``$CC`` if set, else ``cc``, ``gcc`` or ``clang`` on the PATH, else None."""
    configured = os.environ.get("CC")
    candidates = [configured] if configured else ["cc", "gcc", "clang"]
    for name in candidates:
        found = shutil.which(name)
        if found:
            return found
    return None


def generate_source(functions, name: str = "rvcomp_jit") -> str:
    """C source of CasADi Functions, one exported symbol set per Function.

    Parameters
    ----------
    functions : sequence of casadi.Function
        Functions with distinct names.
    name : str
        File stem, which also prefixes the internal symbols.

    Returns
    -------
    str
        The code (deterministic for the same Functions).
    """
    generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    for function in functions:
        generator.add(function)
    return generator.dump()


def _key(source: str, compiler: str) -> str:
    digest = hashlib.sha256()
    for part in (source, compiler, " ".join(COMPILE_FLAGS), ca.__version__, sys.platform,
                 platform.machine()):
        digest.update(part.encode())
        digest.update(b"\0")
    return digest.hexdigest()[:24]


def _library_folder(shared: bool = True) -> pathlib.Path:
    folder = cache_folder() if shared else None
    if folder is not None:
        return folder / "jit"
    with _LOCK:
        if not _PROCESS_FOLDER:
            temporary = pathlib.Path(tempfile.mkdtemp(prefix="rvcomp-jit-"))
            atexit.register(shutil.rmtree, temporary, True)
            _PROCESS_FOLDER.append(temporary)
        return _PROCESS_FOLDER[0]


def _compile(source: str, target: pathlib.Path, compiler: str) -> None:
    """Compile ``source`` into ``target`` through temporary files renamed into place."""
    target.parent.mkdir(parents=True, exist_ok=True)
    stem = f".{target.stem}.{os.getpid()}.{threading.get_ident()}"
    handle, c_file = tempfile.mkstemp(dir=target.parent, prefix=stem, suffix=".c")
    with os.fdopen(handle, "w", encoding="utf-8") as file:
        file.write(source)
    handle, so_file = tempfile.mkstemp(dir=target.parent, prefix=stem, suffix=".so")
    os.close(handle)
    try:
        result = subprocess.run([compiler, *COMPILE_FLAGS, c_file, "-o", so_file, "-lm"],
                                capture_output=True, text=True, timeout=900, check=False)
        if result.returncode != 0:
            raise RuntimeError(f"{pathlib.Path(compiler).name} exited with {result.returncode}: "
                               + (result.stderr.strip().splitlines() or [""])[-1])
        os.replace(so_file, target)
    finally:
        for leftover in (c_file, so_file):
            try:
                os.unlink(leftover)
            except FileNotFoundError:
                pass


def compiled_library(source: str, name: str) -> pathlib.Path | None:
    """The shared library of ``source``: from the cache, or compiled now and cached.

    Parameters
    ----------
    source : str
        C source (e.g. :func:`generate_source`).
    name : str
        Readable stem of the library's file name (the hash follows it).

    Returns
    -------
    pathlib.Path or None
        The library, or None (after one warning) when JIT is off, no compiler
        exists, or compiling fails.
    """
    if not jit_enabled():
        return None
    compiler = c_compiler()
    if compiler is None:
        warn_once("no-compiler", "rvcomp: no C compiler found (set CC, or install cc); "
                  "the models run on CasADi's virtual machine, several times slower")
        return None
    file_name = f"{name}-{_key(source, compiler)}.so"
    target = _library_folder() / file_name
    if target.exists():
        return target
    try:
        try:
            _compile(source, target, compiler)
        except OSError:
            # The cache folder cannot be written: compile for this process only.
            target = _library_folder(shared=False) / file_name
            _compile(source, target, compiler)
    except (OSError, RuntimeError, subprocess.SubprocessError) as exc:
        warn_once("compile-failed", f"rvcomp: compiling {name} failed ({exc}); the models run "
                  "on CasADi's virtual machine, several times slower")
        return None
    return target


def load_functions(source: str, name: str, names) -> dict | None:
    """Load the Functions ``names`` of ``source`` from its compiled library.

    A library that exists but does not load (a truncated or corrupt file) is
    compiled again, once.

    Parameters
    ----------
    source : str
        C source holding the Functions.
    name : str
        Readable stem of the library's file name.
    names : sequence of str
        Functions to load, as ``casadi.external``.

    Returns
    -------
    dict or None
        Name -> casadi.Function, or None when there is no compiled library
        (see :func:`compiled_library`).
    """
    with _LOCK:
        for attempt in range(2):
            library = compiled_library(source, name)
            if library is None:
                return None
            key = str(library)
            try:
                importer = _LOADED.get(key) or ca.Importer(key, "dll")
                functions = {n: ca.external(n, importer) for n in names}
            except RuntimeError as exc:
                if attempt:
                    warn_once("load-failed", f"rvcomp: the compiled {name} does not load "
                              f"({str(exc).strip().splitlines()[-1]}); the models run on "
                              "CasADi's virtual machine")
                    return None
                try:
                    library.unlink()
                except OSError:
                    pass
                continue
            _LOADED[key] = importer
            return functions
    return None

"""Caches of built CasADi Functions, safe when several threads ask at once.

Building a CasADi integrator or NLP takes milliseconds to seconds, and every
model structure is built once per process and reused (the case enters as a
parameter vector). :func:`built_once` memoises such a builder by its arguments
and holds a lock while it builds, so two threads asking for the same Function
at once get the same object and only one of them builds it. The caches live
in the modules, keyed by structure, never inside a case: a case pickles small.

:class:`PersistentMemo` keeps the answers of slow pure computations (what pint
reads a quantity string as) across processes, in :func:`cache_folder`.
"""

from __future__ import annotations

import functools
import json
import os
import pathlib
import tempfile
import threading

__all__ = ["built_once", "cache_folder", "PersistentMemo"]


def built_once(maxsize: int | None = 128):
    """Memoise a builder by its (hashable) arguments; build each key once, under a lock.

    Parameters
    ----------
    maxsize : int or None
        Most entries kept (least recently used dropped first); ``None`` keeps all.

    Returns
    -------
    callable
        A decorator. The decorated function has ``cache_clear()`` and
        ``cache_info()`` like :func:`functools.lru_cache`.
    """
    def decorate(builder):
        cached = functools.lru_cache(maxsize=maxsize)(builder)
        lock = threading.RLock()

        @functools.wraps(builder)
        def build(*args, **kwargs):
            # lru_cache itself is thread-safe but may call the builder twice for one key;
            # the lock makes the second caller wait for the first one's result instead.
            with lock:
                return cached(*args, **kwargs)

        build.cache_clear = cached.cache_clear
        build.cache_info = cached.cache_info
        return build

    return decorate


def cache_folder():
    """The folder rvcomp keeps its caches in, or None when caching on disk is off.

    ``$RVCOMP_CACHE_DIR`` when set (an empty value turns the disk caches off),
    else the user's cache folder for rvcomp (``platformdirs.user_cache_dir``,
    e.g. ``~/.cache/rvcomp`` on Linux). Nothing is written there until a cache
    has something to keep.

    Returns
    -------
    pathlib.Path or None
        The folder (not necessarily existing yet), or None.
    """
    configured = os.environ.get("RVCOMP_CACHE_DIR")
    if configured is not None:
        return pathlib.Path(configured) if configured else None
    import platformdirs

    return pathlib.Path(platformdirs.user_cache_dir("rvcomp", appauthor=False))


class PersistentMemo:
    """A small string-keyed memo of JSON values, kept in memory and in the cache folder.

    Entries are only ever added, each the deterministic answer of a pure
    computation (what pint says "8.703 slug" is in kg), so a stale entry
    cannot exist while the computation is unchanged: the file name carries
    rvcomp's version. A file that cannot be read or written is ignored; the
    memo then works in memory only.

    Parameters
    ----------
    name : str
        The memo's file stem inside :func:`cache_folder`.
    """

    def __init__(self, name: str):
        self.name = name
        self._entries = None
        self._lock = threading.Lock()

    def _path(self):
        from . import __version__

        folder = cache_folder()
        return None if folder is None else folder / f"{self.name}-{__version__}.json"

    def _load(self) -> dict:
        if self._entries is None:
            entries = {}
            path = self._path()
            if path is not None:
                try:
                    entries = json.loads(path.read_text(encoding="utf-8"))
                except (OSError, ValueError):
                    entries = {}
                if not isinstance(entries, dict):
                    entries = {}
            self._entries = entries
        return self._entries

    def get(self, key: str):
        """The value remembered for ``key``, or None.

        Parameters
        ----------
        key : str
            The entry's key.

        Returns
        -------
        object or None
            A JSON value.
        """
        with self._lock:
            return self._load().get(key)

    def put(self, key: str, value) -> None:
        """Remember ``value`` for ``key``, in memory and (best effort) on disk.

        Parameters
        ----------
        key : str
            The entry's key.
        value : object
            A JSON-serialisable value.
        """
        with self._lock:
            entries = self._load()
            if entries.get(key) == value:
                return
            entries[key] = value
            path = self._path()
            if path is None:
                return
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                # Written whole to a temporary name and renamed, so a reader never sees half.
                handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
                with os.fdopen(handle, "w", encoding="utf-8") as file:
                    json.dump(entries, file)
                os.replace(temporary, path)
            except OSError:
                pass

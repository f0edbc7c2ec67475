"""Caches of built CasADi Functions, safe when several threads ask at once.

Building a CasADi integrator or NLP takes milliseconds to seconds, and every
model structure is built once per process and reused (the case enters as a
parameter vector). :func:`built_once` memoises such a builder by its arguments
and holds a lock while it builds, so two threads asking for the same Function
at once get the same object and only one of them builds it. The caches live
in the modules, keyed by structure, never inside a case: a case pickles small.
"""

from __future__ import annotations

import functools
import threading

__all__ = ["built_once"]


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

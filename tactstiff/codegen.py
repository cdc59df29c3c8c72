"""One code-generation layer: a sympy derivation becomes named numeric functions.

Every model module derives its closed forms once (a cached ``derivation()`` returning sympy
objects) and turns them into numpy functions with :func:`lambdify_named`, so no caller
indexes a tuple of lambdified functions and every numeric function carries the name of its
arguments and the equation it evaluates.
"""

from __future__ import annotations

import functools
import hashlib
import hmac
import os
import pickle
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TypeVar

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .io import atomic_write_bytes

T = TypeVar("T")

CACHE_ENV = "TACTSTIFF_CACHE"
"""Environment variable naming the derivation cache's folder (``off``: no disk cache).
Default ``$XDG_CACHE_HOME/tactstiff`` (``~/.cache/tactstiff``)."""


class NumericFunction:
    """A lambdified sympy expression (or matrix) called with positional or keyword arguments.

    Matrix expressions broadcast to shape ``(..., rows, cols)`` over the arguments' shapes;
    scalar expressions return whatever numpy returns for the broadcast arguments.
    """

    def __init__(
        self, name: str, expr, args: Mapping[str, sp.Symbol], doc: str = "", modules=("numpy",)
    ) -> None:
        self.__name__ = name
        self.__qualname__ = name
        self.arg_names = tuple(args)
        self.expr = expr
        self._shape = expr.shape if isinstance(expr, sp.MatrixBase) else None
        flat = list(expr) if self._shape is not None else expr
        self._func = sp.lambdify(tuple(args.values()), flat, list(modules), cse=True)
        signature = ", ".join(self.arg_names)
        self.__doc__ = f"{name}({signature}): {doc}".rstrip(": ")

    def _bind(self, values: tuple, kwargs: dict) -> list:
        if len(values) > len(self.arg_names):
            raise TypeError(f"{self.__name__}() takes {len(self.arg_names)} arguments")
        bound = dict(zip(self.arg_names, values, strict=False))
        for key, value in kwargs.items():
            if key not in self.arg_names:
                raise TypeError(f"{self.__name__}() got an unexpected argument {key!r}")
            if key in bound:
                raise TypeError(f"{self.__name__}() got two values for {key!r}")
            bound[key] = value
        missing = [n for n in self.arg_names if n not in bound]
        if missing:
            raise TypeError(f"{self.__name__}() is missing {', '.join(missing)}")
        return [bound[n] for n in self.arg_names]

    def __call__(self, *values, **kwargs):
        args = self._bind(values, kwargs)
        if self._shape is None:
            return self._func(*args)
        rows, cols = self._shape
        entries = [np.asarray(e, dtype=float) for e in self._func(*args)]
        entries = np.broadcast_arrays(*entries, *[np.asarray(x, dtype=float) for x in args])
        out = np.stack(entries[: rows * cols], axis=-1)
        return out.reshape((*out.shape[:-1], rows, cols))

    def __repr__(self) -> str:
        return f"<NumericFunction {self.__name__}({', '.join(self.arg_names)})>"


class NumericFunctions(Mapping[str, NumericFunction]):
    """Read-only namespace of :class:`NumericFunction` objects, by attribute or by key."""

    def __init__(self, functions: Mapping[str, NumericFunction]) -> None:
        self._functions = dict(functions)

    def __getattr__(self, name: str) -> NumericFunction:
        try:
            return self.__dict__["_functions"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, name: str) -> NumericFunction:
        return self._functions[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._functions)

    def __len__(self) -> int:
        return len(self._functions)

    def __dir__(self) -> list[str]:
        return sorted(self._functions)


def lambdify_named(
    outputs: Mapping[str, object],
    args: Mapping[str, sp.Symbol],
    *,
    docs: Mapping[str, str] | None = None,
    modules=("numpy",),
) -> NumericFunctions:
    """Lambdify each named output of a derivation over the same named arguments.

    Parameters
    ----------
    outputs : mapping of str to sympy expression or matrix
        Function name -> the closed form it evaluates.
    args : mapping of str to sympy.Symbol
        Keyword name -> symbol, in positional order.
    docs : mapping of str to str, optional
        Function name -> one line naming the equation it evaluates.
    modules : sequence of str
        ``sympy.lambdify`` modules (default numpy; ``("scipy", "numpy")`` for special functions).

    Returns
    -------
    NumericFunctions
        ``funcs.name(*positional, **keyword)``; generated with ``cse=True``.
    """
    docs = dict(docs or {})
    return NumericFunctions(
        {
            name: NumericFunction(name, expr, args, docs.get(name, ""), modules)
            for name, expr in outputs.items()
        }
    )


def lambdify_one(
    name: str, expr, args: Mapping[str, sp.Symbol], doc: str = "", modules=("numpy",)
) -> Callable:
    """A single :class:`NumericFunction` (see :func:`lambdify_named`)."""
    return NumericFunction(name, expr, args, doc, modules)


def scalar_source(
    name: str, outputs: Sequence[object], args: Mapping[str, sp.Symbol], doc: str = ""
) -> str:
    """Python source of a scalar function returning the tuple ``outputs`` (for numba).

    The compiled simulation kernel cannot call a numpy :class:`NumericFunction` per trial and
    servo tick; it calls a plain scalar function, generated here from the same sympy
    expressions (common subexpressions eliminated, ``math`` functions only), so the kernel and
    the numpy functions share one derivation.

    Parameters
    ----------
    name : str
        Function name.
    outputs : sequence of sympy expressions
        The returned values, in order.
    args : mapping of str to sympy.Symbol
        Argument name -> symbol, in positional order.
    doc : str
        One line naming the equation (the function's docstring).

    Returns
    -------
    str
        ``def name(args): ... return (out0, out1, ...)``, without decorators or imports
        beyond ``math``.
    """
    printer = PythonCodePrinter({"fully_qualified_modules": True})
    renamed = {sym: sp.Symbol(arg, real=True) for arg, sym in args.items()}
    exprs = [sp.sympify(e).xreplace(renamed) for e in outputs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_t"))
    typed = ", ".join(f"{a}: float" for a in args)
    lines = [f"def {name}({typed}) -> tuple[{', '.join(['float'] * len(exprs))}]:"]
    if doc:
        lines.append(f'    """{doc}"""')
    lines += [f"    {t} = {printer.doprint(e)}" for t, e in temps]
    lines.append(f"    return ({', '.join(printer.doprint(e) for e in reduced)},)")
    return "\n".join(lines) + "\n"


def cache_dir() -> Path | None:
    """The folder of :func:`cached_derivation`'s files, or None when :data:`CACHE_ENV` is
    ``off``."""
    setting = os.environ.get(CACHE_ENV, "")
    if setting.lower() == "off":
        return None
    if setting:
        return Path(setting)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tactstiff"


@functools.cache
def source_key() -> str:
    """sha256 of the package's Python sources and the sympy and Python versions: a cached
    derivation is reused only by exactly the code that derived it."""
    digest = hashlib.sha256(f"{sp.__version__} {sys.version}".encode())
    package = Path(__file__).resolve().parent
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:20]


def result_cache_path(stem: str, *identity: object) -> Path | None:
    """Where a costly numeric result is kept beside the derivations (``<stem>-<key>.npz``),
    or None when :data:`CACHE_ENV` is ``off``.

    The key is the sha256 of :func:`source_key`, every parameter object in force
    (:func:`tactstiff.setup.current`, so another hand never reads the paper's result) and
    ``identity`` (the result's own arguments, by ``repr``). The files are plain ``.npz``,
    read without pickle (:func:`tactstiff.io.read_npz`).
    """
    from .setup import current

    folder = cache_dir()
    if folder is None:
        return None
    state = repr(list(current().parameters()))
    text = f"{source_key()} {state} {' '.join(repr(x) for x in identity)}"
    return folder / f"{stem}-{hashlib.sha256(text.encode()).hexdigest()[:20]}.npz"


def disk_cached(
    stem: str,
    compute: Callable[[], T],
    save: Callable[[Path, T], None],
    load: Callable[[Path], T],
    *identity: object,
) -> T:
    """``compute()``, kept on disk at :func:`result_cache_path` (``stem``, ``identity``):
    ``load(path)`` when a readable file is there, else computed and ``save(path, result)``
    (a read-only or disabled cache computes every time; a damaged file is recomputed)."""
    path = result_cache_path(stem, *identity)
    if path is not None and path.is_file():
        try:
            return load(path)
        except (OSError, ValueError, KeyError, IndexError):
            pass
    result = compute()
    if path is not None:
        try:
            save(path, result)
        except OSError:
            pass
    return result


KEY_FILE = ".tactstiff-cache-key"
"""This user's secret in :func:`cache_dir` (32 random bytes, mode 0600) that signs every
cached derivation."""

PRUNE_AFTER_S = 30 * 86400
"""Cached derivations of other code (another checkout, an older version) older than this are
removed; younger ones are kept, so two checkouts sharing the cache do not evict each other."""


def _private(path: Path) -> bool:
    """Owned by this user and writable by nobody else (always True where there are no uids)."""
    if not hasattr(os, "getuid"):
        return True
    st = path.lstat()
    return st.st_uid == os.getuid() and not (st.st_mode & 0o022)


def _cache_key(folder: Path) -> bytes | None:
    """This user's signing secret in ``folder`` (created, private, on first use), or None
    when the folder or the key is not private to this user (the cache is then not used, as
    pip refuses a cache it does not own)."""
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        if not _private(folder):
            return None
        path = folder / KEY_FILE
        if not path.exists():
            from .io import create_private_file

            create_private_file(path, os.urandom(32))
        if path.is_symlink() or not _private(path) or (path.lstat().st_mode & 0o044):
            return None
        key = path.read_bytes()
        return key if len(key) == 32 else None
    except OSError:
        return None


def _signed_payload(path: Path, key: bytes) -> bytes | None:
    """The payload of a cached file whose signature is this user's, else None (a planted,
    edited or foreign file is never unpickled: the derivation runs again and rewrites it)."""
    try:
        if path.is_symlink() or not _private(path):
            return None
        content = path.read_bytes()
    except OSError:
        return None
    tag, data = content[:32], content[32:]
    if len(tag) < 32 or not hmac.compare_digest(tag, hmac.new(key, data, hashlib.sha256).digest()):
        return None
    return data


def _prune(folder: Path, pattern: str) -> None:
    """Remove the files of ``pattern`` not used for :data:`PRUNE_AFTER_S`."""
    import time

    now = time.time()
    for old in folder.glob(pattern):
        try:
            if now - old.stat().st_mtime > PRUNE_AFTER_S:
                old.unlink(missing_ok=True)
        except OSError:
            pass


def cached_derivation(func: Callable[[], T]) -> Callable[[], T]:
    """Cache a zero-argument symbolic derivation in memory and on disk.

    A derivation (sympy ``simplify``, ``solve``, ``integrate``) takes seconds and gives the
    same expressions every time, so every process of ``make figures``, the tests and the
    notebooks would repeat it. The result is pickled into :func:`cache_dir` under the
    function's name and :func:`source_key` (the sources, sympy's and Python's versions), signed
    with this user's secret (:data:`KEY_FILE`, HMAC-SHA256). A file is unpickled only when its
    signature is valid and it and the folder are this user's and writable by nobody else, so a
    file the user did not write through tactstiff never runs; a missing, unreadable, unsigned
    or foreign file is derived again (and rewritten atomically). Other code's files are kept
    for :data:`PRUNE_AFTER_S`. ``.derive()`` derives afresh, bypassing both.
    """

    @functools.wraps(func)
    def cached() -> T:
        folder = cache_dir()
        key = _cache_key(folder) if folder is not None else None
        path = None
        if key is not None:
            path = folder / f"{func.__module__}.{func.__qualname__}-{source_key()}.pickle"
            data = _signed_payload(path, key)
            if data is not None:
                try:
                    return pickle.loads(data)  # signed by this user's key: written by tactstiff
                except Exception:
                    pass
        result = func()
        if path is not None:
            try:
                data = pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)
                atomic_write_bytes(path, hmac.new(key, data, hashlib.sha256).digest() + data)
                _prune(folder, f"{func.__module__}.{func.__qualname__}-*.pickle")
            except OSError:  # a read-only home: derive each time
                pass
        return result

    memoised = functools.cache(cached)
    memoised.derive = func  # type: ignore[attr-defined]
    return memoised

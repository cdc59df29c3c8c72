"""A generic parameter sweep on Dask: chunks of points, a resumable cache, progress lines.

:func:`run_sweep` evaluates ``function(point)`` for every point of a sequence of points
(dicts of plain values) on a ``dask.distributed`` cluster: a
:class:`distributed.LocalCluster` started and closed by the call, or an existing scheduler
given by its address; or, with ``scheduler="inline"``, in the calling process with no
cluster (a small sweep, e.g. the one ``make figures`` draws, where starting workers would
cost more than the points). The points are split, in the given order, into chunks; each
chunk is one task that computes its points in order. Nothing here knows any physics.

Reproducibility. A point's result must depend on the point alone, never on which worker,
process or thread computed it, nor on how many workers there are. A function that draws
random numbers therefore seeds its generator from the point's identity,
:func:`point_seed` (a sha256 of the point's canonical JSON with floats rounded to 10
significant digits; Python's ``hash`` is salted per process and would differ between
workers)::

    def trial(point):
        rng = np.random.default_rng(point_seed(point))
        ...

Cache. With ``cache_dir``, every finished chunk is written as one JSON file named by the
sha256 of the caller's ``key`` (a version string: change it when the function's meaning
changes), the function's qualified name and the chunk's points, through
:func:`tactstiff.io.atomic_write_bytes`. A rerun loads the cached chunks and submits only
the others, so a killed or failed sweep resumes where it stopped. The files are written by
the calling process (a remote cluster's workers need not share its disk), with floats in
``repr`` form, so they are byte-identical whichever worker or how many workers computed
them.

Setup. The chunks compute with the caller's setup in force (:func:`tactstiff.setup.current`,
captured when :func:`run_sweep` is called): the Setup travels to every worker with its chunk
and the worker enters it (:func:`tactstiff.setup.using`), so a worker computes for the caller's
hand, as inline. A setup other than the paper's is part of every chunk's identity (the paper's
cache files keep their names).

Worker threads. The local cluster's worker processes run with ``NUMBA_NUM_THREADS``,
``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` and ``MKL_NUM_THREADS`` set to 1
(:data:`WORKER_ENV`): the parallelism is the workers', and a worker that also ran numba's or
BLAS's threads would oversubscribe the cores. On an existing cluster the variables are set in
the workers before the first task, and each task limits numba to one thread where numba is
already loaded. Inline, numba runs one thread for the sweep (the caller's count is restored
after it), as on a worker; BLAS keeps the calling process's threads.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import sys
import time
import uuid
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np

from . import validation as v
from .io import atomic_write_bytes, writable_folder
from .seeds import identity_seed
from .setup import Setup, current, using

if TYPE_CHECKING:
    from distributed import Client, Future

Value = bool | int | float | str
"""A plain value of a point or of a result: JSON's scalars."""

WORKER_ENV: dict[str, str] = {
    "NUMBA_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}
"""The environment of every worker process: one numba and one BLAS thread each."""

CACHE_FORMAT = "tactstiff.sweep chunk 1"
"""The ``format`` entry of a cache file; a file of another format is recomputed."""

MAX_CHUNK_SIZE = 10**6
MAX_WORKERS = 64

INLINE = "inline"
"""The ``scheduler`` of :func:`run_sweep` that computes the chunks in the calling process."""

INLINE_LABEL = "inline (this process)"
""":attr:`SweepResult.scheduler` of an inline sweep that computed a chunk."""


@dataclass(frozen=True)
class SweepResult:
    """The outcome of :func:`run_sweep`.

    Attributes
    ----------
    points : list of dict
        The points, in input order (numpy scalars converted to Python values).
    rows : list of dict
        ``function(point)`` for each point, in input order, as read back from its JSON form
        (so that a computed row and a cached one are the same Python values).
    n_chunks : int
        Number of chunks the points were split into.
    reused : int
        Chunks loaded from the cache.
    computed : int
        Chunks computed by this call (``reused + computed == n_chunks``).
    elapsed_s : float
        Wall-clock time of the call, cluster start and shutdown included.
    scheduler : str
        The scheduler's address, ``"LocalCluster(N workers)"``, :data:`INLINE_LABEL`, or
        ``"none (all cached)"`` when every chunk came from the cache and nothing was
        computed.
    """

    points: list[dict[str, Value]]
    rows: list[dict[str, Value]]
    n_chunks: int
    reused: int
    computed: int
    elapsed_s: float
    scheduler: str

    def columns(self) -> dict[str, list[Value | None]]:
        """The points and rows as columns: the point keys, then the result keys.

        Keys appear in the order they first occur; a row without a key has ``None`` there.
        """
        names: dict[str, None] = {}
        for point, row in zip(self.points, self.rows, strict=True):
            names.update(dict.fromkeys(point))
            names.update(dict.fromkeys(row))
        merged = [{**p, **r} for p, r in zip(self.points, self.rows, strict=True)]
        return {name: [m.get(name) for m in merged] for name in names}


def canonical_json(value: Any) -> str:
    """The canonical JSON of ``value``: sorted keys, no spaces, floats in ``repr`` form.

    ``1``, ``1.0`` and ``True`` are different identities (``1``, ``1.0``, ``true``).
    """
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def point_seed(point: Mapping[str, Value], salt: int = 0) -> int:
    """A random seed in ``[0, 2**63)`` from a point's identity, the same in every process.

    :func:`tactstiff.seeds.identity_seed` of the point (sorted keys: the order of the keys
    does not matter; floats rounded to :data:`~tactstiff.seeds.SEED_DIGITS` significant
    digits, so a last-bit difference between processors seeds the same draw) and of
    ``salt``; never Python's ``hash``, which is salted per process.

    Parameters
    ----------
    point : mapping of str to bool, int, float or str
        The point (as given to the sweep's function).
    salt : int, optional
        Distinguishes independent streams of one point (e.g. the noise and the initial
        state), in ``[0, 2**63)``.

    Returns
    -------
    int
        A seed for :func:`numpy.random.default_rng` (fits an int64; reduce it modulo
        ``2**32`` for generators that need 32 bits).

    Examples
    --------
    >>> point_seed({"mu": 0.3, "width": 2}) == point_seed({"width": 2, "mu": 0.3})
    True
    >>> point_seed({"mu": 0.3}) != point_seed({"mu": 0.3}, salt=1)
    True
    """
    plain = _plain_point("point", point, allow_nonfinite=False)
    salt = v.integer("salt", salt, 0, 2**63 - 1)
    return identity_seed(plain, salt)


def run_sweep(
    function: Callable[[dict[str, Value]], Mapping[str, Value]],
    points: Sequence[Mapping[str, Value]],
    *,
    chunk_size: int = 16,
    cache_dir: str | os.PathLike | None = None,
    key: str = "",
    scheduler: str | None = None,
    workers: int = 2,
    threads_per_worker: int = 1,
    progress: bool = True,
    stream: TextIO | None = None,
    validate: Callable[[Mapping[str, Value]], bool] | None = None,
    prepare: Callable[[], str] | None = None,
) -> SweepResult:
    """Evaluate ``function`` at every point on a Dask cluster, in chunks, with a cache.

    Parameters
    ----------
    function : callable
        ``function(point) -> dict`` of str to bool, int, float or str (numpy scalars are
        converted; NaN and infinities are allowed in results). A top-level, picklable
        function; its result must depend on the point alone (seed random numbers with
        :func:`point_seed`) and the setup in force, the caller's on every worker. A result
        key may not repeat a point key.
    points : sequence of dict
        Non-empty; each a dict of str to bool, int, float (finite) or str: the point's
        identity, given to ``function`` as a new dict.
    chunk_size : int, optional
        Points per chunk, in ``[1, 10**6]``; the points are split in the given order and
        each chunk is one task computing its points in order.
    cache_dir : str or path, optional
        Folder of the chunk cache (created when missing); ``None``: no cache. Requires a
        top-level ``function`` (its qualified name is part of a chunk's identity).
    key : str, optional
        The caller's version string, part of every chunk's identity: change it when the
        function's meaning changes so that old cache files are not reused.
    scheduler : str, optional
        ``None``: start a ``LocalCluster`` of ``workers`` processes with
        ``threads_per_worker`` threads each and close it at the end; an address such as
        ``"tcp://10.0.0.1:8786"``: use that scheduler's workers (the remote cluster is left
        running); ``"inline"``: compute the chunks one after another in this process, no
        cluster, ``function`` need not be picklable. The rows are the same whichever runs
        them; with an address or ``"inline"``, ``workers`` and ``threads_per_worker`` are
        ignored.
    workers : int, optional
        Worker processes of the local cluster, in ``[1, 64]``.
    threads_per_worker : int, optional
        Threads per local worker, in ``[1, 64]``; above 1, ``function`` must be
        thread-safe.
    progress : bool, optional
        Write one line per finished chunk, ``[done/total] elapsed s, about N s left
        (R reused)``, and a final summary line to ``stream``.
    validate : callable, optional
        ``validate(row) -> bool`` for each cached row (point and result keys): a chunk with
        a row that fails it, or with a value that is not a plain bool, int, float or str, is
        computed again and its file replaced (an edited or corrupted cache is never
        trusted).
    stream : text file, optional
        Where progress goes; default ``sys.stderr``.
    prepare : callable, optional
        ``prepare() -> str``, run once before the chunks when any is to be computed: on one
        worker of a cluster (e.g. compiling a numba loop into its on-disk cache, so the other
        workers load it instead of all compiling at once), or in this process inline. Its
        return value says what it did; with ``progress`` one line announces it and one
        reports its time, and the time estimates start after it. A top-level function.

    Returns
    -------
    SweepResult
        Points and rows in input order, the chunk counts, the time and the scheduler.

    Raises
    ------
    ValueError
        An invalid argument (named), or a result that is not a dict of plain values.
    Exception
        The first exception a chunk raised, once every other chunk has finished and been
        cached; a note names the chunk, so a rerun computes only the failed chunks.
    """
    start = time.perf_counter()
    setup = current()
    if not callable(function):
        raise ValueError(f"function must be callable (got {v.show(function)})")
    points = _plain_points(points)
    chunk_size = v.integer("chunk_size", chunk_size, 1, MAX_CHUNK_SIZE)
    workers = v.integer("workers", workers, 1, MAX_WORKERS)
    threads_per_worker = v.integer("threads_per_worker", threads_per_worker, 1, MAX_WORKERS)
    if not isinstance(key, str) or len(key) > 1000:
        raise ValueError(f"key must be a string of at most 1000 characters (got {v.show(key)})")
    if scheduler is not None and not (
        isinstance(scheduler, str) and (scheduler == INLINE or "://" in scheduler)
    ):
        raise ValueError(
            "scheduler must be None (a local cluster), 'inline' (this process) or an address "
            f"such as 'tcp://127.0.0.1:8786' (got {v.show(scheduler)})"
        )
    progress = v.flag("progress", progress)
    stream = sys.stderr if stream is None else stream
    if not callable(getattr(stream, "write", None)):
        raise ValueError(f"stream must be a text file with a write method (got {v.show(stream)})")
    name = _qualified_name(function)
    cache = None
    if cache_dir is not None:
        if not isinstance(cache_dir, (str, os.PathLike)) or str(cache_dir) == "":
            raise ValueError(f"cache_dir must be a folder path or None (got {v.show(cache_dir)})")
        if name is None:
            raise ValueError(
                "function must be a top-level function when cache_dir is given (its "
                f"qualified name identifies the cache files; got {v.show(function)})"
            )
        # before any computing: a cache under a file fails now, not after the sweep
        cache = writable_folder("cache_dir", cache_dir)

    chunks = [points[i : i + chunk_size] for i in range(0, len(points), chunk_size)]
    rows: list[list[dict[str, Value]] | None] = [None] * len(chunks)
    files: list[Path | None] = [None] * len(chunks)
    if cache is not None:
        for i, chunk in enumerate(chunks):
            files[i] = cache / f"{_chunk_id(key, name, chunk, setup)}.json"
            rows[i] = _load_chunk(files[i], key, name, chunk, validate)
    todo = [i for i, r in enumerate(rows) if r is None]
    reused = len(chunks) - len(todo)
    label = "none (all cached)"
    failure: tuple[int, BaseException] | None = None
    if todo:
        with ExitStack() as stack:
            out = stream if progress else None
            if scheduler == INLINE:
                if prepare is not None:
                    _prepare(prepare, None, out, setup)
                finished, label = _inline(function, chunks, todo, setup), INLINE_LABEL
            else:
                client, label = _connect(stack, scheduler, workers, threads_per_worker)
                if prepare is not None:
                    _prepare(prepare, client, out, setup)
                finished = _distributed(client, function, chunks, todo, setup)
            failure = _collect(finished, chunks, todo, rows, files, key, name, start, reused, out)
    elapsed = time.perf_counter() - start
    computed = sum(r is not None for r in rows) - reused
    if failure is not None:
        index, exc = failure
        first, last = index * chunk_size, index * chunk_size + len(chunks[index]) - 1
        missing = len(chunks) - reused - computed
        where = f" (cached in {cache})" if cache is not None else " (no cache_dir: not kept)"
        exc.add_note(
            f"run_sweep: chunk {index + 1}/{len(chunks)} (points {first}-{last}) failed; "
            f"{reused + computed} chunks finished{where}, {missing} did not"
        )
        raise exc
    if progress:
        print(
            f"sweep: {len(points)} points in {len(chunks)} chunks, {computed} computed and "
            f"{reused} reused, {elapsed:.1f} s on {label}",
            file=stream,
            flush=True,
        )
    return SweepResult(
        points=[dict(p) for p in points],
        rows=[dict(r) for chunk_rows in rows for r in chunk_rows],
        n_chunks=len(chunks),
        reused=reused,
        computed=computed,
        elapsed_s=elapsed,
        scheduler=label,
    )


def _connect(stack: ExitStack, scheduler, workers: int, threads: int) -> tuple[Client, str]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        client = stack.enter_context(Client(scheduler, set_as_default=False))
        client.run(_set_worker_env)
        return client, scheduler
    cluster = stack.enter_context(
        LocalCluster(
            n_workers=workers,
            threads_per_worker=threads,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            silence_logs=logging.ERROR,
            env=dict(WORKER_ENV),
        )
    )
    client = stack.enter_context(Client(cluster, set_as_default=False))
    return client, f"LocalCluster({workers} worker{'s' if workers > 1 else ''})"


Finished = Iterator[tuple[int, list | None, Exception | None]]
"""Chunks as they finish: ``(chunk index, rows, None)`` or ``(chunk index, None, error)``."""


def _distributed(client: Client, function, chunks, todo, setup: Setup) -> Finished:
    """Submit the chunks ``todo`` to the cluster, each with ``setup``; yield each as it
    finishes."""
    from distributed import as_completed

    token = uuid.uuid4().hex[:12]
    futures: dict[Future, int] = {}
    for i in todo:
        future = client.submit(
            _compute_chunk,
            function,
            chunks[i],
            setup,
            key=f"tactstiff-sweep-{token}-{i}",
            pure=False,
        )
        futures[future] = i
    for future in as_completed(list(futures), loop=client.loop):
        i = futures.pop(future)
        try:
            result = future.result()
        except Exception as exc:  # the others still finish and are cached
            yield i, None, exc
            continue
        finally:
            future.release()
        yield i, result, None


def _inline(function, chunks, todo, setup: Setup) -> Finished:
    """Compute the chunks ``todo`` in order in this process with ``setup`` in force, numba
    on one thread as on a worker (the caller's thread count restored at the end); yield
    each."""
    numba = sys.modules.get("numba")
    threads = numba.get_num_threads() if numba is not None else None
    try:
        for i in todo:
            try:
                result = _compute_chunk(function, chunks[i], setup)
            except Exception as exc:  # the others still run and are cached
                yield i, None, exc
                continue
            yield i, result, None
    finally:
        numba = sys.modules.get("numba")  # a chunk may have imported it
        if numba is not None:
            numba.set_num_threads(numba.config.NUMBA_NUM_THREADS if threads is None else threads)


def _collect(
    finished: Finished, chunks, todo, rows, files, key, name, start, reused, stream
) -> tuple[int, BaseException] | None:
    """Fill ``rows`` and the cache as the chunks finish; the first failure (chunk index,
    exception) once all have finished, or None."""
    submitted = time.perf_counter()
    first_done = submitted
    failures: list[tuple[int, BaseException]] = []
    done = 0
    for i, result, exc in finished:
        if exc is not None:
            failures.append((i, exc))
            if stream is not None:
                message = (str(exc).splitlines() or [""])[0]
                print(
                    f"chunk {i + 1}/{len(chunks)} failed: {type(exc).__name__}: {message}",
                    file=stream,
                    flush=True,
                )
            continue
        data = _encode_chunk(key, name, chunks[i], result)
        if files[i] is not None:
            try:
                atomic_write_bytes(files[i], data)
            except OSError as exc:  # e.g. a folder where the chunk's file should be
                if stream is not None:
                    print(
                        f"chunk {i + 1}/{len(chunks)}: not cached, {files[i]}: "
                        f"{exc.strerror or exc}",
                        file=stream,
                        flush=True,
                    )
        rows[i] = json.loads(data)["rows"]
        done += 1
        if stream is not None:
            now = time.perf_counter()
            remaining = len(todo) - done - len(failures)
            if done == 1:
                first_done = now
            # from the second chunk on, the pace since the first finished: the first chunk
            # carries the workers' start-up and compile, which the rest do not repeat
            pace = (
                (now - submitted) / done
                if done < 2 or now <= first_done
                else ((now - first_done) / (done - 1))
            )
            left = pace * remaining
            print(
                f"[{reused + done}/{len(chunks)}] {now - start:.1f} s, about {left:.0f} s left "
                f"({reused} reused)",
                file=stream,
                flush=True,
            )
    return min(failures, key=lambda f: f[0]) if failures else None


def _prepare(
    prepare: Callable[[], str], client: Client | None, stream: TextIO | None, setup: Setup
) -> None:
    """Run ``prepare`` once with ``setup`` in force, on one worker of ``client`` (or here),
    announcing it."""
    if stream is not None:
        where = "one worker" if client is not None else "this process"
        print(f"preparing on {where} before the chunks ...", file=stream, flush=True)
    begin = time.perf_counter()
    if client is None:
        with using(setup):
            what = prepare()
    else:
        what = client.submit(_run_prepare, prepare, setup, pure=False).result()
    if stream is not None:
        print(f"prepared in {time.perf_counter() - begin:.1f} s: {what}", file=stream, flush=True)


def _run_prepare(prepare: Callable[[], str], setup: Setup) -> str:
    _limit_numba_threads()
    with using(setup):
        return str(prepare())


def _compute_chunk(
    function, points: list[dict[str, Value]], setup: Setup
) -> list[dict[str, Value]]:
    """The task: ``function`` at each point of one chunk, in order, with ``setup`` in force
    (runs on a worker, where the caller's setup is not in force otherwise)."""
    _limit_numba_threads()
    rows = []
    with using(setup):
        for point in points:
            result = function(dict(point))
            rows.append(_plain_result(result, point))
    return rows


def _set_worker_env() -> None:
    os.environ.update(WORKER_ENV)


def _limit_numba_threads() -> None:
    numba = sys.modules.get("numba")
    if numba is not None and numba.config.NUMBA_NUM_THREADS > 1:
        numba.set_num_threads(1)


def _qualified_name(function) -> str | None:
    module = getattr(function, "__module__", None)
    qualname = getattr(function, "__qualname__", None)
    if not isinstance(module, str) or not isinstance(qualname, str) or "<" in qualname:
        return None
    return f"{module}.{qualname}"


def _chunk_id(key: str, name: str | None, chunk: list[dict[str, Value]], setup: Setup) -> str:
    """A chunk's file name: the sha256 of its identity, the setup's parameters in it when
    they are not the paper's."""
    identity_of = {"key": key, "function": name, "points": chunk}
    if not setup.is_paper:
        identity_of["setup"] = repr(list(setup.parameters()))
    identity = canonical_json(identity_of)
    return hashlib.sha256(identity.encode("ascii")).hexdigest()


def _encode_chunk(key: str, name: str | None, chunk, rows) -> bytes:
    """A chunk's cache file: its identity, then one line per point and per row (floats in
    ``repr`` form, NaN and infinities as JSON's ``NaN``/``Infinity`` extensions)."""
    head = {"format": CACHE_FORMAT, "key": key, "function": name}
    lines = [f" {json.dumps(k)}: {json.dumps(x)}," for k, x in head.items()]
    for k, items in (("points", chunk), ("rows", rows)):
        body = ",\n".join(f"  {json.dumps(x)}" for x in items)
        lines.append(f' "{k}": [\n{body}\n ]' + ("," if k == "points" else ""))
    return ("{\n" + "\n".join(lines) + "\n}\n").encode("ascii")


def _load_chunk(
    path: Path, key: str, name: str | None, chunk, validate=None
) -> list[dict[str, Value]] | None:
    """The cached rows of ``chunk``, or None when the file is missing, unreadable, not the
    chunk's or holds a row that ``validate`` refuses (then the chunk is computed again and
    the file replaced)."""
    try:
        document = json.loads(path.read_bytes())
    except (OSError, ValueError):
        return None
    if not (
        isinstance(document, dict)
        and document.get("format") == CACHE_FORMAT
        and document.get("key") == key
        and document.get("function") == name
        and canonical_json(document.get("points")) == canonical_json(chunk)
        and isinstance(document.get("rows"), list)
        and len(document["rows"]) == len(chunk)
        and all(isinstance(r, dict) for r in document["rows"])
    ):
        return None
    for row in document["rows"]:
        try:
            _plain_point("a cached row", row, allow_nonfinite=True)
            if validate is not None and not validate(row):
                return None
        except (ValueError, TypeError, KeyError):
            return None
    return document["rows"]


def _plain_points(points) -> list[dict[str, Value]]:
    if isinstance(points, (str, bytes, Mapping)) or not isinstance(points, Sequence):
        raise ValueError(f"points must be a sequence of dicts (got {v.show(points)})")
    if len(points) == 0:
        raise ValueError("points must not be empty")
    return [_plain_point(f"points[{i}]", p, allow_nonfinite=False) for i, p in enumerate(points)]


def _plain_point(name: str, point, *, allow_nonfinite: bool) -> dict[str, Value]:
    if not isinstance(point, Mapping):
        raise ValueError(f"{name} must be a dict of plain values (got {v.show(point)})")
    plain = {}
    for k, value in point.items():
        if not isinstance(k, str):
            raise ValueError(f"{name} keys must be strings (got {v.show(k)})")
        plain[k] = _plain_value(f"{name}[{k!r}]", value, allow_nonfinite)
    return plain


def _plain_value(name: str, value, allow_nonfinite: bool) -> Value:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        if not allow_nonfinite and not math.isfinite(value):
            raise ValueError(f"{name} must be finite (got {value})")
        return value
    if isinstance(value, str):
        return str(value)
    raise ValueError(f"{name} must be a bool, int, float or str (got {v.show(value)})")


def _plain_result(result, point: dict[str, Value]) -> dict[str, Value]:
    where = f"the result at point {canonical_json(point)}"
    if not isinstance(result, Mapping):
        raise ValueError(f"{where} must be a dict of plain values (got {v.show(result)})")
    plain = _plain_point(where, result, allow_nonfinite=True)
    clash = [k for k in plain if k in point]
    if clash:
        raise ValueError(f"{where} repeats the point's key {clash[0]!r}")
    return plain

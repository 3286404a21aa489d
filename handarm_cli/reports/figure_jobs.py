"""Drawing a report's figures: each one a job (a plot function and its data), on every core.

A job names a module-level plot function and the plain data it takes, so the report modules
say *what* to draw and this module decides *how*. :class:`FigureRun` draws the jobs in worker
processes (one per core): each worker builds the figures it takes (their sizes are known from
then on), then lays each out once and draws it once as PNG, then once as SVG. The sizes and the
PNGs come first because the PDF needs them (to lay its pages out, then to print them) while
the SVGs are only inlined in the HTML, written last. With one core, or one job, everything runs
in this process, on demand, through the same functions: the bytes are the same.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import sys
import threading
import traceback
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal


@dataclass(frozen=True)
class FigureJob:
    """One figure to draw: ``build(*args, **kwargs)`` saved as ``figures/<stem>.svg|png``.

    Attributes
    ----------
    stem : str
        File stem under the report's ``figures/`` folder (also the HTML element id).
    build : callable
        A module-level plot function returning a :class:`matplotlib.figure.Figure` (picklable,
        so that a worker process can call it).
    args : tuple
        Its positional arguments (plain data: arrays, numbers, strings, styles).
    kwargs : dict
        Its keyword arguments.
    size_in : tuple of float, optional
        The figure's width and height (in), when the plot module can tell them without drawing
        (e.g. :func:`handarm_cli.reports.dpmi_plot.dpmi_figure_size`): the PDF can then lay its
        pages out before the figure is even built. Checked against the built figure.
    """

    stem: str
    build: Callable[..., Any]
    args: tuple = ()
    kwargs: dict[str, Any] = field(default_factory=dict)
    size_in: tuple[float, float] | None = None


#: Scheduling priority of the workers below the parent's (Unix niceness increment): the parent
#: prints the PDF, the one step that cannot be shared out, so it goes first on a busy machine.
WORKER_NICENESS = 5


class FigureError(RuntimeError):
    """Drawing a figure failed (in a worker process: its traceback is in the message)."""


def worker_count(n_jobs: int) -> int:
    """Processes worth starting for ``n_jobs`` figures: one per usable core, at most one per job."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(cores, n_jobs))


def _start_method() -> Literal["fork", "spawn"]:
    """``fork`` on Linux unless a non-daemon thread runs, else ``spawn``.

    fork starts a worker in milliseconds, with the imports done and the figure data shared
    instead of pickled. A thread running at the fork may hold a lock the child then never gets;
    daemon helpers (a progress bar's monitor) hold none a figure worker takes, other threads
    might.
    """
    others = [t for t in threading.enumerate() if t is not threading.current_thread()]
    if sys.platform.startswith("linux") and all(t.daemon for t in others):
        return "fork"
    return "spawn"


def _build(job: FigureJob) -> Any:
    from handarm_cli.reports.theme import theme_context

    with theme_context():
        return job.build(*job.args, **job.kwargs)


def _png_size(size_in: Any) -> tuple[int, int]:
    """Width and height (px) of the PNG of a figure ``size_in`` (in) large."""
    from handarm_cli.reports.theme import PNG_DPI

    w, h = (float(v) * PNG_DPI for v in size_in)
    return int(w), int(h)


def _draw_png(fig: Any, stem: str, fig_dir: Path) -> None:
    """Lay the figure out once and write its PNG."""
    from handarm_cli.reports.theme import lay_out, write_png

    lay_out(fig)
    write_png(fig, fig_dir / f"{stem}.png")


def _draw_svg(fig: Any, stem: str, fig_dir: Path) -> None:
    from handarm_cli.reports.theme import write_svg

    write_svg(fig, fig_dir / f"{stem}.svg")


def _worker(jobs: Sequence[FigureJob], fig_dir: str, events: Any) -> None:
    """Build ``jobs``, then draw their PNGs, then their SVGs; post ``(kind, stem, detail)``
    events: ``size`` (with the PNG's size), ``png``, ``svg`` or ``error`` (with the traceback)."""
    built: list[tuple[str, Any]] = []
    stem = ""
    if hasattr(os, "nice"):
        os.nice(WORKER_NICENESS)
    try:
        for job in jobs:
            stem = job.stem
            built.append((stem, _build(job)))
            events.put(("size", stem, _png_size(built[-1][1].get_size_inches())))
        for stem, fig in built:
            _draw_png(fig, stem, Path(fig_dir))
            events.put(("png", stem, None))
        for stem, fig in built:
            _draw_svg(fig, stem, Path(fig_dir))
            events.put(("svg", stem, None))
    except BaseException:
        events.put(("error", stem, traceback.format_exc()))


def _local_path(url: str) -> Path | None:
    """The file a ``file:`` URL names (resolved), else None."""
    from urllib.parse import unquote, urlparse

    parts = urlparse(url)
    if parts.scheme != "file":
        return None
    return Path(unquote(parts.path)).resolve()


class FigureRun:
    """The figures of one report being drawn, in worker processes when there are cores to spare.

    Use as a context manager (workers still running on exit, after an error, are stopped)::

        with FigureRun(jobs, out_dir / "figures") as run:
            run.png_size("fig2")   # known once the figure is built
            run.wait_pngs()        # the PNGs are written: the PDF can be printed
            svgs = run.svgs()      # every SVG written; their text, by stem

    Parameters
    ----------
    jobs : sequence of FigureJob
        The figures, with distinct stems.
    fig_dir : pathlib.Path
        Where ``<stem>.png`` and ``<stem>.svg`` go (created if missing).
    workers : int, optional
        Worker processes; default :func:`worker_count`. One runs everything in this process.

    Raises
    ------
    ValueError
        If two jobs share a stem (one file would overwrite the other).
    """

    def __init__(self, jobs: Sequence[FigureJob], fig_dir: Path, workers: int | None = None):
        stems = [j.stem for j in jobs]
        if len(set(stems)) != len(stems):
            raise ValueError(f"figure stems must be unique, got {stems}")
        self.jobs = {j.stem: j for j in jobs}
        self.fig_dir = Path(fig_dir)
        self.fig_dir.mkdir(parents=True, exist_ok=True)
        n = worker_count(len(stems)) if workers is None else max(1, min(workers, len(stems)))
        self._done: dict[str, set[str]] = {"size": set(), "png": set(), "svg": set()}
        self._sizes: dict[str, tuple[int, int]] = {}
        self._figures: dict[str, Any] = {}  # built in this process (no workers), not yet saved
        self._procs: list[Any] = []
        # the first failure, raised again at every later wait: a PDF printer's image fetcher
        # may swallow the first raise, and the failed worker draws nothing more
        self._error: str | None = None
        if n > 1:
            try:
                self._start(n)
            except OSError:  # no processes or semaphores to be had here: draw in this process
                self.close()

    def _start(self, n: int) -> None:
        # a literal method each: get_context(str) is typed as the base class, which has no Process
        fork = _start_method() == "fork"
        ctx = multiprocessing.get_context("fork") if fork else multiprocessing.get_context("spawn")
        # the queue lives as long as the run: a spawned worker unpickles it after start()
        self._events = ctx.Queue()
        jobs = list(self.jobs.values())
        # dealt out in turn, so that each worker has its share of every kind of figure (and of
        # the first ones the PDF needs) whichever starts first
        self._procs = [
            ctx.Process(target=_worker, args=(jobs[k::n], str(self.fig_dir), self._events),
                        daemon=True)
            for k in range(n)
        ]  # fmt: skip
        with warnings.catch_warnings():
            # Python >= 3.12 warns on any fork beside threads; _start_method vetted them
            warnings.simplefilter("ignore", DeprecationWarning)
            for p in self._procs:
                p.start()

    def _fail(self, message: str) -> None:
        self._error = self._error or message
        raise FigureError(self._error)

    def _await(self, kind: str, stems: set[str]) -> None:
        """Collect worker events until each of ``stems`` has reached ``kind``."""
        if self._error is not None:
            raise FigureError(self._error)
        while not stems <= self._done[kind]:
            try:
                what, stem, detail = self._events.get(timeout=0.5)
            except queue.Empty:
                what, stem, detail = "", "", None
            if not what:
                dead = [p for p in self._procs if p.exitcode not in (None, 0)]
                if dead:
                    self._fail(f"a figure worker stopped (exit code {dead[0].exitcode})")
                if all(p.exitcode is not None for p in self._procs):
                    missing = ", ".join(sorted(stems - self._done[kind]))
                    self._fail(f"the figure workers ended without drawing {missing} ({kind})")
                continue
            if what == "error":
                self._fail(f"drawing figure {stem!r} failed:\n{detail}")
            if what == "size":
                self._check_size(stem, tuple(detail))
            self._done[what].add(stem)

    def _check_size(self, stem: str, size: tuple[int, int]) -> None:
        """Record a built figure's PNG size; it must be the size its job declared."""
        declared = self.jobs[stem].size_in
        if declared is not None and _png_size(declared) != size:
            raise FigureError(
                f"figure {stem!r} was built {size} px, its job declared {_png_size(declared)}"
            )
        self._sizes[stem] = size

    def _step(self, kind: str, stem: str) -> None:
        """Bring figure ``stem`` to ``kind`` (size, png, svg): wait for it, or do it here."""
        if stem not in self.jobs:
            raise KeyError(f"no figure {stem!r} in this run")
        if stem in self._done[kind]:
            return
        if self._procs:
            self._await(kind, {stem})
            return
        order = ("size", "png", "svg")
        for step in order[: order.index(kind) + 1]:
            if stem in self._done[step]:
                continue
            if step == "size":
                self._figures[stem] = _build(self.jobs[stem])
                self._check_size(stem, _png_size(self._figures[stem].get_size_inches()))
            elif step == "png":
                _draw_png(self._figures[stem], stem, self.fig_dir)
            else:
                _draw_svg(self._figures.pop(stem), stem, self.fig_dir)
            self._done[step].add(stem)

    def png_size(self, stem: str) -> tuple[int, int]:
        """Width and height (px) of ``<stem>.png``: declared by its job, else once it is built."""
        declared = self.jobs[stem].size_in
        if declared is not None:
            return _png_size(declared)
        self._step("size", stem)
        return self._sizes[stem]

    def wait_png(self, stem: str) -> None:
        """Return once ``<stem>.png`` is written."""
        self._step("png", stem)

    def wait_pngs(self) -> None:
        """Return once every PNG is written."""
        for stem in self.jobs:
            self.wait_png(stem)

    def png_waiter(self) -> Callable[[str], None]:
        """A hook for the PDF printer: given an image URL, wait until it is written if it is
        one of this run's PNGs (so that printing can start before the figures are done)."""
        folder = self.fig_dir.resolve()

        def wait(url: str) -> None:
            path = _local_path(url)
            if path is not None and path.parent == folder and path.suffix == ".png":
                if path.stem in self.jobs:
                    self.wait_png(path.stem)

        return wait

    def svgs(self) -> dict[str, str]:
        """Every SVG, once written: the inline SVG text (from ``<svg`` on) of each, by stem."""
        from handarm_cli.reports.theme import svg_element

        for stem in self.jobs:
            self._step("svg", stem)
        self.close()
        return {stem: svg_element(self.fig_dir / f"{stem}.svg") for stem in self.jobs}

    def close(self) -> None:
        """Stop the workers still running (after an error) and wait for them all."""
        for p in self._procs:
            if p.is_alive() and len(self._done["svg"]) < len(self.jobs):
                p.terminate()
        for p in self._procs:
            p.join()
        self._procs = []

    def __enter__(self) -> FigureRun:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def render_figures(
    jobs: Sequence[FigureJob], fig_dir: Path, workers: int | None = None
) -> dict[str, str]:
    """Draw every job into ``fig_dir`` (PNG and SVG); the inline SVG of each, by stem."""
    with FigureRun(jobs, fig_dir, workers) as run:
        return run.svgs()

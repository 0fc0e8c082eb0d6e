"""Progress for work that can run past a couple of seconds: a rich bar on a terminal, silence otherwise.

Jobs report ``progress(text, fraction=None)``; here that drives one bar on
stderr (a spinner and the elapsed time while the fraction is unknown).  When
stderr is not a terminal (piped, redirected, a test) or with ``--quiet``
nothing is shown, so logs and pipelines stay clean.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

Report = Callable[..., None]


def _is_terminal() -> bool:
    return sys.stderr.isatty()


@contextmanager
def progress(quiet: bool = False) -> Iterator[Report]:
    """A ``report(text, fraction=None)`` callable for a job, shown while the block runs."""
    if quiet or not _is_terminal():
        yield lambda *_args, **_kw: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    bar = Progress(SpinnerColumn(), TextColumn("rebo: {task.description}"), BarColumn(), TimeElapsedColumn(),
                   console=Console(stderr=True), transient=True)
    task = bar.add_task("starting", total=None)

    def report(text: str, fraction: float | None = None, **_: Any) -> None:
        if fraction is None:
            bar.update(task, description=text)
        else:
            bar.update(task, description=text, total=1.0, completed=max(0.0, min(1.0, fraction)))

    with bar:
        yield report

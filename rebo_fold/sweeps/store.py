"""Rows kept as they finish: one JSON file per design, named by its key, so a study killed at any
moment and run again computes only what is missing.

Each row is written to a temporary file and renamed into place, so a row file is whole or absent;
one that cannot be read (a disk that filled up mid-write on a file system without atomic renames)
counts as missing and is computed again.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

STORE = ".rebo-sweep-rows"        # inside the study's output folder


class RowStore:
    """A folder of finished rows (``None``: rows are kept in memory only, nothing resumes)."""

    def __init__(self, folder: str | Path | None):
        self.folder = Path(folder) if folder is not None else None
        self._memory: dict[str, dict[str, Any]] = {}

    def clear(self) -> None:
        self._memory.clear()
        if self.folder is not None and self.folder.is_dir():
            shutil.rmtree(self.folder)

    def get(self, key: str) -> dict[str, Any] | None:
        if key in self._memory:
            return self._memory[key]
        if self.folder is None:
            return None
        try:
            row = json.loads((self.folder / f"{key}.json").read_text())
        except (OSError, ValueError):
            return None
        return row if isinstance(row, dict) and row.get("key") == key else None

    def put(self, row: dict[str, Any], keep: bool = True) -> None:
        """Remember ``row``; with ``keep``, on disk too (a timeout is not kept: a rerun tries it again)."""
        self._memory[row["key"]] = row
        if self.folder is None or not keep:
            return
        self.folder.mkdir(parents=True, exist_ok=True)       # made by the first row: a refusal leaves nothing
        fd, tmp = tempfile.mkstemp(prefix=".row-", suffix=".tmp", dir=self.folder)
        with os.fdopen(fd, "w") as fh:
            json.dump(row, fh, allow_nan=False)
        os.replace(tmp, self.folder / f"{row['key']}.json")

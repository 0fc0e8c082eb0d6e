"""Writing results to disk: a bundle appears whole or not at all.

``write_result`` renders nothing; it puts a job's files on disk like this:

1. refuse before touching anything: a file where the folder (or one of its
   parents) should be, paths that leave the folder, and -- without ``force`` --
   any file the bundle would replace;
2. write the whole bundle into a hidden sibling folder
   (``.NAME.rebo-new-PID-XXXX``), ``manifest.json`` last, and carry the
   folder's other files into it (hard links): a user's own files, and
   without ``force`` everything else, stay;
3. swap the two folders in one step (``renameat2(RENAME_EXCHANGE)`` on Linux;
   elsewhere two renames, undone on the next run if a kill falls between
   them) and delete the old one.

A kill at any instant leaves the folder as it was or as the new bundle, never
half of each; what a killed run leaves behind is hidden, named after its
process and removed by the next run.  With ``force`` the folder's previous
bundle (the files its old ``manifest.json`` lists) is replaced completely;
files it does not list are kept.  ``write_file`` does the same for one file
that a flag such as ``--plot FILE`` names.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from ..formats.strict_json import dumps

MANIFEST = "manifest.json"
NEW, OLD = "rebo-new", "rebo-old"


class OutputError(Exception):
    """An output that cannot go where it was asked to: a file in the way, a wrong suffix (one line)."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _in_the_way(path: Path) -> Path | None:
    """The nearest existing ancestor of ``path`` (or ``path``) that is a file, if any."""
    for p in [path, *path.parents]:
        if p.exists() or p.is_symlink():
            return p if not p.is_dir() else None
    return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _owner(name: str, tag: str) -> int | None:
    """The pid in a temporary name of ours (``.X.rebo-new-PID-XXXX``), or None."""
    try:
        return int(name.split(f".{tag}-", 1)[1].split("-", 1)[0])
    except (IndexError, ValueError):
        return None


def clean_stale(target: Path) -> None:
    """Remove what killed runs left beside ``target``; put back a folder a kill left swapped out."""
    parent = target.parent
    if not parent.is_dir():
        return
    for tag in (OLD, NEW):
        for entry in sorted(parent.glob(f".{target.name}.{tag}-*")):
            pid = _owner(entry.name, tag)
            if pid is None or (pid != os.getpid() and _alive(pid)):
                continue                       # not ours, or a run still going
            if tag == OLD and not target.exists():
                os.rename(entry, target)       # the kill fell between the two renames: undo it
            elif entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)
    for entry in parent.glob(f".{target.name}.rebo-*.tmp"):      # single files (atomic_write)
        pid = _owner(entry.name, "rebo")
        if pid is not None and pid != os.getpid() and not _alive(pid):
            entry.unlink(missing_ok=True)


def atomic_write(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename."""
    path = Path(path)
    blocker = _in_the_way(path.parent)
    if blocker is not None:
        raise OutputError(f"{blocker} is a file, so {path} cannot be written below it")
    path.parent.mkdir(parents=True, exist_ok=True)
    clean_stale(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.rebo-{os.getpid()}-", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())        # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def targets(result: Any, out_dir: str | Path) -> list[Path]:
    """Where each bundle file and the manifest would go (refusing paths that leave ``out_dir``)."""
    root = Path(out_dir).resolve()
    paths = []
    for rel in [f.path for f in result.bundle] + [MANIFEST]:
        target = (root / rel).resolve()
        if root != target and root not in target.parents:
            raise OutputError(f"output path {rel!r} leaves the output folder {out_dir}")
        paths.append(target)
    return paths


def previous_bundle(out_dir: Path) -> set[str]:
    """The files the folder's current ``manifest.json`` lists (ours), and the manifest itself."""
    manifest = out_dir / MANIFEST
    try:
        data = json.loads(manifest.read_text())
    except (OSError, ValueError):
        return set()
    if not isinstance(data, dict) or data.get("tool") != "rebo_fold" or not isinstance(data.get("files"), list):
        return set()
    listed = {f.get("path") for f in data["files"] if isinstance(f, dict)}
    return {p for p in listed if isinstance(p, str)} | {MANIFEST}


def check_folder(out_dir: str | Path) -> None:
    """Refuse an output folder that cannot be made (a file where it, or a parent, should be)."""
    out_dir = Path(out_dir)
    blocker = _in_the_way(out_dir)
    if blocker == out_dir:
        raise OutputError(f"--out {out_dir} exists and is not a folder")
    if blocker is not None:
        raise OutputError(f"--out {out_dir}: {blocker} is a file, so no folder can be made below it")


def check_result(result: Any, out_dir: str | Path, force: bool = False) -> list[Path]:
    """Refuse before anything is written: a file in the way of the folder, or files that exist."""
    out_dir = Path(out_dir)
    check_folder(out_dir)
    paths = targets(result, out_dir)
    if not force:
        clash = [p for p in paths if p.exists() or p.is_symlink()]
        if clash:
            raise OutputError(f"{clash[0]} exists; pass --force to overwrite "
                              f"({len(clash)} file(s) would be replaced)")
    return paths


def _carry(old: Path, new: Path, skip: set[str]) -> None:
    """Hard-link (or copy) every file of ``old`` not in ``skip`` (relative paths) into ``new``;
    a folder that was empty stays, one that only held skipped files does not."""
    for dirpath, dirnames, filenames in os.walk(old):
        here = Path(dirpath)
        rel_dir = here.relative_to(old)
        if not dirnames and not filenames:
            (new / rel_dir).mkdir(parents=True, exist_ok=True)
        for name in filenames:
            rel = (rel_dir / name).as_posix()
            dst = new / rel
            if rel in skip or dst.exists():
                continue
            dst.parent.mkdir(parents=True, exist_ok=True)
            try:
                os.link(here / name, dst, follow_symlinks=False)
            except OSError:
                shutil.copy2(here / name, dst, follow_symlinks=False)
        dirnames[:] = [d for d in dirnames if not (here / d).is_symlink()]


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths in one step (Linux renameat2); False where the system cannot."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    libc = ctypes.CDLL(name, use_errno=True)
    fn = getattr(libc, "renameat2", None)
    if fn is None:
        return False
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):        # EINVAL, ENOSYS, EOPNOTSUPP: this file system cannot swap
        return False
    raise OSError(err, os.strerror(err), str(b))


def write_result(result: Any, out_dir: str | Path, force: bool = False) -> Path:
    """Write a result's bundle and its manifest as ``out_dir``, whole or not at all; returns the manifest."""
    out_dir = Path(out_dir)
    if out_dir.is_symlink():
        out_dir = Path(os.path.realpath(out_dir))      # swap the real folder, keep the link
    clean_stale(out_dir)
    paths = check_result(result, out_dir, force)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.{NEW}-{os.getpid()}-", dir=out_dir.parent))
    try:
        root = out_dir.resolve()
        for f, target in zip(result.bundle, paths):
            dst = stage / target.relative_to(root)
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_bytes(f.data)
        (stage / MANIFEST).write_bytes(dumps(result.manifest()))
        os.chmod(stage, 0o777 & ~_umask())
        if out_dir.is_dir():
            mine = {p.relative_to(root).as_posix() for p in paths}
            replaced = previous_bundle(out_dir) if force else set()
            _carry(out_dir, stage, mine | replaced)
            if not _exchange(stage, out_dir):
                old = out_dir.parent / f".{out_dir.name}.{OLD}-{os.getpid()}-{stage.name.rsplit('-', 1)[-1]}"
                os.rename(out_dir, old)          # a kill here is undone by the next run (clean_stale)
                os.rename(stage, out_dir)
                stage = old
            shutil.rmtree(stage, ignore_errors=True)     # the previous folder, now swapped out
        else:
            os.rename(stage, out_dir)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    return out_dir / MANIFEST


def check_file(path: str | Path, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """Refuse a single output file with the wrong suffix, a folder, or an existing file without force."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        kinds = "/".join(x.lstrip(".").upper() for x in suffixes)
        raise OutputError(f"{flag} {path}: the file is {kinds}; its name must end in {' or '.join(suffixes)}")
    blocker = _in_the_way(path.parent)
    if blocker is not None:
        raise OutputError(f"{flag} {path}: {blocker} is a file, so no folder can be made below it")
    if path.exists() and path.is_dir():
        raise OutputError(f"{flag} {path} is a folder")
    if path.exists() and not force:
        raise OutputError(f"{path} exists; pass --force to overwrite")


def write_file(path: str | Path, data: bytes, force: bool, suffixes: tuple[str, ...], flag: str) -> None:
    """One output file, atomically; never overwrites without ``force``."""
    check_file(path, force, suffixes, flag)
    atomic_write(path, data)

"""Writing results to disk: a bundle appears whole or not at all, and a user's files stay.

``write_result`` renders nothing; it puts a job's files on disk like this:

1. refuse before touching anything: an ``--out`` that is empty, ``/`` or the
   home folder; a file where the folder (or one of its parents) should be; a
   read-only folder (exit 1); paths that leave the folder; and -- without
   ``force`` -- any file the bundle would replace;
2. a folder that does not exist yet is written whole into a hidden sibling
   (``.NAME.rebo-new-PID-XXXX``) and renamed into place in one step;
3. into a folder that exists, the bundle is staged inside it
   (``.rebo-stage-PID-XXXX``), and committed file by file: a journal first,
   then the old ``manifest.json`` goes, each new file is renamed over its
   place (a replaced file keeps its mode and owner), the files the old
   manifest listed and the new bundle does not are removed, and the new
   manifest comes last.  The folder itself is never moved, re-created or
   copied, so everything else in it -- a user's files, folders, symlinks,
   the folder's mode and owner -- stays as it was, and ``--out .`` works.

The manifest is the commit record: whenever ``manifest.json`` is there, every
file it lists is there whole.  A kill while staging leaves the folder as it
was; a kill inside the commit (a few renames) leaves no manifest and the
journal, and the next write to that folder finishes the commit before
anything else.  What a killed run leaves is hidden, named after its process,
and removed by the next run.  ``write_file`` writes one file (``--plot FILE``)
through a temporary file and a rename.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Any

from ..formats.strict_json import dumps

MANIFEST = "manifest.json"
NEW, OLD = "rebo-new", "rebo-old"        # siblings: a new folder being written; an older release's swap
STAGE, JOURNAL = ".rebo-stage", "journal.json"   # inside an existing folder: a bundle being committed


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
    if target.is_dir() and not target.is_symlink():
        for entry in sorted(target.glob(f"{STAGE}-*")):        # a commit a kill interrupted: finish it
            pid = _owner(entry.name, STAGE.lstrip("."))
            if pid is None or (pid != os.getpid() and _alive(pid)) or entry.is_symlink():
                continue
            if (entry / JOURNAL).is_file():
                _commit(target, entry)
            shutil.rmtree(entry, ignore_errors=True)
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


def save_figure(fig: Any, path: str | Path, **savefig: Any) -> None:
    """A matplotlib figure written to ``path`` as ``atomic_write`` writes (its format from the suffix)."""
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format=Path(path).suffix.lstrip(".") or "png", **savefig)
    atomic_write(path, buf.getvalue())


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
    root = out_dir.resolve()
    # only paths that stay inside the folder without passing through a link: an edited manifest
    # (or a folder since replaced by a symlink) never makes --force remove a file elsewhere
    return {p for p in listed if isinstance(p, str) and p and not Path(p).is_absolute() and ".." not in Path(p).parts
            and (out_dir / p).parent.resolve() == root / Path(p).parent} | {MANIFEST}


def check_folder(out_dir: str | Path) -> None:
    """Refuse an output folder that may not or cannot be used: empty, the root or the home folder,
    a file where it (or a parent) should be, or a folder that is read-only (PermissionError: exit 1)."""
    why = forbidden_out(out_dir)
    if why is not None:
        raise OutputError(f"--out {out_dir!s} {why}; name a folder for the files, such as --out out/")
    out_dir = Path(out_dir)
    if out_dir.is_dir() and _read_only(out_dir):
        raise PermissionError(errno.EACCES, "the folder is read-only", str(out_dir))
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


def _replace(src: Path, dst: Path) -> None:
    """Rename ``src`` over ``dst``; a file it replaces passes on its mode (and, for root, its owner)."""
    try:
        old = os.lstat(dst)
    except FileNotFoundError:
        old = None
    if old is not None and stat.S_ISREG(old.st_mode):
        os.chmod(src, stat.S_IMODE(old.st_mode))
        if os.geteuid() == 0 and (old.st_uid, old.st_gid) != (os.geteuid(), os.getegid()):
            os.chown(src, old.st_uid, old.st_gid)
    dst.parent.mkdir(parents=True, exist_ok=True)
    os.replace(src, dst)


def _remove(out_dir: Path, rel: str) -> None:
    """Remove a file an old manifest listed (never a folder), then its parents that this left empty."""
    path = out_dir / rel
    if path.is_symlink() or path.is_file():
        path.unlink()
    for parent in path.parents:
        if parent == out_dir or out_dir not in parent.parents:
            break
        try:
            parent.rmdir()                 # only an empty folder goes
        except OSError:
            break


def _commit(out_dir: Path, stage: Path) -> None:
    """Carry out the journal of ``stage`` (again, after a kill: every step can be repeated)."""
    journal = json.loads((stage / JOURNAL).read_text())
    (out_dir / MANIFEST).unlink(missing_ok=True)            # no manifest while the files change
    for rel in journal["moves"]:
        if (stage / "new" / rel).exists():
            _replace(stage / "new" / rel, out_dir / rel)
    for rel in journal["remove"]:
        _remove(out_dir, rel)
    if (stage / "new" / MANIFEST).exists():
        _replace(stage / "new" / MANIFEST, out_dir / MANIFEST)
    shutil.rmtree(stage, ignore_errors=True)


def _stage(result: Any, paths: list[Path], root: Path, stage: Path) -> None:
    """Every bundle file and the manifest, written into ``stage``."""
    for f, target in zip(result.bundle, paths):
        dst = stage / target.relative_to(root)
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(f.data)
    (stage / MANIFEST).write_bytes(dumps(result.manifest()))


def _write_new(result: Any, out_dir: Path, paths: list[Path]) -> None:
    """A folder that does not exist yet: written whole beside it, renamed into place."""
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.{NEW}-{os.getpid()}-", dir=out_dir.parent))
    try:
        _stage(result, paths, out_dir.resolve(), stage)
        os.chmod(stage, 0o777 & ~_umask())
        os.rename(stage, out_dir)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def _write_into(result: Any, out_dir: Path, paths: list[Path], force: bool) -> None:
    """A folder that exists: staged inside it, then committed file by file (see the module doc)."""
    root = out_dir.resolve()
    stage = Path(tempfile.mkdtemp(prefix=f"{STAGE}-{os.getpid()}-", dir=out_dir))
    try:
        _stage(result, paths, root, stage / "new")
        files = [p.relative_to(root).as_posix() for p in paths]
        old = sorted(previous_bundle(out_dir) - set(files)) if force else []
        tmp = stage / (JOURNAL + ".tmp")
        tmp.write_text(json.dumps({"moves": [f for f in files if f != MANIFEST], "remove": old}))
        os.replace(tmp, stage / JOURNAL)         # from here on, a kill is finished by the next run
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    _commit(out_dir, stage)


def forbidden_out(out_dir: str | Path) -> str | None:
    """Why ``out_dir`` may never be an output folder (empty, the root, the home folder), or None."""
    if not str(out_dir).strip():
        return "is empty"
    real = Path(os.path.realpath(out_dir))
    if real == Path(real.anchor):
        return f"is the root folder {real}"
    if real == Path(os.path.realpath(Path.home())):
        return f"is the home folder {real}"
    return None


def _read_only(folder: Path) -> bool:
    """A folder we may not write, or whose mode says nobody may (root overrides modes; we do not)."""
    mode = os.stat(folder).st_mode
    return not os.access(folder, os.W_OK | os.X_OK) or not mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH)


def write_result(result: Any, out_dir: str | Path, force: bool = False) -> Path:
    """Write a result's bundle and its manifest as ``out_dir``, whole or not at all; returns the manifest."""
    check_folder(out_dir)
    out_dir = Path(out_dir)
    if out_dir.is_symlink():
        out_dir = Path(os.path.realpath(out_dir))      # write into the real folder, keep the link
    clean_stale(out_dir)
    paths = check_result(result, out_dir, force)
    if out_dir.is_dir():
        _write_into(result, out_dir, paths, force)
    else:
        _write_new(result, out_dir, paths)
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

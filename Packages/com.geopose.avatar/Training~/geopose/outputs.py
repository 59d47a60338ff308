"""Where the commands write: checked before any long work, and written whole or not at all.

A command that would fail at its last step (an unwritable folder, a file name that is a folder)
fails at its first instead; a command that writes several files that belong together (export's
graphs, weights and checksums) writes them under temporary names and renames them only when all
are written, so a failure leaves the files of the run before intact.
"""
from __future__ import annotations

import os
from pathlib import Path


def plain_name(value: str, flag: str) -> str:
    """SystemExit unless ``value`` is a plain file name: no folder part, no '..', nothing hidden."""
    if (not value or value in (".", "..") or "/" in value or "\\" in value or value.startswith(".")
            or not value.isprintable() or Path(value).name != value):
        raise SystemExit(f"{flag} {value!r} must be a plain file name (letters, digits, '-', '_'; "
                         f"no folder, no '..', not hidden): the files go into the output folder")
    return value


def check_folder(out: Path, what: str) -> Path:
    """SystemExit unless ``out`` is, or can be made, a folder this process can write in (it is
    created, and a probe file written and removed)."""
    out = Path(out)
    if out.is_symlink() and not out.exists():
        raise SystemExit(f"{what} {out} is a broken symbolic link")
    if out.exists() and not out.is_dir():
        raise SystemExit(f"{what} {out} exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as e:
        raise SystemExit(f"cannot write to {what} {out}: {e.strerror or e}") from None
    return out


def check_file(path: Path, what: str) -> Path:
    """SystemExit unless a file can be written at ``path``: its folder is writable and the name is
    not a folder (or a broken link)."""
    path = Path(path)
    if path.is_dir():
        raise SystemExit(f"{what} {path} is a folder, not a file name")
    if path.is_symlink() and not path.exists():
        raise SystemExit(f"{what} {path} is a broken symbolic link")
    check_folder(path.parent, f"the folder of {what}")
    return path


class AtomicFiles:
    """Files written under temporary names beside their targets and renamed in one go on
    ``commit``; leaving the ``with`` block without a commit removes every temporary file.

        with AtomicFiles() as files:
            write(files.tmp(out / "a.onnx"))
            files.commit()
    """

    def __init__(self):
        self._pending: list[tuple[Path, Path]] = []

    def tmp(self, target: Path) -> Path:
        target = Path(target)
        if target.is_dir():
            raise SystemExit(f"{target} is a folder, not a file name")
        t = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        self._pending.append((t, target))
        return t

    def commit(self) -> list[Path]:
        for t, target in self._pending:
            os.replace(t, target)
        done = [target for _, target in self._pending]
        self._pending = []
        return done

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for t, _ in self._pending:
            try:
                t.unlink()
            except FileNotFoundError:
                pass
        self._pending = []
        return False

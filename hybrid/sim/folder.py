"""The check of an output folder before anything is written into it: one rule for every command that writes one.

A folder given as ``--out`` must be new (with an existing parent) or hold
nothing but the files its own command writes; a folder of other files is
refused with a located message, never reused or replaced.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from automata.errors import HybridctlError

__all__ = ["check_output_folder"]


def check_output_folder(out: str | os.PathLike, *, own: Callable[[Path], bool], whose: str, doing: str,
                        error: type[HybridctlError] = HybridctlError, where: str = "--out") -> Path:
    """The absolute path of the output folder ``out``, checked before a run writes anything.

    Parameters
    ----------
    out : str or path
        The folder as the user gave it.
    own : callable
        Whether an entry of an existing folder is one the command itself writes.
    whose : str
        Who writes the folder, for messages (``"a simulation's"``).
    doing : str
        What the command would do to a folder of other files (``"replacing"``), for messages.
    error : type
        The located error to raise (its ``where`` is ``where``).

    Raises
    ------
    HybridctlError
        ``error``: an empty name, the root directory, a missing parent, a file, or a folder
        holding entries that are not ``own``.
    """
    text = os.fspath(out)
    if not text:
        raise error("expected a directory name, found an empty one", where=where)
    target = Path(os.path.abspath(text))  # "." and ".." resolved, symbolic links kept
    if not target.name:
        raise error("found the root directory; expected a new directory to write into", where=where)
    if not target.parent.is_dir():
        raise error(f"found no parent directory of the output {text!r}; expected an existing directory to "
                    "create it in", where=where)
    if target.exists() and not target.is_dir():
        raise error(f"found {text!r}, which is not a directory; expected a directory or a new name", where=where)
    if target.is_dir():
        others = sorted(p.name for p in target.iterdir() if not own(p))
        if others:
            raise error(f"found files in {text!r} that are not {whose} output "
                        f"({', '.join(others[:3])}{', ...' if len(others) > 3 else ''}); expected an empty "
                        f"folder or {whose} own (not {doing} it)", where=where)
    return target

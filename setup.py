"""Build of hybridctl: the package metadata is in pyproject.toml; this file adds the compiled tick path.

The modules listed in ``[tool.hybridctl.compiled]`` of pyproject.toml are compiled with Cython from
the same Python sources (no second implementation: the ``.py`` files stay the one definition, Cython
keeps Python's semantics, ``annotation_typing`` off so annotations change nothing at run time). The
C compiler runs with ``-ffp-contract=off``, so no multiply-add is fused and every float operation
rounds as CPython's does: the compiled loop's traces are bit for bit the interpreted loop's
(``tests/test_compiled.py`` checks the installed build against the stored trace digests).

``automata/_kernels.pyx`` is compiled too: the kernels of the functions the tick path generates at run
time (``automata/kernels.py``), written from their formula statements by ``python -m tools.kernels
--write``, their float locals C doubles, compiled with ``-fno-builtin`` as well (the C compiler may not
replace a libm call by its own arithmetic); ``tests/test_compiled.py`` checks each against its
generated Python function bit for bit.

Pure Python instead, with the same behaviour:

* ``HYBRIDCTL_PURE=1`` at install time;
* an editable install (``pip install -e .``), so that an edited source takes effect at once;
* no Cython (a build without isolation and without Cython), or a module that fails to compile
  (no C compiler): the build goes on without it and says so.
"""

from __future__ import annotations

import os
import sys
import tomllib
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
#: The compiled kernels of the generated functions (written by ``python -m tools.kernels --write``; only
#: a compiled install has them, automata/kernels.py).
KERNELS = "automata/_kernels.pyx"
KERNELS_MODULE = "automata._kernels"


def tick_path() -> list[str]:
    """The source files to compile, from pyproject.toml."""
    with open(ROOT / "pyproject.toml", "rb") as f:
        return list(tomllib.load(f)["tool"]["hybridctl"]["compiled"]["modules"])


class TickPathBuild(build_ext):
    """``build_ext`` that translates the tick path with Cython when it builds, and leaves an editable
    install or an in-place build pure Python (the sources are what runs there: a compiled module
    beside its source would hide an edit)."""

    def _skipped(self) -> bool:
        return bool(getattr(self, "editable_mode", False) or self.inplace)

    def run(self) -> None:
        if self._skipped():
            print("hybridctl: editable or in-place build, the tick path stays pure Python (an edit takes effect)",
                  file=sys.stderr)
            return
        self.extensions = [module for module in self.extensions if _translate(module, self.build_temp)]
        super().run()

    def get_outputs(self) -> list[str]:
        return [] if self._skipped() else super().get_outputs()

    def get_output_mapping(self) -> dict[str, str]:
        return {} if self._skipped() else super().get_output_mapping()


def _translate(module: Extension, build_temp: str) -> bool:
    """Translate ``module``'s source to C in place (False when Cython cannot: that module stays Python)."""
    from Cython.Build import cythonize
    from Cython.Compiler.Errors import CompileError

    try:
        (out,) = cythonize([module.sources[0]], quiet=True,
                           build_dir=str(Path(build_temp) / "cython"),
                           compiler_directives={"language_level": 3, "binding": True, "annotation_typing": False})
    except CompileError as error:
        print(f"hybridctl: {module.sources[0]} stays pure Python (Cython: {error})", file=sys.stderr)
        return False
    module.sources = out.sources
    module.optional = True                                      # no C compiler: that module stays Python
    if os.name == "posix":
        module.extra_compile_args = ["-ffp-contract=off"]          # Python's own -O level stays
        if module.name == KERNELS_MODULE:       # libm called as Python calls it: no pow(x, 2) -> x * x,
            module.extra_compile_args.append("-fno-builtin")         # no sin + cos -> sincos
    return True


def extensions() -> list[Extension]:
    """The tick path as extensions (translated by :class:`TickPathBuild`), or none: pure Python when
    asked or when Cython is missing."""
    if os.environ.get("HYBRIDCTL_PURE"):
        return []
    try:
        import Cython  # noqa: F401  (only whether it is there)
    except ImportError:
        print("hybridctl: Cython not found, the tick path stays pure Python", file=sys.stderr)
        return []
    return [Extension(source[:-3].replace("/", "."), [source]) for source in tick_path()] + [
        Extension(KERNELS_MODULE, [KERNELS])]


setup(ext_modules=extensions(), cmdclass={"build_ext": TickPathBuild},
      options={"build_ext": {"parallel": os.cpu_count() or 1}})

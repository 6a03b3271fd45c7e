"""Safe YAML loading that remembers where every value stands.

The text is composed into YAML nodes (never constructed by PyYAML), then
turned into plain Python objects here: ``dict`` (string keys), ``list``,
``str``, ``int``, ``float``, ``bool`` and ``None``. On the way the line of
every YAML path is recorded (``modes.q1.design.poles -> 42``), so that later
checks can say ``file:line: path``.

The scalar rules follow the YAML 1.2 core schema, not YAML 1.1: only
``true``/``false`` are booleans (``off``, ``no``, ``yes`` stay strings),
``1e3`` is a float. Refused, each with a located message: files above a size
limit, documents that expand to too many nodes (alias bombs) or nest too
deeply, non-finite numbers (``.nan``, ``.inf``, ``1e999``), duplicate keys,
non-scalar keys, tags outside the core schema, malformed YAML.
"""

from __future__ import annotations

import math
import os
import re
import stat
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from automata.errors import SpecError
from automata.model import Located

__all__ = ["Document", "load_yaml", "read_file", "decode", "MAX_BYTES", "MAX_NODES", "MAX_DEPTH"]

MAX_BYTES = 1 << 20
MAX_NODES = 100_000
MAX_DEPTH = 64

_TAG = "tag:yaml.org,2002:"
_LARGEST_INT = int(1.7976931348623157e308)   # every integer a float can hold; larger ones are refused


class _CoreResolver(yaml.resolver.BaseResolver):
    """Implicit tags of the YAML 1.2 core schema."""

    yaml_implicit_resolvers: dict = {}


_CORE_RULES = (
    ("null", r"^(?:~|null|Null|NULL|)$", list("~nN") + [""]),
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", list("-+0123456789")),
    ("float", r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
              r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", list("-+0123456789.")),
)
for _name, _pattern, _first in _CORE_RULES:
    _CoreResolver.add_implicit_resolver(_TAG + _name, re.compile(_pattern), _first)

try:  # libyaml's parser and composer (PyYAML does not export it at the top level)
    from yaml._yaml import CParser as _Parser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    _LIBYAML = False
else:
    _LIBYAML = True
if _LIBYAML:
    class _Composer(_Parser, _CoreResolver):
        def __init__(self, stream: str) -> None:
            _Parser.__init__(self, stream)
            _CoreResolver.__init__(self)
else:  # pragma: no cover - PyYAML built without libyaml
    class _Composer(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser,  # type: ignore[no-redef]  # the pure-Python twin of the libyaml class above
                    yaml.composer.Composer, _CoreResolver):
        def __init__(self, stream: str) -> None:
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            yaml.composer.Composer.__init__(self)
            _CoreResolver.__init__(self)


@dataclass(frozen=True)
class Document(Located):
    """A loaded YAML document.

    Parameters
    ----------
    data : object
        Plain Python objects (dict, list, str, int, float, bool, None).
    source : str
        File path, or ``<string>``.
    lines : mapping of str to int
        YAML path (``modes.q1``, ``transitions[3].guard``) to its 1-based line.
    """

    data: Any
    source: str
    lines: Mapping[str, int] = field(default_factory=dict, repr=False)


def read_file(path: str | Path, *, what: str, max_bytes: int = MAX_BYTES) -> str:
    """The UTF-8 text of the regular file ``path``, read with a bounded amount of work.

    The file is checked with :func:`os.stat` before it is opened (only regular
    files are read: a FIFO without a writer, a device such as ``/dev/zero``, a
    directory are refused), opened with ``O_NONBLOCK``, and at most
    ``max_bytes + 1`` bytes are read, so a file that grows while it is read is
    refused too.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file holds, for the messages (``"spec"``, ``"trajectory"``, ``"wheel-set"``).
    max_bytes : int
        The size limit (default :data:`MAX_BYTES`).

    Raises
    ------
    SpecError
        Located at the path: no such file, not a regular file, not readable (no
        permission, a name too long), too large, not UTF-8 (located by line and column).
    """
    where = str(path)
    try:
        if "\0" in where:
            raise SpecError(f"cannot read the {what}: found a NUL character in the file name; "
                            "expected a path without one", where=repr(where))
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            kind = _FILE_KINDS.get(stat.S_IFMT(info.st_mode), "not a regular file")
            raise SpecError(f"cannot read the {what}: found {kind}; expected a regular file", where=where)
        if info.st_size > max_bytes:
            raise SpecError(f"file too large: found {info.st_size} bytes, the limit is {max_bytes}", where=where)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
        with os.fdopen(fd, "rb") as handle:
            if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):   # replaced since the stat
                raise SpecError(f"cannot read the {what}: found not a regular file; expected a regular file",
                                where=where)
            data = handle.read(max_bytes + 1)
    except FileNotFoundError:
        raise SpecError(f"no such {what} file: found nothing at this path; expected an existing file",
                        where=_short(where)) from None
    except OSError as exc:
        raise SpecError(f"cannot read the {what}: found {exc.strerror or exc}; expected a readable file",
                        where=_short(where)) from None
    if len(data) > max_bytes:
        raise SpecError(f"file too large: found more than {max_bytes} bytes, the limit is {max_bytes}",
                        where=where)
    return decode(data, where)


_FILE_KINDS = {stat.S_IFDIR: "a directory", stat.S_IFIFO: "a FIFO (named pipe)", stat.S_IFCHR: "a character device",
               stat.S_IFBLK: "a block device", stat.S_IFSOCK: "a socket"}


def _short(where: str) -> str:
    """A path for a message: very long names are shortened in the middle."""
    return where if len(where) <= 120 else f"{where[:60]}...({len(where)} characters)...{where[-40:]}"


def decode(data: bytes, source: str) -> str:
    """UTF-8 text of ``data``; invalid bytes are located by line and column.

    Raises
    ------
    SpecError
        ``source:line:column``, the offending bytes found, UTF-8 expected.
    """
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = data[:exc.start]
        line = before.count(b"\n") + 1
        column = len(before) - (before.rfind(b"\n") + 1) + 1
        found = data[exc.start:exc.end]
        raise SpecError(f"not UTF-8 text: found the byte(s) {found.hex(' ')} at column {column} "
                        f"({exc.reason}); expected UTF-8", where=f"{source}:{line}") from None


def load_yaml(text: str, *, source: str = "<string>", max_bytes: int = MAX_BYTES,
              max_nodes: int = MAX_NODES, max_depth: int = MAX_DEPTH) -> Document:
    """Load one YAML document safely, recording the line of every path.

    Parameters
    ----------
    text : str
        The YAML text.
    source : str
        Named in error messages.
    max_bytes, max_nodes, max_depth : int
        Size of the text in UTF-8 bytes; nodes after alias expansion;
        nesting depth. Larger documents are refused.

    Returns
    -------
    Document

    Raises
    ------
    SpecError
        For any of the refusals listed in the module docstring.

    Examples
    --------
    >>> doc = load_yaml("mode: off\\nx: [1, 2.5]\\n")
    >>> doc.data, doc.lines["x[1]"]
    ({'mode': 'off', 'x': [1, 2.5]}, 2)
    """
    size = len(text.encode("utf-8", errors="replace"))
    if size > max_bytes:
        raise SpecError(f"file too large: found {size} bytes, the limit is {max_bytes}", where=source)
    _check_characters(text, source)
    composer = _Composer(text)
    try:
        node = composer.get_single_node()
    except yaml.reader.ReaderError as exc:  # pragma: no cover - _check_characters finds these first
        raise SpecError(f"malformed YAML: found the character {exc.character!r}; expected printable text",
                        where=source) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = exc.problem or exc.context or "cannot parse"
        raise SpecError(f"malformed YAML: found {problem}; expected YAML text", where=f"{source}{line}") from None
    except yaml.YAMLError as exc:  # the C reader's ReaderError carries no mark
        raise SpecError(f"malformed YAML: found {exc}; expected YAML text", where=source) from None
    except RecursionError:
        raise SpecError("malformed YAML: found nesting too deep to read; expected fewer levels", where=source) from None
    finally:
        composer.dispose()
    builder = _Builder(source, max_nodes, max_depth)
    data = None if node is None else builder.build(node, "", 0)
    return Document(data, source, builder.lines)


# What YAML 1.1/1.2 accept in a stream: tab, line breaks, printable ASCII, NEL, and
# printable Unicode outside the surrogates and the two non-characters.
_NON_PRINTABLE = re.compile("[^\x09\x0A\x0D\x20-\x7E\x85\xA0-\uD7FF\uE000-\uFFFD\U00010000-\U0010FFFF]")


def _check_characters(text: str, source: str) -> None:
    """Refuse characters YAML does not allow, located ``source:line:column``."""
    bad = _NON_PRINTABLE.search(text)
    if bad is None:
        return
    before = text[:bad.start()]
    line = before.count("\n") + 1
    column = bad.start() - (before.rfind("\n") + 1) + 1
    code = ord(bad.group())
    name = "a NUL byte" if code == 0 else f"the control character U+{code:04X}"
    raise SpecError(f"column {column}: found {name}; expected printable text (YAML allows tab, "
                    "line breaks and printable characters)", where=f"{source}:{line}")


class _Builder:
    """Turns composed nodes into plain objects, counting nodes and recording lines."""

    def __init__(self, source: str, max_nodes: int, max_depth: int) -> None:
        self.source = source
        self.max_nodes = max_nodes
        self.max_depth = max_depth
        self.count = 0
        self.lines: dict[str, int] = {}
        self.open: set[int] = set()

    def fail(self, message: str, node: yaml.Node, path: str) -> SpecError:
        located = f"{self.source}:{node.start_mark.line + 1}"
        return SpecError(message, where=f"{located}: {path}" if path else located)

    def build(self, node: yaml.Node, path: str, depth: int) -> Any:
        self.count += 1
        if self.count > self.max_nodes:
            raise self.fail(f"found a document that expands to more than {self.max_nodes} nodes "
                            "(an alias bomb?); the limit is {self.max_nodes}", node, path)
        if depth > self.max_depth:
            raise self.fail(f"found nesting deeper than {self.max_depth} levels; the limit is {self.max_depth}", node,
                            path)
        if path:
            self.lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        if id(node) in self.open:
            raise self.fail("found a recursive alias (a collection contains itself); expected a tree", node, path)
        self.open.add(id(node))
        if isinstance(node, yaml.MappingNode):
            self.check_tag(node, path, "map")
            out: Any = self.mapping(node, path, depth)
        else:
            self.check_tag(node, path, "seq")
            out = [self.build(item, f"{path}[{i}]", depth + 1) for i, item in enumerate(node.value)]
        self.open.discard(id(node))
        return out

    def check_tag(self, node: yaml.Node, path: str, *allowed: str) -> None:
        if node.tag not in {_TAG + name for name in allowed}:
            raise self.fail(f"found the tag {node.tag!r}; expected plain YAML", node, path)

    def mapping(self, node: yaml.MappingNode, path: str, depth: int) -> dict[str, Any]:
        out: dict[str, Any] = {}
        first: dict[str, int] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise self.fail("found a "
                                f"{'mapping' if isinstance(key_node, yaml.MappingNode) else 'list'} as a mapping key; "
                                "expected a plain scalar",
                                key_node, path)
            self.check_tag(key_node, path, "str", "int", "float", "bool", "null")
            key = str(key_node.value)
            child = f"{path}.{key}" if path else key
            line = key_node.start_mark.line + 1
            if key in first:
                raise self.fail(f"found the key {key!r} twice (first at line {first[key]}); expected each key "
                                "once in a mapping", key_node, child)
            first[key] = line
            self.lines[child] = line
            out[key] = self.build(value_node, child, depth + 1)
        return out

    def scalar(self, node: yaml.ScalarNode, path: str) -> Any:
        kind = node.tag[len(_TAG):] if node.tag.startswith(_TAG) else None
        text = node.value
        if kind == "str":
            return text
        if kind == "null":
            if not re.fullmatch(r"~|null|Null|NULL|", text):
                raise self.fail(f"found {text!r}; expected null or ~", node, path)
            return None
        if kind == "bool":
            if text not in ("true", "True", "TRUE", "false", "False", "FALSE"):
                raise self.fail(f"found {text!r}; expected true or false", node, path)
            return text.lower() == "true"
        if kind == "int":
            try:
                value = int(text, 0) if text.startswith(("0o", "0x")) else int(text, 10)
            except ValueError:
                raise self.fail(f"found {text!r}; expected an integer", node, path) from None
            if abs(value) > _LARGEST_INT:
                raise self.fail(f"found an integer of {len(str(abs(value)))} digits, which overflows a float; "
                                "expected a finite number", node, path)
            return value
        if kind == "float":
            lowered = text.lower().lstrip("+-")
            if lowered in (".inf", ".nan"):
                raise self.fail(f"found the non-finite number {text!r}; expected a finite number", node, path)
            try:
                number = float(text)
            except ValueError:
                raise self.fail(f"found {text!r}; expected a number", node, path) from None
            if not math.isfinite(number):
                raise self.fail(f"found {text!r}, which overflows a float; "
                                "expected a finite number", node, path)
            return number
        raise self.fail(f"found the tag {node.tag!r}; expected plain YAML", node, path)

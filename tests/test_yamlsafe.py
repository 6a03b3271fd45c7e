"""Safe YAML loading: core-schema scalars, recorded lines, and every refusal."""

from __future__ import annotations

import pytest

from automata.errors import SpecError
from automata.yamlsafe import MAX_BYTES, load_yaml, read_file

ROOT_SPEC = "specs/field_robot.yaml"


def test_core_schema_scalars():
    doc = load_yaml("a: off\nb: no\nc: yes\nd: true\ne: False\nf: 1e3\ng: 0x1f\nh: 0o17\n"
                    "i: ~\nj: null\nk: '1'\nl: -2\nm: .5\nn: on\n")
    assert doc.data == {"a": "off", "b": "no", "c": "yes", "d": True, "e": False, "f": 1000.0,
                        "g": 31, "h": 15, "i": None, "j": None, "k": "1", "l": -2, "m": 0.5, "n": "on"}
    assert isinstance(doc.data["l"], int) and isinstance(doc.data["f"], float)


def test_keys_stay_strings():
    assert load_yaml("off: 1\n1: 2\ntrue: 3\n").data == {"off": 1, "1": 2, "true": 3}


def test_lines_of_paths():
    doc = load_yaml("top:\n  list:\n    - 1\n    - {x: 2}\n  other: 3\n")
    assert doc.lines["top"] == 1
    assert doc.lines["top.list"] == 2
    assert doc.lines["top.list[0]"] == 3
    assert doc.lines["top.list[1].x"] == 4
    assert doc.lines["top.other"] == 5
    assert doc.where("top.list[1].x") == "<string>:4: top.list[1].x"
    assert doc.where("top.list[7]") == "<string>:2: top.list[7]"


def test_aliases_expand_to_copies():
    doc = load_yaml("a: &x [1, 2]\nb: *x\n")
    assert doc.data == {"a": [1, 2], "b": [1, 2]}
    assert doc.data["a"] is not doc.data["b"]


def test_default_spec_lines_match_the_file():
    with open(ROOT_SPEC, encoding="utf-8") as handle:
        text = handle.read()
    doc = load_yaml(text, source=ROOT_SPEC)
    lines = text.splitlines()
    assert lines[doc.lines["initial"] - 1].startswith("initial:")
    assert "source: q1, target: q2" in lines[doc.lines["transitions[5]"] - 1]
    assert lines[doc.lines["modes.q1.design"] - 1].strip().startswith("design:")


def _bomb(levels: int) -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        refs = ", ".join([f"*a{i - 1}"] * 10)
        lines.append(f"a{i}: &a{i} [{refs}]")
    return "\n".join(lines) + "\n"


BAD = [
    # (text, expected line, message fragment)
    ("a: .nan\n", 1, "non-finite number '.nan'"),
    ("a: 1\nb: -.inf\n", 2, "non-finite number '-.inf'"),
    ("a: 1e999\n", 1, "overflows a float"),
    ("a: [1,\n", 2, "malformed YAML"),
    ("a: 1\n  b: 2\n", 2, "malformed YAML"),
    ("a: 1\nb: 2\na: 3\n", 3, "found the key 'a' twice (first at line 1)"),
    ("a: !!python/object:os.system x\n", 1, "found the tag 'tag:yaml.org,2002:python/object:os.system'; expected "
                                            "plain YAML"),
    ("a: !custom 1\n", 1, "found the tag '!custom'; expected plain YAML"),
    ("a: !!int abc\n", 1, "found 'abc'; expected an integer"),
    ("a: !!float abc\n", 1, "found 'abc'; expected a number"),
    ("a: !!bool yes\n", 1, "found 'yes'; expected true or false"),
    ("a: !!null x\n", 1, "found 'x'; expected null or ~"),
    ("? [1]\n: 2\n", 1, "found a list as a mapping key; expected a plain scalar"),
    ("a: &a [*a]\n", 1, "recursive alias"),
    ("a: 1\n---\nb: 2\n", 2, "malformed YAML"),
    ("a: " + "[" * 80 + "]" * 80 + "\n", 1, "found nesting deeper than 64 levels; the limit is 64"),
    (_bomb(9), 1, "more than 100000 nodes"),  # located at the expanded node
]


@pytest.mark.parametrize("text, line, fragment", BAD, ids=[b[2][:30] for b in BAD])
def test_refusals_are_located(text, line, fragment):
    with pytest.raises(SpecError) as info:
        load_yaml(text, source="bad.yaml")
    message = str(info.value)
    assert message.startswith(f"bad.yaml:{line}")
    assert fragment in message.splitlines()[0]


def test_too_large_is_refused_before_parsing():
    with pytest.raises(SpecError, match=r"file too large: found 2001 bytes, the limit is 2000"):
        load_yaml("#" * 2001, source="big.yaml", max_bytes=2000)


def test_very_deep_nesting_does_not_crash():
    with pytest.raises(SpecError, match="malformed YAML|nested"):
        load_yaml("[" * 200_000, source="deep.yaml")


def test_empty_document_is_none():
    assert load_yaml("").data is None
    assert load_yaml("# only a comment\n").data is None


@pytest.mark.parametrize(("make", "message"), [
    (lambda d: d / "missing.yaml", "no such wheel-set file: found nothing at this path; expected an existing file"),
    (lambda d: d, "cannot read the wheel-set: found a directory; expected a regular file"),
    (lambda d: _write(d / "big.yaml", b"#" * (MAX_BYTES + 1)), f"file too large: found {MAX_BYTES + 1} bytes, the "
                                                               f"limit is {MAX_BYTES}"),
])
def test_read_file_refusals_name_the_file(tmp_path, make, message):
    path = make(tmp_path)
    with pytest.raises(SpecError) as info:
        read_file(path, what="wheel-set")
    assert info.value.where == str(path)
    assert str(info.value) == f"{path}: {message}"


def test_read_file_refuses_a_name_with_a_nul_byte():
    with pytest.raises(SpecError) as info:
        read_file("a\x00b.yaml", what="spec")
    assert str(info.value) == ("'a\\x00b.yaml': cannot read the spec: found a NUL character in the file name; "
                               "expected a path without one")


def test_read_file_reads_utf8_text(tmp_path):
    path = _write(tmp_path / "ok.yaml", "name: café\n".encode())
    assert read_file(str(path), what="spec") == "name: café\n"


def _write(path, data: bytes):
    path.write_bytes(data)
    return path


def test_invalid_utf8_is_located_by_line_and_column(tmp_path):
    path = _write(tmp_path / "latin.yaml", "a: 1\nname: caf\xe9\n".encode("latin-1"))
    with pytest.raises(SpecError) as info:
        read_file(path, what="spec")
    assert str(info.value) == (f"{path}:2: not UTF-8 text: found the byte(s) e9 at column 10 "
                               "(invalid continuation byte); expected UTF-8")


@pytest.mark.parametrize(("text", "line", "column", "found"), [
    ("a: 1\nb: x\x00y\n", 2, 5, "a NUL byte"),
    ("a: \x07\n", 1, 4, "the control character U+0007"),
    ("a: 1\n\n  \x1b[2J\n", 3, 3, "the control character U+001B"),
])
def test_control_characters_are_located(text, line, column, found):
    with pytest.raises(SpecError) as info:
        load_yaml(text, source="f.yaml")
    assert str(info.value) == (f"f.yaml:{line}: column {column}: found {found}; expected printable text "
                               "(YAML allows tab, line breaks and printable characters)")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_devices_are_refused_without_reading(device):
    with pytest.raises(SpecError) as info:
        read_file(device, what="spec")
    assert str(info.value) == f"{device}: cannot read the spec: found a character device; expected a regular file"


def test_a_fifo_without_a_writer_does_not_block(tmp_path):
    import os

    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(SpecError, match=r"pipe\.yaml: cannot read the trajectory: found a FIFO \(named pipe\); "
                                        r"expected a regular file$"):
        read_file(fifo, what="trajectory")


def test_a_name_too_long_is_a_located_error(tmp_path):
    path = tmp_path / ("x" * 300 + ".yaml")
    with pytest.raises(SpecError,
                       match=r"cannot read the spec: found File name too long; expected a readable file$") as info:
        read_file(path, what="spec")
    assert "(308 characters)" not in str(info.value) and "characters)..." in str(info.value)


def test_reading_stops_after_the_limit(tmp_path):
    path = _write(tmp_path / "big.yaml", b"#" * 101)
    with pytest.raises(SpecError, match="file too large: found 101 bytes, the limit is 100"):
        read_file(path, what="spec", max_bytes=100)

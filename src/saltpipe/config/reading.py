"""A config file read as Snakemake reads it (UTF-8; JSON, else YAML; yte templating when the
file's top level says `__use_yte__: true`), with every way that can fail said in one line
that names the file, the line and the column where there is one, and the offending text:

- the file missing, a directory or unreadable;
- a byte that is not UTF-8 (its line and column);
- a YAML syntax error (PyYAML's mark; its marks count from 0, these from 1), a control
  character, a non-breaking or other Unicode space in an indentation (YAML takes it for
  text: a key that is not the one meant);
- a key given twice in one mapping (PyYAML, and so Snakemake, silently keeps the last:
  a second `dc:` section throws the first away);
- an empty file, one of comments only, a top level that is not a mapping of keys;
- a yte expression that fails (the key it is under, and that key's line).

Every failure is a ConfigError; nothing here validates values (saltpipe.config.validate).
"""
from __future__ import annotations

import json
from pathlib import Path

import yaml

from .settings import ConfigError

#: characters that look like a space but are text to YAML (str.isspace() knows most)
_FAKE_SPACES = {"\u200b": "zero-width space", "\ufeff": "byte order mark"}
_SPACE_NAMES = {"\u00a0": "non-breaking space", "\u2007": "figure space",
                "\u202f": "narrow non-breaking space", "\u3000": "ideographic space"}


class _Duplicate(yaml.MarkedYAMLError):
    """A key given twice in one mapping (raised while the document is built)."""


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader that refuses a key given twice in one mapping, naming both
    lines (a merge key `<<: *anchor` may still be overridden: that is what it is for)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.setdefault(key, key_node)
                except TypeError:       # an unhashable key: PyYAML's own error below
                    continue
                if first is not key_node:
                    a, b = first.start_mark, key_node.start_mark
                    where = (f"at line {a.line + 1} and line {b.line + 1}" if a.line != b.line
                             else f"on line {a.line + 1} (columns {a.column + 1} and "
                                  f"{b.column + 1})")
                    raise _Duplicate(None, None, f"the key {key!r} appears twice in one "
                                     f"mapping, {where} (YAML would keep the second silently)",
                                     b)
        return super().construct_mapping(node, deep=deep)


def _raw_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise ConfigError(f"{path}: cannot be read (no such file)") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: cannot be read (a directory, not a config file)") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot be read ({err.strerror})") from None


def _quoted_line(text: str, line: int, column: int) -> str:
    """The text of line `line` (from 1) and a caret under `column` (from 1)."""
    lines = text.splitlines()
    if not 1 <= line <= len(lines):
        return ""
    shown = lines[line - 1].replace("\t", " ")
    return f"\n    {shown}\n    {' ' * (column - 1)}^"


def _decoded(path: Path, data: bytes) -> str:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        start = err.start
        line = data.count(b"\n", 0, start) + 1
        column = start - (data.rfind(b"\n", 0, start) + 1) + 1
        shown = data.decode("utf-8", errors="replace")
        raise ConfigError(
            f"{path}:{line}:{column}: byte 0x{data[start]:02x} is not UTF-8 (config files are "
            "read as UTF-8, as Snakemake reads them: save the file as UTF-8)"
            + _quoted_line(shown, line, column)) from None
    return text[1:] if text.startswith("\ufeff") else text


def _indentation_problem(path: Path, text: str) -> None:
    """A character in a line's indentation that looks like a space and is not one."""
    for number, line in enumerate(text.splitlines(), 1):
        for column, char in enumerate(line, 1):
            if char in " \t":
                continue
            name = _FAKE_SPACES.get(char) or (
                _SPACE_NAMES.get(char, f"Unicode space U+{ord(char):04X}")
                if char.isspace() else None)
            if name is not None:
                raise ConfigError(
                    f"{path}:{number}:{column}: a {name} (U+{ord(char):04X}) in the "
                    "indentation: YAML indents with spaces only and reads it as part of the "
                    "key" + _quoted_line(text, number, column))
            break


def _yaml_problem(path: Path, text: str, err: yaml.YAMLError) -> ConfigError:
    if isinstance(err, yaml.reader.ReaderError):
        before = text[:err.position]
        line, column = before.count("\n") + 1, err.position - (before.rfind("\n") + 1) + 1
        return ConfigError(f"{path}:{line}:{column}: not valid YAML: the control character "
                           f"U+{err.character:04X} (write it as an escape in a double-quoted "
                           "string, or remove it)" + _quoted_line(text, line, column))
    mark = getattr(err, "problem_mark", None)
    problem = getattr(err, "problem", None) or str(err)
    context = getattr(err, "context", None)
    context_mark = getattr(err, "context_mark", None)
    if context and context_mark is not None and (mark is None or context_mark.line != mark.line):
        context += f" at line {context_mark.line + 1}"
    detail = f"{problem}" + (f" ({context})" if context else "")
    if isinstance(err, _Duplicate):
        detail = problem
    if mark is None:
        return ConfigError(f"{path}: not valid YAML: {detail}")
    line, column = mark.line + 1, mark.column + 1
    return ConfigError(f"{path}:{line}:{column}: "
                       + ("" if isinstance(err, _Duplicate) else "not valid YAML: ")
                       + detail + _quoted_line(text, line, column))


def _json_document(path: Path, text: str):
    """The document if the file is JSON (Snakemake tries JSON first), else None."""
    def pairs(items):
        keys = [k for k, _ in items]
        twice = sorted({k for k in keys if keys.count(k) > 1})
        if twice:
            raise ConfigError(f"{path}: the key {twice[0]!r} appears twice in one JSON object "
                              "(JSON would keep the second silently)")
        return dict(items)

    try:
        return json.loads(text, object_pairs_hook=pairs)
    except ValueError:
        return None


def _yaml_document(path: Path, text: str):
    """(the document, its root node) of a YAML text."""
    try:
        loader = _Loader(text)      # (its reader checks every character first)
        try:
            node = loader.get_single_node()
            return (None if node is None else loader.construct_document(node)), node
        finally:
            loader.dispose()
    except yaml.YAMLError as err:
        raise _yaml_problem(path, text, err) from None


def _node_at(node, section: list[str]):
    """The deepest node along a yte section path (keys, list indices as text)."""
    for part in section:
        if isinstance(node, yaml.MappingNode):
            match = [v for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == part]
            if not match:
                break
            node = match[0]
        elif isinstance(node, yaml.SequenceNode) and part.isdigit() and int(part) < len(node.value):
            node = node.value[int(part)]
        else:
            break
    return node


def _yte_document(path: Path, text: str, node):
    """The document rendered by yte as Snakemake renders it (yte.process_yaml)."""
    import yte

    try:
        return yte.process_yaml(text, require_use_yte=True)
    except Exception as err:   # pylint: disable=broad-except
        # (yte evaluates Python: any error of an expression)
        message = str(err)
        section = []
        head = "Error processing template in section /"
        if message.startswith(head):
            where, _, message = message[len(head):].partition(": ")
            section = [p for p in where.split("/") if p]
        elif message.startswith("Error processing template at top level: "):
            message = message.partition(": ")[2]
        found = _node_at(node, section)
        line, column = found.start_mark.line + 1, found.start_mark.column + 1
        key = ".".join(section) or "<top level>"
        raise ConfigError(f"{path}:{line}:{column}: the yte template failed at {key}: "
                          f"{message or type(err).__name__}"
                          + _quoted_line(text, line, column)) from None


def read_yaml(path):
    """The document of a config file, read as Snakemake reads it: UTF-8, JSON if it is JSON,
    else YAML, rendered by yte when its top level has `__use_yte__: true` (the key itself
    removed, as Snakemake does). ConfigError, naming the file and, where there is one, the
    line and the column, for every problem above (a key given twice included)."""
    path = Path(path)
    text = _decoded(path, _raw_bytes(path))
    document = _json_document(path, text)
    if document is not None:
        return document
    _indentation_problem(path, text)
    document, node = _yaml_document(path, text)
    if isinstance(document, dict) and "__use_yte__" in document:
        if document.pop("__use_yte__"):
            document = _yte_document(path, text, node)
    return document


def read_config_file(path) -> dict:
    """read_yaml's document, which must be a mapping of keys (ConfigError for an empty
    file, one of comments only, a list or a single value)."""
    path = Path(path)
    document = read_yaml(path)
    if isinstance(document, dict):
        return document
    if document is None:
        text = path.read_text(encoding="utf-8-sig")
        what = "is empty" if not text.strip() else "holds only comments"
        raise ConfigError(f"{path}: {what}: a config is a mapping of keys (sections such as "
                          "cases:, dc:, figures:)")
    kind = "a list" if isinstance(document, list) else f"the single value {document!r}"
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    line = next((i for i, text in enumerate(lines, 1)
                 if text.strip() and not text.lstrip().startswith(("#", "---", "%"))), 1)
    raise ConfigError(f"{path}:{line}:1: the top level is {kind}; a config is a mapping of "
                      "keys (sections such as cases:, dc:, figures:)")

"""Reading YAML input files strictly and safely (scenario files, and any later input file).

PyYAML's ``SafeLoader`` reads YAML 1.1, whose quirks pass silently: a duplicate key keeps the
last value, ``027`` is octal 23, ``1:00`` is sexagesimal 60, ``1e3`` is a string. And nested
aliases used as a value (a "billion laughs" file) expand exponentially once anything walks
the result. ``StrictLoader`` fixes each:

* a duplicate key in a mapping is an error naming the key and its line;
* ints and floats resolve as in YAML 1.2's core schema: ``027`` is 27, ``0o27`` is 23,
  ``0x1f`` is 31, ``1e3`` and ``1.5e-3`` are floats, ``1:00`` and ``1_000`` are text;
* the document's expanded size (every alias counted as a copy) is bounded by
  ``MAX_EXPANDED_NODES``, checked on the node graph before anything is constructed.

``load_yaml_file`` reads at most ``MAX_FILE_BYTES`` from a regular file (a FIFO or a device
such as /dev/zero is refused, not read).
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

import yaml

from cranedrake.params import excerpt

#: A scenario or study file is a few kilobytes; a megabyte is far beyond any real one.
MAX_FILE_BYTES = 1 << 20
#: Nodes of the document with every alias expanded: a real file has hundreds.
MAX_EXPANDED_NODES = 100_000


class StrictYamlError(ValueError):
    """The file is not YAML this project accepts; the message says where and why."""


_INT = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT = re.compile(
    r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
)
_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"


class StrictLoader(yaml.SafeLoader):
    """``SafeLoader`` with YAML 1.2 numbers, no duplicate keys and bounded alias expansion."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue  # a complex key: SafeLoader refuses it if unhashable
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise StrictYamlError(
                    f"duplicate key {excerpt(key)} at line {line} (first at line {seen[key]})"
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node)
        sign = -1 if text.startswith("-") else 1
        body = text.lstrip("+-")
        if body.startswith("0o"):
            return int(body[2:], 8)
        if body.startswith("0x"):
            return int(body[2:], 16)
        return sign * int(body, 10)

    def construct_yaml_float(self, node):
        text = self.construct_scalar(node)
        lower = text.lower()
        if lower.endswith(".inf"):
            return float("-inf") if lower.startswith("-") else float("inf")
        if lower == ".nan":
            return float("nan")
        return float(text)

    def get_single_node(self):
        node = super().get_single_node()
        if node is not None:
            _check_expanded_size(node)
        return node


# YAML 1.2 core numbers instead of 1.1's: drop the inherited int/float resolvers, add ours.
StrictLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
StrictLoader.add_implicit_resolver(_INT_TAG, _INT, list("-+0123456789"))
StrictLoader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+.0123456789"))
StrictLoader.add_constructor(_INT_TAG, StrictLoader.construct_yaml_int)
StrictLoader.add_constructor(_FLOAT_TAG, StrictLoader.construct_yaml_float)


def _check_expanded_size(root) -> None:
    """Count the nodes of the document with every alias expanded (memoized per node, so the
    count itself costs one visit per distinct node) and refuse past the bound."""

    def children(node):
        if isinstance(node, yaml.SequenceNode):
            return node.value
        if isinstance(node, yaml.MappingNode):
            return [n for pair in node.value for n in pair]
        return []

    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        if id(node) in sizes:
            continue
        if not done:
            if id(node) in open_nodes:
                raise StrictYamlError(f"a recursive alias at line {node.start_mark.line + 1}")
            open_nodes.add(id(node))
            stack.append((node, True))
            stack.extend((c, False) for c in children(node) if id(c) not in sizes)
            continue
        open_nodes.discard(id(node))
        sizes[id(node)] = 1 + sum(sizes[id(c)] for c in children(node))
        if sizes[id(node)] > MAX_EXPANDED_NODES:
            raise StrictYamlError(
                f"the document expands to more than {MAX_EXPANDED_NODES} nodes (aliases "
                f"reused at line {node.start_mark.line + 1}); refused"
            )


def load_yaml_text(text: str):
    """Parse YAML text with ``StrictLoader``; raises ``StrictYamlError`` with a line."""
    try:
        return yaml.load(text, Loader=StrictLoader)
    except StrictYamlError:
        raise
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise StrictYamlError(
            f"not valid YAML{where}: {getattr(exc, 'problem', None) or exc}"
        ) from None
    except RecursionError:
        raise StrictYamlError("the document nests too deeply") from None


def load_yaml_file(path, max_bytes: int = MAX_FILE_BYTES):
    """Read a YAML file of at most ``max_bytes`` bytes (a regular file only) and parse it."""
    path = Path(path)
    try:
        info = os.stat(path)
    except OSError as exc:
        raise StrictYamlError(f"cannot read the file ({exc.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise StrictYamlError("not a regular file (a directory, FIFO or device is not read)")
    if info.st_size > max_bytes:
        raise StrictYamlError(
            f"the file is {info.st_size} bytes; at most {max_bytes} are read "
            "(a scenario is a few kB)"
        )
    try:
        with open(path, "rb") as f:
            raw = f.read(max_bytes + 1)
    except OSError as exc:
        raise StrictYamlError(f"cannot read the file ({exc.strerror})") from None
    if len(raw) > max_bytes:
        raise StrictYamlError(f"the file is longer than {max_bytes} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise StrictYamlError(f"not UTF-8 text (byte {exc.start})") from None
    return load_yaml_text(text)

"""cranedrake's docstrings are plain text with ``literals`` (they read well in a terminal and an
editor), not reStructuredText. This extension turns each into valid reStructuredText before
autodoc renders it, so that the API pages show them as written, without warnings:

* characters that reStructuredText would read as markup (``|``, ``*``, ``_`` ending a word,
  backslashes, single backquotes) are escaped, except inside ````literals````;
* a block indented deeper than its paragraph (an equation, a YAML example, a table) becomes a
  literal block, shown as written;
* a bulleted line (``-`` or ``*``) starts a list, with the blank line reStructuredText needs.
"""

from __future__ import annotations

import re

_LITERAL = re.compile(r"(``.+?``)")


def _escape(text: str) -> str:
    parts = _LITERAL.split(text)
    out = []
    for i, part in enumerate(parts):
        if i % 2:  # a ``literal``: as it is (an escaped space before a word that follows it)
            out.append(part)
            if i + 1 < len(parts) and parts[i + 1][:1].isalnum():
                out.append("\\ ")
            continue
        part = part.replace("\\", "\\\\").replace("|", "\\|").replace("*", "\\*")
        part = part.replace("`", "\\`")
        part = re.sub(r"(\w)_(?=\W|$)", r"\1\\_", part)
        part = re.sub(r"(?<![\w\\])_(?=\w)", r"\\_", part)
        part = part.replace("[", "\\[")
        out.append(part)
    return "".join(out)


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


_BULLET = re.compile(r"^(\s*)([-*]|\d+\.)\s+")


def to_rst(lines: list[str]) -> list[str]:
    """The plain docstring ``lines`` as reStructuredText lines."""
    out: list[str] = []
    base = 0  # the indentation of the current paragraph
    in_literal = False
    literal_indent = 0
    previous_blank = True
    in_list = False
    list_indent = 0
    for raw in lines:
        line = raw.rstrip()
        if not line:
            out.append("")
            previous_blank = True
            continue
        ind = _indent(line)
        if in_literal:
            if ind >= literal_indent:
                out.append("    " + line[literal_indent:] if ind >= literal_indent else line)
                previous_blank = False
                continue
            in_literal = False
            out.append("")
        bullet = _BULLET.match(line)
        if bullet and ind <= base + 2:
            if not in_list and not previous_blank:
                out.append("")
            in_list, list_indent = True, len(bullet.group(0))
            base = ind
            out.append(
                " " * ind
                + bullet.group(2).replace("*", "-")
                + " "
                + _escape(line[len(bullet.group(0)) :])
            )
            previous_blank = False
            continue
        if in_list and ind >= list_indent - 1 and ind > base:
            out.append(" " * list_indent + _escape(line.strip()))
            previous_blank = False
            continue
        if previous_blank:
            base = ind
            in_list = False
        if ind > base and not in_list:
            # A deeper block: shown as written.
            if out and out[-1]:
                out[-1] = out[-1] + (" ::" if not out[-1].endswith("::") else "")
            else:
                out.append("::")
            out.append("")
            in_literal, literal_indent = True, ind
            out.append("    " + line[ind:])
            previous_blank = False
            continue
        if in_list and ind <= base:
            if not previous_blank:
                out.append("")
            in_list = False
        out.append(
            " " * (ind - base) + _escape(line.strip()) if ind > base else _escape(line.strip())
        )
        previous_blank = False
    if in_literal:
        out.append("")
    return out


def _process(app, what, name, obj, options, lines):
    lines[:] = to_rst(list(lines))


def setup(app):
    app.connect("autodoc-process-docstring", _process)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

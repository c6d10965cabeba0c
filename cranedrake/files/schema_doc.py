"""The scenario and study file references, generated from the schema dataclasses themselves
(``files.scenario_schema.ScenarioFile``, ``operability.file.StudyFile``), so that the
documentation cannot drift from the loader: every key, its type, its default, whether it is
required and what it may be.
"""

from __future__ import annotations

import dataclasses
import types
import typing


def _inner(hint):
    """(the type inside ``X | None``, whether None is allowed)."""
    args = typing.get_args(hint)
    if typing.get_origin(hint) in (typing.Union, types.UnionType) and type(None) in args:
        rest = [a for a in args if a is not type(None)]
        return (rest[0] if len(rest) == 1 else hint), True
    return hint, False


def _type_name(hint) -> str:
    origin = typing.get_origin(hint)
    if origin in (list, tuple):
        args = typing.get_args(hint)
        inner = _type_name(args[0]) if args else "value"
        return f"list of {inner}"
    if dataclasses.is_dataclass(hint):
        return "section"
    return {float: "number", int: "whole number", bool: "true / false", str: "text"}.get(
        hint, getattr(hint, "__name__", str(hint))
    )


def _default(f: dataclasses.Field) -> str:
    if f.default is not dataclasses.MISSING:
        if f.default is None:
            return "null"
        if isinstance(f.default, bool):
            return str(f.default).lower()
        return str(f.default)
    if f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
        return "[]" if value == [] else "(section defaults)"
    return ""


def schema_rows(cls, prefix: str = "") -> list[tuple[str, str, str, str]]:
    """(key path, type, default, allowed) for every key of the schema ``cls``, depth first."""
    hints = typing.get_type_hints(cls)
    rows = []
    for f in dataclasses.fields(cls):
        hint, optional = _inner(hints[f.name])
        path = f"{prefix}{f.name}"
        required = f.metadata.get("required")
        choices = f.metadata.get("choices")
        allowed = []
        if required:
            allowed.append(f"required: {required}")
        if choices and not (required and all(c in required for c in choices)):
            allowed.append("one of " + ", ".join(f"`{c}`" for c in choices))
        if optional and not required:
            allowed.append("null allowed")
        rows.append((path, _type_name(hint), "" if required else _default(f), "; ".join(allowed)))
        element = typing.get_args(hint)[0] if typing.get_origin(hint) is list else hint
        if dataclasses.is_dataclass(element):
            rows += schema_rows(element, f"{path}[]." if element is not hint else f"{path}.")
    return rows


def schema_markdown(cls, title: str, intro: str = "") -> str:
    """A Markdown page: the title, ``intro``, then one table of every key of ``cls``."""
    lines = [f"# {title}", "", intro, "", "| key | type | default | allowed |", "|---|---|---|---|"]
    for path, kind, default, allowed in schema_rows(cls):
        allowed = allowed.replace("|", "\\|")
        lines.append(f"| `{path}` | {kind} | {f'`{default}`' if default else ''} | {allowed} |")
    return "\n".join(lines) + "\n"

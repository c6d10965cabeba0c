"""Writes the scenario and study file references from the schema dataclasses at the start of
every build (``cranedrake.files.schema_doc``), so that they cannot drift from the loader."""

from __future__ import annotations

from pathlib import Path


def _write(app) -> None:
    from cranedrake.files.scenario_schema import ScenarioFile
    from cranedrake.files.schema_doc import schema_markdown
    from cranedrake.operability.file import StudyFile

    out = Path(app.srcdir) / "reference"
    out.mkdir(exist_ok=True)
    pages = {
        "scenario_keys.md": schema_markdown(
            ScenarioFile,
            "Scenario file keys",
            "Every key of a scenario file (`cranedrake simulate FILE.yaml`), generated from "
            "`cranedrake.files.scenario_schema.ScenarioFile`. Units are in the key names "
            "(`_m`, `_deg`, `_hz`, `_s`). A key not listed here is refused, with its path "
            "named. See [Scenarios](../scenarios.md) for what they mean.",
        ),
        "study_keys.md": schema_markdown(
            StudyFile,
            "Study file keys",
            "Every key of an operability study file (`cranedrake operability FILE.yaml`), "
            "generated from `cranedrake.operability.file.StudyFile`. See "
            "[Operability](../operability.md) for what they mean.",
        ),
    }
    for name, text in pages.items():
        _put(out / name, text)


#: The API reference's packages, in the order of the package plan (docs/design_notes.md).
PACKAGES = (
    "params",
    "physics",
    "systems",
    "builders",
    "seas",
    "hull",
    "stability",
    "lanes",
    "operability",
    "landing",
    "realtime",
    "calibration",
    "files",
    "figures",
)
#: Top-level modules of their own.
MODULES = ("units", "metrics", "extremes", "cli")


def _api(app) -> None:
    """One page per package: its docstring, then each module's with its members (the modules,
    not the package's re-exports, so that each object is documented once)."""
    import importlib
    import pkgutil

    out = Path(app.srcdir) / "reference" / "api"
    out.mkdir(parents=True, exist_ok=True)
    index = [
        "# API reference",
        "",
        "Generated from the docstrings: each package's modules, each module's classes and "
        "functions.",
        "",
        "```{toctree}",
        ":maxdepth: 1",
        "",
    ]
    for name in PACKAGES:
        package = importlib.import_module(f"cranedrake.{name}")
        modules = sorted(
            m.name for m in pkgutil.iter_modules(package.__path__) if not m.name.startswith("_")
        )
        lines = [
            f"# cranedrake.{name}",
            "",
            "```{eval-rst}",
            f".. automodule:: cranedrake.{name}",
            "   :no-members:",
            "```",
            "",
        ]
        for module in modules:
            lines += [
                f"## cranedrake.{name}.{module}",
                "",
                "```{eval-rst}",
                f".. automodule:: cranedrake.{name}.{module}",
                "   :members:",
                "```",
                "",
            ]
        _put(out / f"{name}.md", "\n".join(lines))
        index.append(name)
    for name in MODULES:
        _put(
            out / f"{name}.md",
            "\n".join(
                [
                    f"# cranedrake.{name}",
                    "",
                    "```{eval-rst}",
                    f".. automodule:: cranedrake.{name}",
                    "   :members:",
                    "```",
                    "",
                ]
            ),
        )
        index.append(name)
    index.append("```")
    _put(out / "index.md", "\n".join(index) + "\n")


def _put(path: Path, text: str) -> None:
    if not path.exists() or path.read_text() != text:  # keep mtimes stable
        tmp = path.with_suffix(".tmp")
        tmp.write_text(text)
        tmp.replace(path)


def setup(app):
    app.connect("builder-inited", _write)
    app.connect("builder-inited", _api)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

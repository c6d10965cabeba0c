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
        path = out / name
        if not path.exists() or path.read_text() != text:  # keep mtimes stable
            tmp = path.with_suffix(".tmp")
            tmp.write_text(text)
            tmp.replace(path)


def setup(app):
    app.connect("builder-inited", _write)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

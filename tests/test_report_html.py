"""The reproduce report's page: a table of contents that links every section, and a diagram
a person can read without Graphviz (its connections listed, never its raw DOT source)."""

import re
from unittest import mock

from cranedrake import params
from cranedrake.builders import BoomDrive, build_crane_diagram
from cranedrake.figures._common import FigureResult, Row
from cranedrake.files import report


def _crane_diagram():
    crane = params.tacs1()
    motion = params.tacs1_resonant_motion(crane)
    return build_crane_diagram(crane, motion, params.TACS_CONTROL, BoomDrive.PID).diagram


def test_without_graphviz_a_diagram_is_its_connections(tmp_path):
    diagram = _crane_diagram()
    with mock.patch("shutil.which", return_value=None):
        page = report.diagram_picture(diagram, tmp_path, "diagram_crane")
    assert "digraph" not in page and "{" not in page  # no DOT source on the page
    wires = re.findall(r"<li><code>([^<]+)</code> &rarr; <code>([^<]+)</code></li>", page)
    assert len(wires) == len(diagram.connection_map()) > 10
    assert ("boom_cargo_plant.cable", "cable_delay.u") in wires
    assert (tmp_path / "diagram_crane.dot").read_text().startswith("digraph")


def test_the_report_has_contents_that_link_every_section(tmp_path):
    results = {
        name: FigureResult(name, f"the {name} entry", None, [Row("x", 1.0, "m")])
        for name in ("fig5_2", "fig6_5")
    }
    with mock.patch("shutil.which", return_value=None):
        page = report.write_report(tmp_path, results).read_text()
    nav = page[page.index('<nav id="contents">') : page.index("</nav>")]
    targets = re.findall(r'href="#([^"]+)"', nav)
    assert targets == ["fig5_2", "fig6_5", "diagrams"]
    for target in targets:
        assert f'id="{target}"' in page
    assert page.count('href="#contents"') == len(targets)


def test_reproduce_estimates_its_time_from_the_entries_measured_costs():
    """The longest-first schedule on the pool's processes: one process takes the sum; two
    take at least the longest entry and half the sum, and at most the longest over half."""
    from cranedrake.figures import COST, FIGURES, estimate, select

    names = select()
    total = sum(COST.get(n, 1) for n in names)
    assert estimate(names, 1) == total
    two = estimate(names, 2)
    assert max(COST.values()) <= two and total / 2 <= two <= total / 2 + max(COST.values())
    assert set(COST) <= set(FIGURES)  # no stale entry


def test_the_stability_chart_reports_its_progress(capsys):
    """``damping_map`` calls back after each delay; the command's one-line display on a
    terminal counts them (shown once the work has taken its 2 s)."""
    from cranedrake import cli, stability

    calls = []
    stability.damping_map(
        [0.0, 0.5], [0.5, 1.0, 1.5], 1.0, 0.01, progress=lambda *a: calls.append(a)
    )
    assert calls == [(1, 3), (2, 3), (3, 3)]
    shown = cli.Progress("stability chart", delay=0.0, unit="delays")
    shown.enabled = True  # as on a terminal
    shown(40, 160)
    shown.close()
    assert "stability chart:  25.0 % (40 of 160 delays)" in capsys.readouterr().err

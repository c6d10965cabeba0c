"""The hostile inputs of issue 26, one test per class: each fails on the old behaviour (data
lost through a name, a damaged chunk used or a traceback, an ignored key, an unclear error)."""

from pathlib import Path

import numpy as np
import pytest

from cranedrake import cli
from cranedrake.files.outputs import MARKER, OutputConflict, staged
from tests.test_operability import SMALL


def _files(folder: Path) -> dict:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
    }


# -- data loss through a name ---------------------------------------------------------------


def test_a_commit_never_removes_what_no_run_wrote(tmp_path):
    """A user's folder named like a run's output folder, and a folder named like a figure,
    survive a commit that would replace them: ``OutputConflict`` names the path and nothing is
    written. A folder a run committed (its marker) is replaced whole, stale files and all; one
    from an older release whose every file the new run rewrites is replaced too."""
    out = tmp_path / "out"
    mine = out / "study"
    mine.mkdir(parents=True)
    (mine / "notes.txt").write_text("my notes")
    (out / "base.png").mkdir()
    (out / "base.png" / "keep.txt").write_text("keep")
    before = _files(out)
    for name, payload in (("study", "folder"), ("base.png", "file")):
        with pytest.raises(OutputConflict, match=str(out / name)), staged(out) as stage:
            if payload == "folder":
                (stage.path / name).mkdir()
                (stage.path / name / "summary.json").write_text("{}")
            else:
                (stage.path / name).write_bytes(b"png")
        assert _files(out) == before  # nothing written, nothing removed
    assert not any(p.name.startswith(".staging-") for p in out.iterdir())
    # a run's own folder (marked) is replaced whole
    with staged(out) as stage:
        (stage.path / "run").mkdir()
        (stage.path / "run" / "a.csv").write_text("1")
        (stage.path / "run" / "b.csv").write_text("2")
    assert (out / "run" / MARKER).exists()
    with staged(out) as stage:
        (stage.path / "run").mkdir()
        (stage.path / "run" / "a.csv").write_text("3")
    assert sorted(p.name for p in (out / "run").iterdir()) == [MARKER, "a.csv"]
    # an unmarked folder whose every file the new run rewrites (an older release's output)
    old = out / "older"
    old.mkdir()
    (old / "a.csv").write_text("old")
    with staged(out) as stage:
        (stage.path / "older").mkdir()
        (stage.path / "older" / "a.csv").write_text("new")
    assert (old / "a.csv").read_text() == "new"


def test_a_study_named_like_a_folder_or_a_chunk_folder_is_refused_before_it_runs(tmp_path, capsys):
    """A study called ``tiny.chunks`` would put its report over study ``tiny``'s finished
    runs, and one called like a user's folder over that folder: both are refused at once,
    naming the folder, which stays as it was; ``--fresh`` removes only a study's own folder."""
    out = tmp_path / "out"
    chunks = out / "tiny.chunks"
    chunks.mkdir(parents=True)
    (chunks / "study.json").write_text("{}")
    (chunks / "chunk-00000.npz").write_bytes(b"x")
    user = out / "mine"
    user.mkdir()
    (user / "data.csv").write_text("1,2")
    before = _files(out)
    for name in ("tiny.chunks", "mine"):
        study = tmp_path / f"{name}.yaml"
        study.write_text(SMALL.replace("name: small", f"name: {name}"))
        assert cli.main(["operability", str(study), "--out", str(out)]) == 2
        assert f"{out / name} exists and is not a study report's folder" in capsys.readouterr().err
        assert _files(out) == before
    # --fresh on a "chunks" folder that holds other files
    (out / "other.chunks").mkdir()
    (out / "other.chunks" / "thesis.pdf").write_bytes(b"%PDF")
    study = tmp_path / "other.yaml"
    study.write_text(SMALL.replace("name: small", "name: other"))
    assert cli.main(["operability", str(study), "--out", str(out), "--fresh"]) == 2
    assert "is not a study's folder of finished runs (such as thesis.pdf)" in (
        capsys.readouterr().err
    )
    assert (out / "other.chunks" / "thesis.pdf").exists()


# -- damaged chunks -------------------------------------------------------------------------


def test_damaged_chunks_are_run_again_with_a_note(tmp_path, capsys):
    """A truncated, an empty, a random-bytes and a well-formed chunk of NaNs (without its
    study's fingerprint) are each found on resume, named in one line, and run again: the
    summary equals the first run's, and nothing suggests ``allow_pickle``."""
    import json

    study = tmp_path / "tiny.yaml"
    study.write_text(SMALL.replace("name: small", "name: tiny").replace("seeds: 2", "seeds: 1"))
    out = tmp_path / "out"
    assert cli.main(["operability", str(study), "--out", str(out), "--chunk-size", "2"]) == 0
    first = json.loads((out / "tiny" / "summary.json").read_text())
    capsys.readouterr()
    chunks = sorted((out / "tiny.chunks").rglob("chunk-*.npz"))
    assert len(chunks) >= 4
    data = chunks[0].read_bytes()
    chunks[0].write_bytes(data[: len(data) // 2])
    chunks[1].write_bytes(b"")
    chunks[2].write_bytes(np.random.default_rng(0).bytes(300))
    with np.load(chunks[3]) as f:
        lanes = f["lanes"]
        shape = f["stats"].shape
    np.savez(chunks[3], stats=np.full(shape, np.nan), lanes=lanes)
    assert cli.main(["operability", str(study), "--out", str(out), "--chunk-size", "2"]) == 0
    said = capsys.readouterr()
    text = said.out + said.err
    for path in chunks[:4]:
        assert f"{path}: " in text and "its runs are done again" in text
    assert "allow_pickle" not in text and "Traceback" not in text
    again = json.loads((out / "tiny" / "summary.json").read_text())["operability"]
    first = first["operability"]
    percentages = [k for k in first if k.startswith("pct_")]
    assert percentages and all(again[k] == first[k] for k in percentages)


# -- ignored keys and unclear errors --------------------------------------------------------


def test_a_law_s_key_on_no_law_is_refused():
    """``controller: {type: none, gain: 0.5}`` names the key that would be ignored."""
    from cranedrake.files.scenario import ScenarioError, parse_scenario

    base = {"name": "t", "crane": {"preset": "tacs1"}, "sea": {"resonant": {}}, "horizon_s": 20}
    assert parse_scenario({**base, "controller": {"type": "none"}}).feedback is None
    for extra, key in (({"gain": 0.5}, "gain"), ({"sample_period_s": 0.02}, "sample_period_s")):
        with pytest.raises(ScenarioError, match=f"controller: {key} belongs to type delayed"):
            parse_scenario({**base, "controller": {"type": "none", **extra}})


def test_errors_name_the_controller_and_say_what_is_wrong():
    """A study's bad gain or delay names the controller and its key; the stability API says
    "finite" of an infinite delay (not ``got []``) and refuses a ragged list of gains with a
    ``ValueError`` naming k (not numpy's ``TypeError``)."""
    import math

    import yaml

    from cranedrake import stability
    from cranedrake.operability.file import StudyFileError, parse_study

    for change, message in (
        ({"gain": 2.0}, r"controllers\[1\]\.gain: controller thesis: gain k must be in"),
        ({"delay_s": math.inf}, r"controllers\[1\]\.delay_s: controller thesis: .*finite"),
    ):
        data = yaml.safe_load(SMALL)
        data["controllers"][1].update(change)
        with pytest.raises(StudyFileError, match=message):
            parse_study(data, "")
    with pytest.raises(ValueError, match=r"delay tau must be finite and > 0 s; got \[inf\]"):
        stability.rightmost_root(0.5, math.inf, 3.0, 0.0)
    with pytest.raises(ValueError, match="gain k must be a number or a list of numbers"):
        stability.rightmost_root([[0.5], [0.2, 0.3]], 1.0, 3.0, 0.0)


def test_a_csv_saved_with_a_byte_order_mark_is_read_and_other_encodings_named(tmp_path):
    """Spreadsheets save CSV with a UTF-8 byte-order mark: a motion record, an RAO table and
    a sea-state table read the same with it; a Latin-1 file is refused naming the byte."""
    import codecs

    from cranedrake.seas import rao_csv, sea_tables
    from cranedrake.seas.measured import load_motion_csv

    root = Path(__file__).resolve().parents[1]
    record = root / "scenarios" / "ss4_motion_record.csv"
    with_bom = tmp_path / "record.csv"
    with_bom.write_bytes(codecs.BOM_UTF8 + record.read_bytes())
    a, b = load_motion_csv(record), load_motion_csv(with_bom)
    np.testing.assert_array_equal(a.values, b.values)
    rao = root / "cranedrake" / "data" / "tacs1_bem_rao.csv"
    rao_bom = tmp_path / "rao.csv"
    rao_bom.write_bytes(codecs.BOM_UTF8 + rao.read_bytes())
    np.testing.assert_array_equal(
        rao_csv.from_csv(rao, "r").rao, rao_csv.from_csv(rao_bom, "r").rao
    )
    table = tmp_path / "scatter.csv"
    table.write_bytes(codecs.BOM_UTF8 + b"hs_m,tp_s,probability_pct\n1.0,8.0,60\n2.0,9.0,40\n")
    assert sea_tables.from_csv(table).kind == "scatter"
    latin = tmp_path / "latin.csv"
    latin.write_bytes(b"# axes: ship\n# caf\xe9\n")
    with pytest.raises(ValueError, match=r"motion record .*latin.csv: not UTF-8 text \(byte"):
        load_motion_csv(latin)


# -- two runs on one study folder -----------------------------------------------------------


def test_a_second_run_on_a_busy_study_folder_is_refused_at_once(tmp_path, capsys):
    """While one run holds a study folder, a second one (or a ``--fresh``) is refused at once
    naming the folder and the holder, instead of computing the same chunks twice."""
    from cranedrake.lanes.study import study_lock

    study = tmp_path / "tiny.yaml"
    study.write_text(SMALL.replace("name: small", "name: tiny").replace("seeds: 2", "seeds: 1"))
    out = tmp_path / "out"
    with study_lock(out / "tiny.chunks"):
        for extra in ([], ["--fresh"]):
            assert cli.main(["operability", str(study), "--out", str(out), *extra]) == 2
            err = capsys.readouterr().err
            assert f"study folder {out / 'tiny.chunks'} is in use by process" in err
        assert (out / "tiny.chunks").is_dir()
        assert not (out / "tiny.chunks" / "round0").exists()  # refused before any run
    assert not (out / "tiny").exists()


# -- resume ---------------------------------------------------------------------------------


def test_the_same_study_resumes_from_another_folder_and_after_a_criteria_change(tmp_path, capsys):
    """The study file moved (its RAO table reached by another relative path) and its swing
    limits changed: the runs are the same, so every chunk is found done. A change the runs
    depend on is refused naming ``--fresh``."""
    root = Path(__file__).resolve().parents[1]
    rao = root / "cranedrake" / "data" / "tacs1_bem_rao.csv"
    (tmp_path / "a" / "b").mkdir(parents=True)
    (tmp_path / "a" / "rao.csv").write_bytes(rao.read_bytes())
    text = (
        SMALL.replace("name: small", "name: tiny\nship: {rao: RAO}")
        .replace("seeds: 2", "seeds: 1")
        .replace("  - {name: designed, type: designed}\n", "")
    )
    first = tmp_path / "a" / "tiny.yaml"
    first.write_text(text.replace("RAO", "rao.csv"))
    moved = tmp_path / "a" / "b" / "tiny.yaml"
    moved.write_text(
        text.replace("RAO", "../rao.csv").replace(
            "significant_swing_deg: [2, 5]", "significant_swing_deg: [2, 6]"
        )
    )
    out = str(tmp_path / "out")
    assert cli.main(["operability", str(first), "--out", out]) == 0
    capsys.readouterr()
    assert cli.main(["operability", str(moved), "--out", out]) == 0
    assert "0 chunks run now" in capsys.readouterr().out
    changed = tmp_path / "a" / "changed.yaml"
    changed.write_text(text.replace("RAO", "rao.csv").replace("duration_s: 120", "duration_s: 140"))
    assert cli.main(["operability", str(changed), "--out", out]) == 2
    assert "run with --fresh to start again" in capsys.readouterr().err


# -- the work a study asks for --------------------------------------------------------------


@pytest.mark.parametrize(
    "change, what",
    [
        (("seeds: 2", "seeds: 1000000"), "runs"),
        (("duration_s: 120", "duration_s: 10000000"), "CRANEDRAKE_MAX_STEPS"),
        (("workers", None), "workers must be a whole number in [1, "),
        (("scheduler", None), "scheduler tcp://127.0.0.1:9: no Dask scheduler answered"),
    ],
)
def test_a_study_beyond_its_work_or_a_bad_cluster_is_refused_before_it_starts(
    tmp_path, capsys, change, what
):
    """A million seeds, a 1e7 s duration, --workers 100000 and a scheduler address nothing
    answers at (on loopback) are each refused before the design's work, naming what and the
    limit (raised by CRANEDRAKE_MAX_STUDY_WORK, or a run's by CRANEDRAKE_MAX_STEPS): no round
    of runs is started."""
    text = SMALL.replace("name: small", "name: big")
    extra = []
    if change[0] == "workers":
        extra = ["--scheduler", "local", "--workers", "100000"]
    elif change[0] == "scheduler":
        extra = ["--scheduler", "tcp://127.0.0.1:9"]
    else:
        text = text.replace(*change)
    study = tmp_path / "big.yaml"
    study.write_text(text)
    out = tmp_path / "out"
    assert cli.main(["operability", str(study), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert what in err
    if change[0] == "seeds: 2":
        assert "CRANEDRAKE_MAX_STUDY_WORK" in err
    assert not (out / "big.chunks" / "round0").exists()


# -- physical ranges and memory on the motion record ----------------------------------------


def _record(path: Path, t, **columns) -> Path:
    units = {"roll": "deg", "heave": "m"}
    names = ["t [s]"] + [f"{k} [{units[k]}]" for k in columns]
    rows = np.column_stack([t, *columns.values()])
    path.write_text(
        "# axes: ship\n" + ",".join(names) + "\n"
        + "\n".join(",".join(f"{x:.9g}" for x in r) for r in rows) + "\n"
    )  # fmt: skip
    return path


def test_a_motion_record_beyond_a_ship_s_motion_or_its_size_is_refused(tmp_path):
    """A heave of 400 g (1 m at 10 Hz), a roll of 90 deg and 200 001 samples are each refused
    naming the line (or the count) and what is allowed; a record inside the ranges loads."""
    from cranedrake.seas.measured import MAX_ROWS, load_motion_csv

    t = np.arange(0.0, 20.0, 0.01)
    ok = _record(tmp_path / "ok.csv", t, roll=2 * np.sin(0.6 * t), heave=np.sin(0.6 * t))
    assert load_motion_csv(ok).t.size == t.size
    heave = _record(tmp_path / "heave.csv", t, heave=np.sin(2 * np.pi * 10 * t))
    with pytest.raises(
        ValueError, match=r"heave.csv: line \d+: heave accelerates at .* g\), beyond 2 g"
    ):
        load_motion_csv(heave)
    roll = _record(tmp_path / "roll.csv", t, roll=90 * np.sin(0.6 * t))
    with pytest.raises(ValueError, match=r"roll.csv: line \d+: roll .* deg, beyond the 45 deg"):
        load_motion_csv(roll)
    big = np.arange(MAX_ROWS + 1) * 0.1
    many = _record(tmp_path / "many.csv", big, heave=np.zeros_like(big))
    with pytest.raises(ValueError, match=f"{MAX_ROWS + 1} samples, over the {MAX_ROWS}"):
        load_motion_csv(many)


def test_a_16_g_hoist_and_a_90_deg_out_of_plane_start_are_refused():
    """The 3-D scenario's hoist move beyond a winch's rate or acceleration, and an
    out-of-plane start at 90 deg (once reported as a strike at t = 3e-14 s), are refused
    naming the key."""
    from cranedrake.files.scenario import ScenarioError, parse_scenario

    base = {
        "name": "t",
        "crane": {"preset": "tacs1"},
        "sea": {"resonant": {}},
        "horizon_s": 20,
        "slew_deg": 45,
        "crane3d": {},
    }
    fast = {"hoist": [{"start_s": 1, "duration_s": 1.0, "cable_length_m": 10.0}]}
    with pytest.raises(ScenarioError, match=r"crane3d.operator.*hoist move 0 .* within a winch"):
        parse_scenario({**base, "crane3d": {**base["crane3d"], "operator": fast}})
    slow = {"hoist": [{"start_s": 1, "duration_s": 60.0, "cable_length_m": 20.0}]}
    assert parse_scenario({**base, "crane3d": {**base["crane3d"], "operator": slow}})
    tilted = {**base["crane3d"], "initial_out_of_plane_angle_deg": 90}
    with pytest.raises(
        ScenarioError, match=r"crane3d.initial_out_of_plane_angle_deg = 90.*below 80 deg"
    ):
        parse_scenario({**base, "crane3d": tilted})


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("criteria", {"significant_swing_deg": [2, 1e9]}, r"angles in \(0, 45 deg\]"),
        ("criteria", {"significant_swing_deg": [2, 5], "max_swing_deg": 1e9}, r"max_swing"),
        ("criteria", {"significant_swing_deg": [5], "luff_rate_rad_s": 1e9}, r"\(0, 10\] rad/s"),
        ("ship", {"crane_position_m": [1e6, 0, -10]}, r"^ship.crane_position_m: .*300"),
    ],
)
def test_a_study_s_limits_and_crane_lie_in_their_physical_ranges(key, value, message):
    """A 1e9 deg swing limit, a 1e9 rad/s luff rate and a crane 1000 km from the ship are
    refused naming the key and the range."""
    import yaml

    from cranedrake.operability.file import StudyFileError, parse_study

    data = yaml.safe_load(SMALL)
    data[key] = value
    with pytest.raises(StudyFileError, match=message):
        parse_study(data, "")


# -- silent extrapolation -------------------------------------------------------------------


def test_a_scenario_s_sea_outside_its_rao_table_is_refused_as_a_study_s_is(tmp_path):
    """One rule for both: a table of one heading used for a head sea, and a Tp whose waves lie
    beyond the table's frequencies, are refused by ``simulate``'s scenario as by a study, each
    naming the key and the table's range."""
    import dataclasses

    from cranedrake.files.scenario import ScenarioError, parse_scenario
    from cranedrake.seas import rao, rao_csv

    full = rao.tacs1_bem()
    j = int(np.argmin(np.abs(full.heading - np.pi / 2)))  # the beam sea's heading alone
    one = dataclasses.replace(
        full, heading=full.heading[j : j + 1], rao=full.rao[:, :, j : j + 1], name="one_heading"
    )
    path = rao_csv.to_csv(one, tmp_path / "one.csv")
    sea = {"hs_m": 1.0, "tp_s": 9.0, "heading_deg": float(np.degrees(one.heading[0]))}
    base = {"name": "t", "crane": {"preset": "tacs1"}, "horizon_s": 20}
    ship = {"rao": str(path)}
    assert parse_scenario({**base, "sea": sea, "ship": ship}).motion is not None
    head = {**sea, "heading_deg": 180.0}
    with pytest.raises(ScenarioError, match=r"sea.heading_deg = 180.*within the RAO table"):
        parse_scenario({**base, "sea": head, "ship": ship})
    long = {**sea, "tp_s": 29.0}
    with pytest.raises(ScenarioError, match=r"sea.tp_s = 29.*frequencies"):
        parse_scenario({**base, "sea": long, "ship": ship})

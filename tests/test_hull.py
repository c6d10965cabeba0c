"""The hull's RAOs by potential flow (cranedrake.hull, issue 23): the box barge's long-wave
limits and roll period, Haskind's relation, the conventions against the S175's data, the
files (CSV, NetCDF, the cache, the ship keys) and the bad hull files. Small meshes, so that
they stay fast; skipped with a message where Capytaine is absent (CI installs it)."""

import json
import math

import numpy as np
import pytest
import yaml

capytaine = pytest.importorskip(
    "capytaine", reason="the hull tests need Capytaine (the test extra)"
)

from cranedrake import hull  # noqa: E402
from cranedrake.cli import main  # noqa: E402
from cranedrake.files.scenario_motion import rao_table  # noqa: E402
from cranedrake.hull import bem, checks, geometry  # noqa: E402
from cranedrake.hull.spec import HullFileError, load_hull  # noqa: E402
from cranedrake.seas import rao, rao_csv, rao_netcdf  # noqa: E402


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    """One cache for the module's tests, not the user's."""
    monkeypatch.setenv("CRANEDRAKE_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cache"))


def write_hull(tmp_path, data, name="hull.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


# -- the panels -------------------------------------------------------------------------


def test_box_panels_enclose_the_box_and_face_out():
    v, f = geometry.box_barge(40.0, 10.0, 2.5, 300)
    geometry.check_closed(v, f)
    assert geometry.enclosed_volume(v, f) == pytest.approx(40 * 10 * 2.5, rel=1e-12)
    assert geometry.waterplane_integral(v, f) == pytest.approx(400.0, rel=1e-12)
    assert geometry.waterplane_integral(v, f, 1, 1) == pytest.approx(40 * 10**3 / 12, rel=1e-12)
    assert geometry.centre_of_buoyancy(v, f) == pytest.approx([0, 0, -1.25], abs=1e-12)
    c = geometry.panel_areas(v, f)
    assert c.sum() == pytest.approx(400 + 2 * 2.5 * (40 + 10), rel=1e-12)
    # every outward normal: the ends' too (their flux is invisible to the volume)
    centres = v[f].mean(axis=1)
    p = v[f]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    bow = centres[:, 0] > 19.99
    assert np.all(normals[bow, 0] > 0) and np.all(normals[centres[:, 0] < -19.99, 0] < 0)


def test_ship_hull_has_its_block_coefficient_and_closed_form_hydrostatics():
    L, B, T, cb = 175.0, 25.4, 9.5, 0.57
    v, f = geometry.ship_hull(L, B, T, cb, 2.0, panels=2000)
    geometry.check_closed(v, f)
    volume = geometry.enclosed_volume(v, f)
    assert volume / (L * B * T) == pytest.approx(cb, rel=0.01)  # faceted bilge: a bit less
    n = geometry.fullness_exponent(cb, geometry.midship_coefficient(B, T, 2.0))
    # the waterplane f(x) B: area L B n / (n + 1)
    assert geometry.waterplane_integral(v, f) == pytest.approx(L * B * n / (n + 1), rel=0.01)
    c = geometry.hydrostatic_stiffness(v, f, 1025.0, 9.81, z_g=-2.0)
    z_b = geometry.centre_of_buoyancy(v, f)[2]
    i_wp = geometry.waterplane_integral(v, f, 1, 1)
    assert c[3, 3] == pytest.approx(1025 * 9.81 * (i_wp + volume * (z_b + 2.0)), rel=1e-12)
    assert abs(c[2, 4]) < 1e-6 * c[2, 2] * L  # symmetric fore and aft: no heave-pitch coupling


def test_open_or_inconsistent_meshes_are_refused():
    v, f = geometry.box_barge(20.0, 8.0, 2.0, 200)
    with pytest.raises(ValueError, match="not watertight"):
        geometry.check_closed(v, f[1:], "holed")
    g = f.copy()
    g[3] = g[3][::-1]
    with pytest.raises(ValueError, match="not consistent"):
        geometry.check_closed(v, g, "flipped")
    with pytest.raises(ValueError, match="normals must point out"):
        geometry.check_closed(v, f[:, ::-1].copy(), "inside out")


# -- the physics --------------------------------------------------------------------------


def test_box_barge_follows_long_waves():
    r = checks.box_long_waves()
    assert r["heave"] == pytest.approx(1.0, rel=0.01)
    assert r["sway"] == pytest.approx(1.0, rel=0.01)  # the particles' horizontal excursion
    # Roll follows the wave slope k a as w -> 0; the issue bounds only heave and sway. At
    # w = 0.1 rad/s the box measured 0.978: the bound is a sanity check, not a derived one.
    assert r["roll_over_slope"] == pytest.approx(1.0, rel=0.05)


def test_box_barge_roll_period_is_the_closed_form_with_the_added_inertia():
    r = checks.box_roll_period()
    assert r["rel_err"] < 0.02
    assert r["gm_closed_form_m"] == pytest.approx(1.25 + 100 / 30 - 2.5)


def test_haskind_relation_gives_the_diffraction_solutions_excitation():
    r = checks.haskind()
    assert r["max_rel_err"] < 0.02, r["errors"]


def test_conventions_match_the_s175_data_in_long_waves():
    """Heave (z down: 180 deg), sway (-90 deg) and roll (+90 deg) phases in long beam waves,
    and the heave and sway amplitudes, are the S175 data's (the MSS conventions of seas.rao);
    the median differences over frequency are reported (the hulls differ: no bound but a
    sanity one)."""
    table = hull.compute(checks.hull_from(checks.S175_LIKE), progress=False)[0]
    ref = rao.s175()
    w, h = np.array([0.2]), np.array([math.pi / 2])
    ours, theirs = table.at(w, h)[:, 0], ref.at(w, h)[:, 0]
    for d in (1, 2, 3):
        assert np.angle(ours[d] / theirs[d]) == pytest.approx(0.0, abs=0.1), rao.DOFS[d]
    for d in (1, 2):  # roll's amplitude here depends on the damping (the data's is ShipX's)
        assert abs(ours[d]) == pytest.approx(abs(theirs[d]), rel=0.1), rao.DOFS[d]
    r = checks.s175_like()
    assert r["roll_period_s"] == pytest.approx(18.2, rel=0.05)  # the data's 18.2 s
    # A figure to report (the hull shapes differ); 15 % of the largest is a sanity bound that
    # a sign or unit mistake breaks (measured 4-5 %).
    for key in ("heave_beam", "heave_head", "pitch_head", "roll_beam"):
        assert 0.0 <= r[key] < 0.15, (key, r[key])


# -- the files -----------------------------------------------------------------------------


def test_cranedrake_rao_writes_tables_that_every_ship_key_reads(tmp_path, capsys):
    path = write_hull(tmp_path, checks.BOX, "box.yaml")
    assert main(["rao", str(path), "--out", str(tmp_path / "out")]) == 0
    assert "roll period" in capsys.readouterr().out
    out = tmp_path / "out"
    summary = json.loads((out / "box_check_rao.json").read_text())
    assert summary["roll_damping_ratio"] == 0.02 and not summary["roll_damping_assumed"]
    from_csv = rao_csv.from_csv(out / "box_check_rao.csv")
    from_nc = rao_netcdf.from_netcdf(out / "box_check_rao.nc")
    direct = hull.rao_table_of(path)
    assert np.array_equal(from_nc.rao, direct.rao) and np.array_equal(from_nc.omega, direct.omega)
    assert np.allclose(from_csv.rao, direct.rao, rtol=1e-8, atol=1e-10)
    for value in ("box.yaml", "out/box_check_rao.csv", "out/box_check_rao.nc"):
        table = rao_table(value, tmp_path)
        assert np.allclose(table.rao, direct.rao, rtol=1e-8, atol=1e-10), value
    assert (out / "box_check_rao.png").stat().st_size > 10_000
    import xarray as xr

    with xr.open_dataset(out / "box_check_rao.nc", engine="scipy") as ds:
        assert "MSS axes" in ds.attrs["conventions"]
        assert {"added_mass", "radiation_damping", "excitation_force"} <= set(ds.data_vars)


def test_results_are_cached_by_the_hull_files_content(tmp_path, monkeypatch):
    path = write_hull(tmp_path, {**checks.BOX, "name": "cached_box"})
    first = hull.rao_table_of(path)

    class Solved(Exception):
        pass

    def solve(*args, **kwargs):
        raise Solved

    monkeypatch.setattr(bem, "solve_bem", solve)
    again = hull.rao_table_of(path)  # from the cache: no solve
    assert np.array_equal(again.rao, first.rao) and again.source == first.source
    changed = {**checks.BOX, "name": "cached_box", "roll_damping_ratio": 0.03}
    write_hull(tmp_path, changed)
    with pytest.raises(Solved):  # a changed file is solved again
        hull.rao_table_of(path)


def test_tacs1_bem_is_a_builtin_table_with_its_own_roll_period():
    table = rao.builtin("tacs1_bem")
    proxy = rao.tacs1_proxy()
    assert table.name == "tacs1_bem" and "Capytaine" in table.source
    j = int(np.argmin(np.abs(table.heading - math.pi / 2)))
    w_peak = table.omega[np.argmax(np.abs(table.rao[3, :, j]))]
    # Table 6.1's GM 2.871 m and k_xx 8.1 m: 2 pi k / sqrt(g GM) = 9.6 s without added
    # inertia; a ship's roll added inertia is 10-40 % of its own (up to 11.3 s).
    assert 9.5 < 2 * math.pi / w_peak < 12.0
    jp = int(np.argmin(np.abs(proxy.heading - math.pi / 2)))
    w_proxy = proxy.omega[np.argmax(np.abs(proxy.rao[3, :, jp]))]
    assert 2 * math.pi / w_proxy == pytest.approx(9.4, rel=0.03)


def test_the_shipped_hull_files_load():
    from importlib import resources

    folder = resources.files("cranedrake.data").joinpath("hulls")
    for name in ("tacs1.yaml", "lighter_barge.yaml"):
        with resources.as_file(folder.joinpath(name)) as path:
            h = load_hull(path)
            v, f = bem.mesh_of(h)
            geometry.check_closed(v, f)


# -- bad hull files ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "change, field",
    [
        ({"mass": {"gm_m": -0.5, "roll_gyradius_m": 3.5, "pitch_gyradius_m": 11.0}}, "mass.gm_m"),
        ({"mass": {"gm_m": 0.0, "roll_gyradius_m": 3.5, "pitch_gyradius_m": 11.0}}, "mass.gm_m"),
        (
            {"mass": {"kg_m": 2.5, "gm_m": 1.0, "roll_gyradius_m": 3.5, "pitch_gyradius_m": 11}},
            "exactly one of kg_m",
        ),
        (
            {"hull": {"type": "box", "length_m": 40, "beam_m": 10, "draft_m": 6, "depth_m": 5}},
            "hull.draft_m",
        ),
        ({"hull": {"type": "box", "length_m": -40, "beam_m": 10, "draft_m": 2}}, "hull.length_m"),
        ({"waves": {"headings_deg": [90]}}, "waves.frequencies_rad_s"),
        (
            {"waves": {"frequencies_rad_s": {"min": 0.5, "max": 0.2, "count": 5}}},
            "waves.frequencies_rad_s",
        ),
        (
            {"waves": {"frequencies_rad_s": {"min": 0.2, "max": 1.0, "count": 0}}},
            "waves.frequencies_rad_s.count",
        ),
        (
            {
                "waves": {
                    "frequencies_rad_s": {"min": 0.2, "max": 1.0, "count": 5},
                    "headings_deg": [],
                }
            },
            "waves.headings_deg",
        ),
        ({"hull": {"type": "mesh"}}, "hull.mesh_file"),
        ({"hull": {"type": "barge", "length_m": 1}}, "hull.type"),
        ({"roll_damping_ratio": 1.5}, "roll_damping_ratio"),
        ({"colour": "red"}, "colour"),
    ],
)
def test_bad_hull_files_are_refused_with_the_field_named(tmp_path, change, field):
    path = write_hull(tmp_path, {**checks.BOX, **change})
    with pytest.raises(HullFileError, match=field.replace(".", r"\.")):
        load_hull(path)


def test_a_kg_that_capsizes_is_refused(tmp_path):
    data = {**checks.BOX, "mass": {"kg_m": 5.0, "roll_gyradius_m": 3.5, "pitch_gyradius_m": 11}}
    h = load_hull(write_hull(tmp_path, data))
    with pytest.raises(HullFileError, match=r"mass\.kg_m.*GM must be positive"):
        bem.body_of(h, *bem.mesh_of(h))


def write_gdf(path, vertices, faces):
    """A WAMIT GDF mesh file (header, ULEN GRAV, ISX ISY, panel count, 4 vertices a panel)."""
    lines = ["cranedrake test mesh", "1.0 9.81", "0 0", str(len(faces))]
    lines += [" ".join(f"{c:.9g}" for c in vertices[i]) for q in faces for i in q]
    path.write_text("\n".join(lines) + "\n")


def test_a_mesh_file_that_is_not_closed_is_refused(tmp_path):
    v, f = geometry.box_barge(20.0, 8.0, 2.0, 100)
    write_gdf(tmp_path / "closed.gdf", v, f)
    write_gdf(tmp_path / "holed.gdf", v, f[2:])
    closed = {**checks.BOX, "hull": {"type": "mesh", "mesh_file": "closed.gdf"}}
    mv, mf = bem.mesh_of(load_hull(write_hull(tmp_path, closed, "closed.yaml")))
    assert geometry.enclosed_volume(mv, mf) == pytest.approx(20 * 8 * 2, rel=1e-9)
    data = {**checks.BOX, "hull": {"type": "mesh", "mesh_file": "holed.gdf"}}
    h = load_hull(write_hull(tmp_path, data))
    with pytest.raises(HullFileError, match=r"hull\.mesh_file.*not watertight"):
        bem.mesh_of(h)


def test_a_mesh_that_would_take_hours_is_refused_with_its_estimate(tmp_path):
    data = {
        **checks.BOX,
        "hull": {**checks.BOX["hull"], "panels": 20000},
        "limits": {"max_minutes": 5},
    }
    h = load_hull(write_hull(tmp_path, data))
    with pytest.raises(HullFileError, match=r"would take about \d+ min.*limits\.max_minutes"):
        bem.solve_bem(h, progress=False)

"""Scenes: the calculation's results against the CLI's, receivers, errors."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import illum

from conftest import EXAMPLES, GOLDEN, REPO, assert_same_document


def golden(name):
    return json.loads((GOLDEN / f"examples_{name}.json").read_text())


@pytest.mark.parametrize("name", ["office", "daylight"])
def test_results_document_equals_the_golden_cli_document(name, office_results):
    r = office_results if name == "office" else illum.Scene.load(EXAMPLES / f"{name}.toml").calc()
    doc = r.to_dict()
    assert doc.pop("schema") == 1
    assert_same_document(doc, golden(name))


@pytest.mark.skipif(not os.environ.get("ILLUM_CLI"), reason="ILLUM_CLI (the illum binary) not set")
def test_to_json_is_the_cli_json_byte_for_byte(office_results):
    cli = subprocess.run(
        [os.environ["ILLUM_CLI"], "calc", str(EXAMPLES / "office.toml"), "--quiet", "--json", "-"],
        capture_output=True,
        check=True,
    ).stdout.decode()
    assert office_results.warnings == []  # (a warning would name the scene's path)
    assert office_results.to_json() == cli


def test_grids_are_arrays_shaped_edge2_by_edge1(office_results):
    g = office_results.grids["workplane"]
    gold = next(x for x in golden("office")["grids"] if x["name"] == "workplane")
    assert g.values.shape == (40, 60) and g.values.dtype == np.float64
    assert g.direct.shape == g.indirect.shape == (40, 60)
    # row-major with edge 1 fastest in the document: [j, i] = values[j * n1 + i]
    np.testing.assert_allclose(g.values.reshape(-1), gold["values"], rtol=1e-15)
    np.testing.assert_allclose(g.direct.reshape(-1), gold["direct"], rtol=1e-15)
    np.testing.assert_allclose(g.direct + g.indirect, g.values, rtol=1e-12)
    for k in ("mean", "min", "max", "u0", "ud"):
        assert getattr(g, k) == pytest.approx(gold[k], rel=1e-15)
    assert g.mean == pytest.approx(g.values.mean(), rel=1e-12)
    assert g.min == g.values.min() and g.max == g.values.max()
    task = office_results.grids["task area (EN 12464-1 grid)"]
    assert [v["criterion"] for v in task.verdicts] == ["em", "u0"]
    assert task.meets_requirement == all(v["pass"] for v in task.verdicts)


def test_points_and_document_fields(office_results):
    doc = office_results.to_dict()
    assert list(office_results.points) == [p["name"] for p in doc["points"]]
    for p in doc["points"]:
        assert office_results.points[p["name"]].value == p["value"]
    assert office_results.unit == "lx" and office_results.quantity == "illuminance"
    assert office_results.interreflection == doc["interreflection"]


def test_illuminance_at_grid_centres_equals_the_grid(office, office_results):
    g = office_results.grids["workplane"]
    i, j = np.meshgrid(np.arange(60), np.arange(40))
    pts = np.stack([(i + 0.5) / 60 * 6.0, (j + 0.5) / 40 * 4.0, np.full(i.shape, 0.8)], -1)
    e = office.illuminance(pts.reshape(-1, 3), [0.0, 0.0, 1.0])
    assert e.shape == (2400,)
    np.testing.assert_allclose(e.reshape(40, 60), g.values, rtol=1e-9, atol=1e-9)


def test_grid_positions_are_the_receivers_of_the_values(office, office_results):
    g = office_results.grids["workplane"]
    assert g.positions.shape == (40, 60, 3) and g.normal.tolist() == [0.0, 0.0, 1.0]
    np.testing.assert_allclose(g.positions[0, 0], [0.05, 0.05, 0.8], rtol=1e-15)
    np.testing.assert_allclose(g.positions[-1, -1], [5.95, 3.95, 0.8], rtol=1e-15)
    e = office.illuminance(g.positions.reshape(-1, 3), g.normal)
    np.testing.assert_array_equal(e.reshape(40, 60), g.values)  # the same receivers, the same bits


def test_illuminance_accepts_float32_and_non_contiguous_arrays(office):
    pts = np.array([[3.0, 2.0, 0.8], [1.0, 1.0, 0.8], [0.0, 2.0, 1.2]])
    nrm = np.array([[0, 0, 1], [0, 0, 1], [1, 0, 0]], dtype=np.int64)
    ref = office.illuminance(pts, nrm)
    assert ref.shape == (3,) and np.all(ref > 0)
    wide = np.zeros((3, 6))
    wide[:, ::2] = pts
    assert not wide[:, ::2].flags.c_contiguous
    np.testing.assert_array_equal(office.illuminance(wide[:, ::2], nrm), ref)
    np.testing.assert_allclose(
        office.illuminance(pts.astype(np.float32), nrm.astype(np.float32)), ref, rtol=1e-5
    )
    np.testing.assert_array_equal(office.illuminance(pts[::-1], nrm[::-1]), ref[::-1])
    # one point as a (3,) vector; normals of any length
    assert office.illuminance(pts[0], 5 * nrm[0]) == pytest.approx(ref[:1], rel=1e-12)
    assert office.illuminance(np.zeros((0, 3)), np.zeros((0, 3))).shape == (0,)


@pytest.mark.parametrize(
    "points, normals, exc, word",
    [
        (np.zeros((4, 2)), np.zeros((4, 3)), ValueError, "points"),
        (np.zeros((4, 3)), np.zeros((3, 3)) + 1, ValueError, "normals"),
        (np.zeros((2, 3)), np.zeros((2, 3)), ValueError, "normals"),
        ([["a", "b", "c"]], [[0, 0, 1]], TypeError, "points"),
        ([[np.nan, 0, 0]], [[0, 0, 1]], ValueError, "points"),
    ],
)
def test_bad_receivers_name_the_argument(office, points, normals, exc, word):
    with pytest.raises(exc, match=word):
        office.illuminance(points, normals)


def test_scene_text_error_carries_path_line_and_field(tmp_path):
    text = (EXAMPLES / "office.toml").read_text()
    lines = text.splitlines()
    k = next(n for n, l in enumerate(lines) if l.startswith("spacing = \"en12464\""))
    lines[k] = "spacing = -1"
    with pytest.raises(illum.InputError) as e:
        illum.Scene.from_toml("\n".join(lines), base_dir=EXAMPLES, name="bad.toml")
    assert isinstance(e.value, ValueError)
    assert e.value.path == "bad.toml" and e.value.line == k + 1
    assert e.value.field == "spacing"
    assert "bad.toml" in str(e.value) and str(k + 1) in str(e.value)


def test_scene_file_errors_carry_the_path(tmp_path):
    missing = tmp_path / "none.toml"
    with pytest.raises(illum.InputError) as e:
        illum.Scene.load(missing)
    assert e.value.path == str(missing) and e.value.line is None
    bad = tmp_path / "bad.toml"
    bad.write_text('[[light]]\ntype = "point"\nposition = [0, 0, 3]\nflux_lm = "much"\n')
    with pytest.raises(illum.InputError) as e:
        illum.Scene.load(bad)
    assert e.value.path == str(bad) and e.value.line == 4 and e.value.field == "flux_lm"


def test_unknown_table_error_names_the_table_and_survives_pickling(tmp_path):
    """An unknown table is a whole-table fault: ``.field`` and ``.table`` are its name as
    written (the Rust error's key part is empty), and both survive pickling (a Dask
    worker's error reaches the client pickled; ``.table`` was lost)."""
    import pickle

    bad = tmp_path / "bad.toml"
    bad.write_text('[[boxes]]\nname = "a"\n')
    with pytest.raises(illum.InputError) as e:
        illum.Scene.load(bad)
    assert e.value.field == "[[boxes]]" and e.value.table == "[[boxes]]"
    assert e.value.line == 1 and "did you mean [[box]]?" in e.value.message
    back = pickle.loads(pickle.dumps(e.value))
    assert (back.path, back.line, back.field, back.table, back.message) == (
        e.value.path,
        e.value.line,
        e.value.field,
        e.value.table,
        e.value.message,
    )


def test_bad_arguments_raise_type_and_value_errors(office):
    with pytest.raises(TypeError, match="text"):
        illum.Scene.from_toml(b"x = 1")
    with pytest.raises(TypeError, match="progress"):
        office.calc(progress="yes")
    with pytest.raises(ValueError, match="threads"):
        office.calc(threads=0)


def test_progress_callback_sees_the_work_and_can_stop_it(office):
    seen = []
    office.calc(
        interreflection=False, progress=lambda stage, done, total: seen.append((stage, done, total))
    )
    assert seen and seen[-1][1] == seen[-1][2] > 0  # the last report: all work done

    class Stop(Exception):
        pass

    def stop(stage, done, total):
        raise Stop

    big = illum.Scene.from_toml(
        (EXAMPLES / "office.toml").read_text().replace("spacing = 0.1", "spacing = 0.01"),
        base_dir=EXAMPLES,
    )
    with pytest.raises(Stop):
        big.calc(progress=stop)


def test_ctrl_c_cancels_a_calculation_promptly():
    import _thread
    import threading
    import time

    big = illum.Scene.from_toml(
        (EXAMPLES / "office.toml").read_text().replace("spacing = 0.1", "spacing = 0.002"),
        base_dir=EXAMPLES,
    )  # 3000 × 2000 points: minutes of work
    timer = threading.Timer(0.3, _thread.interrupt_main)  # as Ctrl-C does
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        big.calc(interreflection=False)
    assert time.perf_counter() - t0 < 10.0

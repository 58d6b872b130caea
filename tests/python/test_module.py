"""graspcheck's Python module: each function against analytic values and against the CLI,
which calls the same library function (bit-identical results for the same inputs)."""
import csv
import json
import math
import re
import threading
import time

import numpy as np
import pytest

import graspcheck as gc
from conftest import BOX, MUG, SOURCE_DIR, read_json

BOX_SIZE = np.array([0.06, 0.04, 0.12])  # m, assets/objects/objects.json


def test_version_carries_git_describe(cli):
    assert re.fullmatch(r"\d+\.\d+\.\d+\+\S+", gc.__version__), gc.__version__
    assert cli("--version").strip() == "graspcheck " + gc.__version__


def test_load_mesh_gives_the_box_in_metres():
    V, F = gc.load_mesh(BOX)
    assert V.dtype == np.float64 and V.shape == (8, 3)
    assert F.dtype == np.int32 and F.shape == (12, 3)
    np.testing.assert_array_equal(V.max(axis=0) - V.min(axis=0), BOX_SIZE)
    assert F.min() == 0 and F.max() == 7
    V_mm, _ = gc.load_mesh(BOX, units="mm")  # the same file read as millimetres
    np.testing.assert_allclose(V_mm, V * 1e-3, rtol=0, atol=1e-18)


def test_mass_properties_are_the_box_and_match_inspect(cli):
    mp = gc.mass_properties(BOX)
    a, b, c = BOX_SIZE
    assert mp["volume"] == pytest.approx(a * b * c, rel=1e-12)
    np.testing.assert_allclose(mp["center_of_mass"], [0, 0, c / 2], atol=1e-15)
    V = a * b * c  # unit density: mass = volume
    np.testing.assert_allclose(np.diag(mp["inertia"]), V / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b]),
                               rtol=1e-12)
    assert mp["source"] == "exact"
    j = json.loads(cli("inspect", BOX, "--json"))
    assert mp["volume"] == j["volume"]
    assert mp["center_of_mass"].tolist() == j["center_of_mass"]
    assert mp["inertia"].tolist() == j["inertia"]
    assert mp["principal_moments"].tolist() == j["principal_moments"]
    assert mp["principal_axes"].T.tolist() == j["principal_axes"]  # inspect lists the columns


def _four_contacts():
    # Two opposing pairs on a 2 x 2 x 2 cube's faces x = +-1 and y = +-1, inward normals.
    p = np.array([[1, 0, 0.3], [-1, 0, 0.3], [0, 1, -0.3], [0, -1, -0.3]], dtype=float)
    n = -p.copy()
    n[:, 2] = 0
    return {"position": p, "normal": n}


def test_quality_matches_the_quality_command(cli, tmp_path):
    contacts = _four_contacts()
    q = gc.quality(contacts, mu=0.5, com=[0, 0, 0], rho=1.0, edges=8)
    assert q["force_closure"] and q["epsilon"] > 0
    doc = {"mu": 0.5, "com": [0, 0, 0], "rho": 1.0, "edges": 8,
           "contacts": [{"position": p.tolist(), "normal": n.tolist()} for p, n in zip(contacts["position"], contacts["normal"])]}
    (tmp_path / "c.json").write_text(json.dumps(doc))
    j = json.loads(cli("quality", tmp_path / "c.json"))
    for key in ("force_closure", "epsilon", "epsilon_inf", "volume", "sigma_min", "wrench_count", "epsilon_method"):
        assert q[key] == j[key], key
    # Frictionless contacts never give force closure (docs/metrics.md): epsilon 0.
    q0 = gc.quality(np.hstack([contacts["position"], contacts["normal"]]), mu=0.0, com=[0, 0, 0], rho=1.0)
    assert not q0["force_closure"] and q0["epsilon"] == 0


def test_errors_carry_the_named_code():
    with pytest.raises(gc.Error) as e:
        gc.load_mesh("/nonexistent/mesh.obj")
    assert e.value.code == "file_not_found" and "/nonexistent/mesh.obj" in e.value.message
    with pytest.raises(gc.Error) as e:
        gc.quality(_four_contacts(), mu=0.5, com=[0, 0, 0], rho=0.0)
    assert e.value.code == "invalid_argument"
    with pytest.raises(gc.Error) as e:
        gc.plan(BOX, gripper="no_such_gripper", candidates=5)
    assert e.value.code == "file_not_found" and "parallel_jaw" in e.value.message
    with pytest.raises(gc.Error) as e:
        gc.validate(BOX, "parallel_jaw", np.eye(4)[None], protocols=["juggle"])
    assert e.value.code == "invalid_argument"
    assert issubclass(gc.Error, RuntimeError)


def _quaternion_wxyz(R):
    """Any unit quaternion of R (the reader normalises and converts it back)."""
    w = math.sqrt(max(0.0, 1 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    if w > 1e-3:
        return [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)]
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(max(0.0, 1 + R[i, i] - R[j, j] - R[k, k])) * 2
    q = [0.0] * 4
    q[0] = (R[k, j] - R[j, k]) / s
    q[1 + i] = s / 4
    q[1 + j] = (R[j, i] + R[i, j]) / s
    q[1 + k] = (R[k, i] + R[i, k]) / s
    return q


def test_plan_matches_the_plan_command(cli, tmp_path):
    p = gc.plan(MUG, gripper="parallel_jaw", candidates=60, seed=3)
    g = p["grasps"]
    n = len(g["id"])
    assert n == 60 - p["counts"]["duplicates"] and g["X_OG"].shape == (n, 4, 4) and p["counts"]["generated"] == 60
    assert all(len(v) == n for k, v in g.items())
    assert g["feasible"].sum() == p["counts"]["feasible"] > 0
    np.testing.assert_array_equal(g["rank"][g["feasible"]], np.arange(p["counts"]["feasible"]))
    cli("plan", MUG, "--gripper", "parallel_jaw", "--candidates", 60, "--seed", 3, "--out", tmp_path)
    doc = read_json(tmp_path / "grasps.json")
    assert doc["counts"] == p["counts"]
    cands = doc["candidates"]
    assert [c["id"] for c in cands] == g["id"].tolist()
    for k, c in enumerate(cands):
        assert c["rank"] == g["rank"][k] and c["opening"] == g["opening"][k] and c["score"] == g["score"][k]
        assert c["feasible"] == g["feasible"][k]
        for m in ("epsilon", "epsilon_inf", "sigma_min", "facet_centrality"):
            assert c["metrics"][m] == g[m][k], (k, m)
        assert c["X_OG"]["position"] == g["X_OG"][k, :3, 3].tolist()
        # grasps.json stores the rotation as a quaternion: equal to the last bits of its encoding.
        R = gc.read_grasps(tmp_path / "grasps.json")["X_OG"][k, :3, :3]
        np.testing.assert_allclose(R, g["X_OG"][k, :3, :3], rtol=0, atol=1e-15)
        assert c["filters"]["collision"] == g["collision_verdict"][k]


def test_validate_matches_the_validate_command(cli, tmp_path):
    planned = gc.plan(MUG, candidates=60, seed=3)["grasps"]
    X = planned["X_OG"][planned["feasible"]][:4]
    # Another planner's poses, as a CSV of positions and quaternions (docs/grasps_format.md).
    path = tmp_path / "poses.csv"
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "y", "z", "qw", "qx", "qy", "qz"])
        for T in X:
            w.writerow([repr(v) for v in [*T[:3, 3], *_quaternion_wxyz(T[:3, :3])]])
    poses = gc.read_grasps(path)["X_OG"]   # the poses exactly as the command reads them
    np.testing.assert_allclose(poses, X, rtol=0, atol=1e-12)
    protocols = ["close", "gravity6", "shake"]
    records = gc.validate(MUG, "parallel_jaw", poses, protocols=protocols, jobs=1)
    cli("validate", path, "--object", MUG, "--gripper", "parallel_jaw", "--protocols", ",".join(protocols),
        "--jobs", 2, "--out", tmp_path / "v")
    theirs = gc.records_from_jsonl(tmp_path / "v" / "trials.jsonl")
    n = len(poses)
    assert set(records) == set(theirs)
    assert {len(v) for v in records.values()} == {n}
    assert records["grasp_id"].tolist() == list(range(n))
    for p in protocols:
        assert records[p + ".outcome"].dtype == object and all(isinstance(o, str) for o in records[p + ".outcome"])
    compared = 0
    for name, ours in records.items():
        if name == "wall_time":
            continue
        for a, b in zip(ours.tolist(), theirs[name].tolist()):
            same = a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))
            assert same, (name, a, b)
            compared += 1
    assert compared > 20 * n


def _top_down(top, angle, depth=0.03):
    """parallel_jaw's palm above the object, approach (+z of G) pointing down, turned by
    `angle` about the vertical; its pads (102 mm along the approach) `depth` below `top`."""
    c, s = math.cos(angle), math.sin(angle)
    X = np.eye(4)
    X[:3, :3] = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.diag([1, -1, -1])
    X[:3, 3] = [0, 0, top + 0.102 - depth]
    return X


def test_validate_records_are_a_table():
    top = BOX_SIZE[2]
    poses = np.array([_top_down(top, 0.0), _top_down(top, math.pi / 2)])
    records = gc.validate(BOX, "parallel_jaw", poses, protocols=["close"])
    assert all(isinstance(v, np.ndarray) and v.ndim == 1 and len(v) == 2 for v in records.values())
    assert records["close.outcome"].dtype == object and records["held_all"].dtype == bool
    pandas = pytest.importorskip("pandas")
    frame = pandas.DataFrame(records)
    assert frame.shape[0] == 2 and "close.outcome" in frame.columns


def test_long_calls_release_the_gil():
    done = threading.Event()
    result = {}

    def work():
        result["plan"] = gc.plan(MUG, candidates=200, seed=1)
        done.set()

    t = threading.Thread(target=work)
    t0 = time.perf_counter()
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # runs only while the planner is not holding the GIL
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - t0
    assert len(result["plan"]["grasps"]["id"]) == 200
    # A held GIL would leave this thread a tick or two before and after the library call;
    # released, it ticks every millisecond or so (less on a loaded machine) through the call.
    assert ticks >= 20, (ticks, elapsed)


def test_render_gives_an_rgb_picture_of_the_object_and_the_gripper():
    img = gc.render(BOX, width=160, height=120, ground=False)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    background = img[0, 0]
    covered = np.any(img != background, axis=2)
    assert covered[60, 80] and 0.02 < covered.mean() < 0.9
    pose = np.eye(4)
    pose[2, 3] = -0.04   # palm below the box's bottom half, approaching along +z
    with_hand = gc.render(BOX, kind="grasp", gripper="parallel_jaw", pose=pose, width=160, height=120, ground=False)

    def cool(im):  # the gripper's grey-blue (render/figures.h kGripper), never the object's warm grey
        im = im.astype(int)
        return (im[..., 2] > im[..., 0] + 8).sum()

    assert cool(img) == 0 and cool(with_hand) > 200
    with pytest.raises(gc.Error) as e:
        gc.render(BOX, kind="nonsense")
    assert e.value.code == "invalid_argument"


def test_the_docs_example_runs(tmp_path, monkeypatch):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    block = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    assert len(block.strip().splitlines()) <= 20
    monkeypatch.chdir(SOURCE_DIR)
    scope = {}
    exec(compile(block, "docs/python.md", "exec"), scope)
    assert len(scope["records"]["grasp_id"]) == len(scope["poses"])


def test_records_from_jsonl_follows_the_torn_line_rule(cli, tmp_path):
    """The module reads trials.jsonl with the library's one reader (docs/suite.md): a torn last
    line is left out with a warning naming it, as `render sheet` and `run --report-only` do; a
    damaged line before the last is unreadable_format, as for every command."""
    plan = tmp_path / "plan"
    cli("plan", BOX, "--candidates", 40, "--out", plan)
    cli("validate", plan / "grasps.json", "--grasps", 3, "--protocols", "close", "--out", tmp_path / "v")
    journal = tmp_path / "v" / "trials.jsonl"
    lines = journal.read_text().splitlines()
    assert len(lines) == 3
    whole = gc.records_from_jsonl(journal)
    assert whole["grasp_id"].tolist() == [json.loads(l)["grasp_id"] for l in lines]
    # An interrupted append: two whole records and half of the third, without its newline.
    torn = tmp_path / "torn.jsonl"
    torn.write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][: len(lines[2]) // 2])
    with pytest.warns(UserWarning, match=r"torn\.jsonl:3: torn last line"):
        read = gc.records_from_jsonl(torn)
    assert read["grasp_id"].tolist() == whole["grasp_id"].tolist()[:2]
    # A terminated last line that is not JSON is torn too.
    torn.write_text(lines[0] + "\n" + lines[1][:10] + "\n")
    with pytest.warns(UserWarning, match=r"torn\.jsonl:2: torn last line"):
        assert len(gc.records_from_jsonl(torn)["grasp_id"]) == 1
    # Damage before the last line is not an interrupted write: a named error.
    torn.write_text(lines[0][:10] + "\n" + lines[1] + "\n")
    with pytest.raises(gc.Error) as e:
        gc.records_from_jsonl(torn)
    assert e.value.code == "unreadable_format" and "torn.jsonl:1:" in str(e.value)
    with pytest.raises(gc.Error) as e:
        gc.records_from_jsonl(tmp_path / "missing.jsonl")
    assert e.value.code == "file_not_found"

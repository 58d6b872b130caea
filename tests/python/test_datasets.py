"""Dataset grasp files from Python: arrays NumPy itself wrote (np.save, np.savez_compressed) read
by graspcheck's readers, and imported poses scored by closing to the planned metrics."""
import math

import numpy as np

import graspcheck as gc
from conftest import BOX


def _rotations(n, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)


def test_numpy_written_poses_and_graspnet_groups_round_trip(tmp_path):
    n = 6
    X = np.tile(np.eye(4), (n, 1, 1))
    X[:, :3, :3] = _rotations(n, 1)
    X[:, :3, 3] = np.random.default_rng(2).uniform(-0.1, 0.1, size=(n, 3))
    np.save(tmp_path / "poses.npy", X.astype(np.float64))
    d = gc.read_dataset(tmp_path / "poses.npy")
    assert d["format"] == "poses" and d["frame"] == "palm"
    np.testing.assert_array_equal(d["X_OA"], X)
    # A GraspGroup (N x 17) compressed by NumPy (deflate members), in float32 as graspnetAPI stores it.
    g = np.zeros((n, 17), dtype=np.float32)
    g[:, 0] = np.linspace(0.1, 0.6, n)           # score
    g[:, 1] = 0.05                               # width
    g[:, 3] = 0.02                               # depth
    g[:, 4:13] = X[:, :3, :3].reshape(n, 9)
    g[:, 13:16] = X[:, :3, 3]
    np.savez_compressed(tmp_path / "group.npz", grasp_group=g)
    d = gc.read_dataset(tmp_path / "group.npz", gripper="parallel_jaw")
    assert d["format"] == "graspnet" and d["label_name"] == "score"
    np.testing.assert_array_equal(d["label"], g[:, 0].astype(np.float64))
    np.testing.assert_array_equal(d["width"], g[:, 1].astype(np.float64))
    R = g[:, 4:13].astype(np.float64).reshape(n, 3, 3)
    np.testing.assert_allclose(d["X_OA"][:, :3, :3], R, atol=1e-6)  # float32, re-orthonormalised
    tips = g[:, 13:16].astype(np.float64) + 0.02 * d["X_OA"][:, :3, 0]
    np.testing.assert_allclose(d["X_OA"][:, :3, 3], tips, atol=1e-7)
    # The palm's approach (+z of parallel_jaw's G) is GraspNet's approach (x).
    np.testing.assert_allclose(d["X_OG"][:, :3, 2], d["X_OA"][:, :3, 0], atol=1e-12)


def test_imported_poses_get_the_planned_metrics(cli, tmp_path):
    planned = gc.plan(BOX, candidates=40, seed=5)["grasps"]
    keep = planned["geometric_ok"]
    X = planned["X_OG"][keep][:4]
    np.save(tmp_path / "poses.npy", X)
    cli("validate", tmp_path / "poses.npy", "--object", BOX, "--gripper", "parallel_jaw", "--protocols", "close",
        "--collision", "hull", "--out", tmp_path / "v")
    records = gc.records_from_jsonl(tmp_path / "v" / "trials.jsonl")
    for m in ("epsilon", "epsilon_inf", "sigma_min"):
        ours = records["metrics." + m]
        theirs = planned[m][keep][:4]
        assert ours.tolist() == theirs.tolist(), m

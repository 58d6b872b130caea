"""graspcheck from Python: plan grasps analytically, validate them in Bullet, render them.

Every function calls the same library function as the matching ``graspcheck`` command (the CLI
and this module are two front-ends of one library), so the same inputs give bit-identical
results. Units are SI (m, kg, N), poses are 4 x 4 ``X_OG`` arrays: the palm frame G in the
object frame O. Errors raise :class:`graspcheck.Error`, whose ``code`` is the library's error
name (``"file_not_found"``, ``"unreadable_format"``, ``"invalid_argument"``, ...).
Long calls release the GIL. See docs/python.md.
"""
import json as _json
import warnings as _warnings

import numpy as _np

from . import _core
from ._core import Error, asset_directory

__version__ = _core.__version__
# The commands' defaults (planner/settings.h, the table in docs/cli.md), so that a call without
# an argument means what the command without its flag means.
_DEFAULTS = _core.defaults()
__all__ = ["Error", "asset_directory", "load_mesh", "mass_properties", "quality", "plan", "read_grasps",
           "read_dataset", "validate", "records_from_jsonl", "render", "__version__"]


def load_mesh(path, scale=1.0, units=None):
    """Loads and cleans a mesh as every command does; returns (V, F): V (n, 3) float64 in
    metres, F (m, 3) int32 vertex indices."""
    return _core.load_mesh(str(path), scale, units or "")


def mass_properties(path, scale=1.0, units=None):
    """`graspcheck inspect`'s mass properties for unit density: volume (m^3), center_of_mass (3,),
    inertia (3, 3) about the COM in the mesh frame, principal_moments (3,), principal_axes
    (3, 3, one axis per column), source ("exact", ...), warnings."""
    return _core.mass_properties(str(path), scale, units or "")


def quality(contacts, mu, com, rho, edges=_DEFAULTS["edges"], model=_DEFAULTS["contact_model"], torsional=0.01,
            reference=False, volume=True):
    """`graspcheck quality`: every wrench-space metric of given contacts (docs/metrics.md).

    contacts: {"position": (k, 3), "normal": (k, 3) inward unit normals, optional "finger" (k,),
    "weight" (k,)}, or a (k, 6) array [position, normal]. Returns the command's report as a dict:
    force_closure, epsilon, epsilon_inf, volume (None when volume=False), sigma_min,
    facet_centrality (None: needs the mesh), wrench_count, epsilon_method, parameters,
    contacts, conventions."""
    if not isinstance(contacts, dict):
        c = _np.asarray(contacts, dtype=float)
        if c.ndim != 2 or c.shape[1] != 6:
            raise ValueError("contacts must be a dict or a (k, 6) array [position, normal]")
        contacts = {"position": c[:, :3], "normal": c[:, 3:]}
    return _core.quality(contacts, mu, _np.asarray(com, dtype=float), rho, edges, model, torsional, reference, volume)


def plan(mesh, gripper="parallel_jaw", candidates=_DEFAULTS["candidates"], seed=_DEFAULTS["seed"], mu=None,
         edges=_DEFAULTS["edges"], contact_model=_DEFAULTS["contact_model"], scale=1.0, units=None,
         threads=_DEFAULTS["threads"], sampling="extent"):
    """`graspcheck plan MESH|SCENE` (without --decompose), with the command's defaults.

    Returns {"grasps": columns, "counts", "params", "seconds", "gripper_too_small",
    "warnings", "notes"}; the columns, one row per candidate in the order of grasps.json
    (feasible first by score): X_OG (N, 4, 4), id, rank (-1 unranked), opening (m), score,
    epsilon, epsilon_inf, volume, sigma_min, facet_centrality, force_closure, feasible,
    geometric_ok, the four filter verdicts, reason, num_contacts. mu None: the gripper's friction."""
    return _core.plan(str(mesh), gripper, candidates, seed, 0.0 if mu is None else mu, edges, contact_model, scale,
                      units or "", threads, sampling)


def read_grasps(path):
    """Another planner's grasps (JSON or CSV, docs/grasps_format.md) or a grasps.json, read as
    `graspcheck validate` reads them: the same columns as plan()["grasps"]."""
    return _core.read_grasps(str(path))


def read_dataset(path, format=None, gripper=None, frame=None):
    """A dataset's grasp file (docs/datasets.md), read by the reader `graspcheck validate` uses:
    ACRONYM .h5, isaac_grasp .yaml, GraspNet .npy/.npz (N x 17), N x 4 x 4 poses .npy/.csv,
    MultiGripperGrasp .json (format None: from the extension and contents).

    Returns {"format", "frame", "X_OA" (N, 4, 4) the dataset's gripper frame in the object frame,
    "width" (N,) m, "label_name", "label" (N,), "graded_name", "graded" (N,) (NaN where absent),
    "names", "gripper", "object" (mesh path, scale, mass, density, friction)}; with a gripper
    also "X_OG" (N, 4, 4), the palm poses validate simulates (frame None: the file's)."""
    return _core.read_dataset(str(path), format or "", gripper or "", frame or "")


def validate(mesh, gripper, poses, protocols=None, jobs=_DEFAULTS["jobs"], scale=1.0, collision="acd", openings=None,
             time_step=None, iterations=None, density=None, mass=None, friction=None, grip_force=None, notes=None):
    """`graspcheck validate GRASPS --object MESH --gripper G`, for poses in memory.

    poses: (N, 4, 4) X_OG (any planner's, in the object frame), run in order with ids 0..N-1.
    protocols: names (default: the command's, close, gravity6, shake, wrench, lift). Returns the
    trial records as a dict of equal-length 1-D arrays (pandas.DataFrame(records) takes it): one
    column per scalar of a trials.jsonl record, nested objects joined with '.', each protocol's
    fields prefixed by its name (e.g. "shake.outcome"); lists are kept as Python lists in
    object columns. The other
    arguments are the command's flags (None: its default). notes: a list that receives the
    loader's notes (the command prints them as "note:")."""
    sim = {k: v for k, v in dict(time_step=time_step, iterations=iterations, density=density, mass=mass,
                                  friction=friction, grip_force=grip_force).items() if v is not None}
    lines, load_notes = _core.validate(str(mesh), gripper, _np.asarray(poses, dtype=float),
                                  [] if openings is None else [float(o) for o in openings],
                                  list(protocols or []), jobs, scale, collision, sim)
    if notes is not None:
        notes.extend(load_notes)
    return _columns([_json.loads(line) for line in lines])


def records_from_jsonl(path):
    """The records of a trials.jsonl (from `graspcheck validate` or `run`) as validate() returns
    them, so the CLI's results and the module's line up column by column. Read by the library's
    one reader with its torn-line rule (docs/suite.md): a torn last line (an interrupted write)
    is left out with a UserWarning naming it; a damaged line anywhere else raises Error
    ("unreadable_format")."""
    lines, torn = _core.read_trials(str(path))
    for w in torn:
        _warnings.warn(w)
    return _columns([_json.loads(line) for line in lines])


def render(mesh, kind="object", gripper="parallel_jaw", pose=None, width=_DEFAULTS["width"],
           height=_DEFAULTS["height"], view="iso", supersample=_DEFAULTS["supersample"], ground=True, scale=1.0):
    """An (height, width, 3) uint8 picture, rendered offscreen (OSMesa): kind "object", "axes"
    (the inertial frame) or "grasp" (the gripper, open, at pose X_OG). view: a named view
    (iso, front, side, top, ...)."""
    return _core.render(str(mesh), kind, gripper, None if pose is None else _np.asarray(pose, dtype=float), width,
                        height, view, supersample, ground, scale)


def _flatten(record):
    """One trials.jsonl record as {column: value}."""
    out = {}

    def put(prefix, value):
        if isinstance(value, dict):
            for k, v in value.items():
                put(prefix + "." + k if prefix else k, v)
        else:
            out[prefix] = value

    for key, value in record.items():
        if key == "states":
            continue  # poses along the trial, for snapshots; not a table column
        if key == "protocols":
            for p in value:
                name = p.get("protocol", "?")
                for k, v in p.items():
                    if k != "protocol":
                        put(name + "." + k, v)
        else:
            put(key, value)
    return out


def _columns(records):
    flat = [_flatten(r) for r in records]
    names = []
    for f in flat:
        for k in f:
            if k not in names:
                names.append(k)
    columns = {}
    for name in names:
        values = [f.get(name) for f in flat]
        present = [v for v in values if v is not None]
        if present and all(isinstance(v, bool) for v in present) and len(present) == len(values):
            columns[name] = _np.array(values, dtype=bool)
        elif present and all(isinstance(v, int) and not isinstance(v, bool) for v in present) and len(present) == len(values):
            columns[name] = _np.array(values, dtype=_np.int64)
        elif present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
            columns[name] = _np.array([_np.nan if v is None else float(v) for v in values], dtype=float)
        else:
            col = _np.empty(len(values), dtype=object)
            col[:] = values
            columns[name] = col
    return columns

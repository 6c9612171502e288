"""omninav from Python: calibrations, pixels and rays, one leg through the perception pipeline,
and the readers of a run's outputs.

    import omninav
    calib = omninav.load_calibration("default")          # a file or a built-in name
    rays = calib.camera.unproject(pixels)                # (N, 2) -> (N, 3), NaN rows if invalid
    leg = omninav.process_leg("leg_images/", calib, 1.25)
    leg.status, leg.cam0_from_camk[-1], leg.edge_points  # "ok", a 4x4, (M, 3) metres
    run = omninav.read_run("out/run")                    # run.json as a dict
    cloud = omninav.read_map("out/run")                  # map.ply as arrays

Bad input raises omninav.InputError (a ValueError) with the CLI's one-line message.
"""

import json
import os
from dataclasses import dataclass

import numpy as np

from ._omninav import Calibration, Camera, InputError, load_calibration, read_image, __version__
from . import _omninav

__all__ = ["Calibration", "Camera", "InputError", "LegResult", "MapCloud", "load_calibration",
           "process_leg", "read_image", "read_map", "read_run", "__version__"]


@dataclass
class LegResult:
    """One leg through the pipeline. The arrays are in the first camera's frame (metres when the
    leg's odometry gave the scale); `motion` and `decision` are motion.json and decision.json as
    `omninav process` writes them (docs/reference/outputs.md)."""
    status: str                  # the motion's status: "ok" or why it was refused
    cam0_from_camk: np.ndarray   # (N, 4, 4) per image; NaN where not estimated
    edge_points: np.ndarray      # (M, 3)
    edge_depth_sigma: np.ndarray  # (M,) 1-sigma depth uncertainty
    plane_points: np.ndarray     # (K, 3) the points planes were built from
    heading_change_deg: float    # the decision: counter-clockwise from the current heading
    motion: dict
    decision: dict


def process_leg(images, calib, distance_m, settings=None, seed=0, robot_radius_m=0.25):
    """The perception pipeline on one forward leg, as `omninav process --images DIR --distance M`.

    images: a folder of the leg's images (PNG, JPEG, PGM; in file-name order) or a list of numpy
    arrays ((H, W) uint8 or uint16 grey, (H, W, 3) uint8 RGB). distance_m: the odometry's metres
    from the first image to the last (the images equally spaced). settings: {"pipeline.x.y": value}
    with the names `omninav options` lists. seed: RANSAC's seed (`--seed`)."""
    if isinstance(images, (str, os.PathLike)):
        images = os.fspath(images)
    else:
        images = list(images)
    raw = _omninav._process_leg(images, calib, float(distance_m), dict(settings or {}), int(seed),
                                float(robot_radius_m))
    return LegResult(**raw)


def _file_in(path, name):
    path = os.fspath(path)
    return os.path.join(path, name) if os.path.isdir(path) else path


def read_run(path):
    """run.json of a run (the file, or the run's output folder) as a dict."""
    file = _file_in(path, "run.json")
    try:
        with open(file, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"{file}: cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{file}:{e.lineno}: not JSON: {e.msg}") from None


@dataclass
class MapCloud:
    """A run's map.ply (world frame, metres): one point per voxel."""
    points: np.ndarray   # (N, 3)
    colours: np.ndarray  # (N, 3) uint8 RGB: edge points blue, plane points orange
    stop: np.ndarray     # (N,) the last stop that saw each point
    count: np.ndarray    # (N,) how many points were fused into it
    is_edge: np.ndarray  # (N,) bool: an edge point (else a plane point)


def read_map(path):
    """map.ply of a run (the file, or the run's output folder)."""
    file = _file_in(path, "map.ply")
    try:
        with open(file, encoding="ascii") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{file}: cannot read: {e}") from None
    if not lines or lines[0] != "ply" or "end_header" not in lines:
        raise InputError(f"{file}:1: not an ASCII PLY file")
    header_end = lines.index("end_header")
    names = [l.split()[-1] for l in lines[:header_end] if l.startswith("property ")]
    count = next((int(l.split()[2]) for l in lines[:header_end]
                  if l.startswith("element vertex ")), None)
    wanted = ["x", "y", "z", "red", "green", "blue", "stop", "count"]
    if count is None or names != wanted:
        raise InputError(f"{file}: expected vertices with properties {' '.join(wanted)}")
    body = lines[header_end + 1:header_end + 1 + count]
    if len(body) != count:
        raise InputError(f"{file}: {count} vertices declared, {len(body)} present")
    try:
        table = np.array([[float(v) for v in l.split()] for l in body], dtype=float)
    except ValueError:
        raise InputError(f"{file}: a vertex that is not numbers") from None
    table = table.reshape(count, len(wanted))
    colours = table[:, 3:6].astype(np.uint8)
    edge_rgb = np.array(_omninav._edge_point_rgb, dtype=np.uint8)
    return MapCloud(points=table[:, 0:3], colours=colours, stop=table[:, 6].astype(int),
                    count=table[:, 7].astype(int), is_edge=np.all(colours == edge_rgb, axis=1))

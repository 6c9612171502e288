"""The Python module against the CLI it shares its code with (OMNINAV_CLI: the omninav binary)."""

import json
import os
import subprocess

import numpy as np
import pytest

import omninav

CLI = os.environ.get("OMNINAV_CLI", "omninav")
SOURCE = os.path.join(os.path.dirname(__file__), "..", "..")


def cli(*args, check=True):
    return subprocess.run([CLI, *args], check=check, capture_output=True, text=True)


def cli_rays(calib, pixels):
    text = "\n".join(f"{u!r},{v!r}" for u, v in pixels) + "\n"
    out = subprocess.run([CLI, "camera", "unproject", "--calib", calib, "--stdin"], input=text,
                         check=True, capture_output=True, text=True).stdout.splitlines()
    return np.array([[np.nan] * 3 if l == "invalid" else [float(v) for v in l.split()]
                     for l in out])


@pytest.mark.parametrize("calib", ["default", "mei_640x480", "ocam_1024x768",
                                   os.path.join(SOURCE, "calib", "mei_1280x960.yaml")])
def test_unproject_agrees_with_the_cli(calib):
    camera = omninav.load_calibration(calib).camera
    rng = np.random.default_rng(7)
    pixels = rng.uniform([0, 0], [camera.width, camera.height], size=(200, 2))
    ours = camera.unproject(pixels)
    theirs = cli_rays(calib, pixels)
    assert ours.shape == (200, 3)
    assert np.array_equal(np.isnan(ours), np.isnan(theirs))
    valid = ~np.isnan(ours[:, 0])
    assert valid.sum() > 50  # the annulus holds many of them, and some fall outside
    assert (~valid).sum() > 0
    assert np.max(np.abs(ours[valid] - theirs[valid])) < 1e-9
    assert np.allclose(np.linalg.norm(ours[valid], axis=1), 1.0)


def test_project_inverts_unproject():
    camera = omninav.load_calibration("default").camera
    pixels = np.array([[100.0, 200.0], [300.5, 240.25], [0.0, 0.0]])
    rays = camera.unproject(pixels)
    back = camera.project(rays * 3.0)  # any point along the ray
    assert np.isnan(rays[2]).all() and np.isnan(back[2]).all()
    assert np.max(np.abs(back[:2] - pixels[:2])) < 1e-6
    assert camera.project(np.array([0.0, 0.0, 1.0])).shape == (1, 2)  # one point as 1-D


def test_bad_input_raises_input_error_with_the_cli_message(tmp_path):
    missing = str(tmp_path / "nope.yaml")
    with pytest.raises(omninav.InputError) as raised:
        omninav.load_calibration(missing)
    cli_line = cli("camera", "info", "--calib", missing, check=False)
    assert cli_line.returncode == 2
    assert cli_line.stderr.strip() == "omninav: error: " + str(raised.value)
    assert isinstance(raised.value, ValueError)
    camera = omninav.load_calibration("default").camera
    with pytest.raises(omninav.InputError, match=r"shape \(N, 2\)"):
        camera.unproject(np.zeros((4, 3)))
    with pytest.raises(omninav.InputError, match="distance_m"):
        omninav.process_leg([np.zeros((2, 2), np.uint8)] * 2, omninav.load_calibration("default"), 0)
    with pytest.raises(omninav.InputError) as raised:
        omninav.process_leg([np.zeros((2, 2), np.uint8)] * 2, omninav.load_calibration("default"),
                            1.0, settings={"pipeline.decision.range_m": -1})
    cli_line = cli("process", "--images", str(tmp_path), "--distance", "1", "--out",
                   str(tmp_path / "out"), "--set", "pipeline.decision.range_m=-1", check=False)
    assert "range_m: must be in (0, 1000]" in str(raised.value)
    assert cli_line.stderr.strip() == "omninav: error: " + str(raised.value)
    with pytest.raises(omninav.InputError, match="pipeline.no_such_option"):
        omninav.process_leg([np.zeros((2, 2), np.uint8)] * 2, omninav.load_calibration("default"),
                            1.0, settings={"pipeline.no_such_option": 1})


@pytest.fixture(scope="module")
def leg(tmp_path_factory):
    """A 1.25 m leg of corridor_20m rendered by the CLI, and `omninav process` of it."""
    root = tmp_path_factory.mktemp("leg")
    poses = root / "poses.csv"
    poses.write_text("".join(f"0,{1.25 * i / 7:.6f},90\n" for i in range(8)))
    cli("render", "--world", "corridor_20m", "--poses", str(poses), "--out", str(root / "images"))
    cli("process", "--images", str(root / "images"), "--distance", "1.25", "--out",
        str(root / "out"))
    with open(root / "out" / "motion.json") as f:
        motion = json.load(f)
    return root, motion


def test_process_leg_gives_the_cli_motion(leg):
    root, motion = leg
    calib = omninav.load_calibration("default")
    from_folder = omninav.process_leg(root / "images", calib, 1.25)
    images = [omninav.read_image(p) for p in sorted((root / "images").glob("*.png"))]
    from_arrays = omninav.process_leg(images, calib, 1.25)
    assert motion["status"] == "ok"
    for result in (from_folder, from_arrays):
        assert result.status == "ok"
        assert result.cam0_from_camk.shape == (8, 4, 4)
        for k, frame in enumerate(motion["frames"]):
            assert np.max(np.abs(result.cam0_from_camk[k, :3, 3] - frame["t"])) < 1e-9
            assert np.max(np.abs(result.cam0_from_camk[k, :3, :3].ravel() - frame["R"])) < 1e-9
        assert result.motion["points"] == motion["points"]
        assert result.edge_points.shape[1] == 3 and len(result.edge_points) > 100
        assert result.edge_depth_sigma.shape == (len(result.edge_points),)
    # metric: the leg's 1.25 m along the camera's forward axis
    assert abs(np.linalg.norm(from_folder.cam0_from_camk[-1, :3, 3]) - 1.25) < 0.05


def test_rgb_arrays_are_read_as_grey(leg):
    root, _ = leg
    calib = omninav.load_calibration("default")
    grey = [omninav.read_image(p) for p in sorted((root / "images").glob("*.png"))]
    rgb = [np.repeat(g[:, :, None], 3, axis=2) for g in grey]
    a = omninav.process_leg(grey, calib, 1.25)
    b = omninav.process_leg(rgb, calib, 1.25)
    assert np.array_equal(a.cam0_from_camk, b.cam0_from_camk)
    with pytest.raises(omninav.InputError, match=r"images\[0\]"):
        omninav.process_leg([g[:100] for g in grey], calib, 1.25)


def test_a_run_and_its_map_read_back(tmp_path):
    out = tmp_path / "run"
    done = cli("run", "--world", "corridor_20m", "--max-stops", "2", "--out", str(out),
               check=False)
    assert done.returncode in (0, 1), done.stderr
    run = omninav.read_run(out)
    assert run["stops"] == 2 and len(run["per_stop"]) == 2
    cloud = omninav.read_map(out)
    assert cloud.points.shape[1] == 3 and len(cloud.points) > 100
    assert cloud.is_edge.any()
    assert set(np.unique(cloud.stop)) <= {0, 1}
    with pytest.raises(omninav.InputError, match="run.json"):
        omninav.read_run(tmp_path)
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    with pytest.raises(omninav.InputError, match="bad.ply"):
        omninav.read_map(bad)

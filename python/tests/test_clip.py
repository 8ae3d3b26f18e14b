"""motron_sim.load_clip on committed clips: BVH (gzip), the version-1 .mclip fixture, .mclip written
by the module and by `motron-sim convert`, Human3.6M text; errors name the file."""
import gzip
import math

import numpy as np
import pytest

from conftest import SOURCE_DIR, WALK, run_cli

BANDAI_JOINTS = [
    "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
    "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L", "Foot_L",
    "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"]
BANDAI_PARENTS = [-1, 0, 1, 2, 3, 2, 5, 6, 7, 2, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19]


def test_bvh_walk_known_values(ms):
    c = ms.load_clip(WALK)
    assert c.source == str(WALK)
    assert c.skeleton_name == "bandai"
    assert c.skeleton_signature == 0x9BB511FAA3A15967  # as `motron-sim info` prints it
    assert c.fps == 30.0
    assert c.num_frames == 273 and len(c) == 273
    assert c.num_joints == 21
    assert math.isclose(c.duration, 9.1)
    assert c.joint_names == BANDAI_JOINTS
    assert c.parents.dtype == np.int32 and c.parents.tolist() == BANDAI_PARENTS
    assert c.is_static == [False] * 21 and c.dynamic_joints == list(range(21))
    assert c.rotations.shape == (273, 21, 4) and c.rotations.dtype == np.float64
    assert c.root_translation.shape == (273, 3)
    # Pinned values (metres, Z-up; quaternions w, x, y, z).
    np.testing.assert_allclose(c.root_translation[0], [0.0112056005, 5.433469848633, 0.931488037109],
                               atol=1e-9)
    np.testing.assert_allclose(c.root_translation[-1],
                               [-0.027051899433, -4.641860046387, 0.916923980713], atol=1e-9)
    np.testing.assert_allclose(c.rotations[100, 0],
                               [0.517274167266, 0.521843894148, -0.439359397905, 0.516787872818],
                               atol=1e-9)
    np.testing.assert_allclose(c.rotations[100, 14],
                               [9.253111618586e-01, -7.098666497306e-04, 3.792079445207e-01,
                                2.909324000333e-04], atol=1e-9)
    np.testing.assert_allclose(c.offsets[1], [0.1573569965363, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(c.rotations, axis=-1), 1.0, atol=1e-12)
    # The walker crosses about 10 m along -y.
    assert c.root_translation[0, 1] - c.root_translation[-1, 1] > 10.0


def test_views_share_the_clip(ms):
    c = ms.load_clip(WALK)
    r = c.rotations
    del c  # the view keeps the clip alive
    assert r.shape == (273, 21, 4) and np.isfinite(r).all()
    c = ms.load_clip(WALK)
    c.root_translation[0, 2] = 2.5
    assert c.root_translation[0, 2] == 2.5


def test_legacy_mclip_fixture(ms):
    # tests/data/legacy/generate_v1.cc: exact values, no libm.
    c = ms.load_clip(SOURCE_DIR / "tests/data/legacy/clip_v1.mclip")
    assert c.skeleton_name == "h36m-dynamic-root"
    assert c.num_joints == 32 and c.num_frames == 4 and c.fps == 25.0
    f = np.arange(4)
    np.testing.assert_array_equal(c.root_translation,
                                  np.stack([0.125 * f, -0.25 + 0 * f, 0.875 + 0.0625 * f], 1))
    q = np.array([[1, 0, 0, 0], [0.5, 0.5, -0.5, 0.5], [0.6, 0, 0.8, 0], [0, -0.28, 0, 0.96]])
    for fr in range(4):
        for j in range(32):
            np.testing.assert_array_equal(c.rotations[fr, j], q[(fr + j) % 4])


def test_mclip_round_trip(ms, tmp_path):
    c = ms.load_clip(WALK)
    out = tmp_path / "walk.mclip"
    c.save(out)
    d = ms.load_clip(out)
    assert d.joint_names == c.joint_names and d.fps == c.fps
    np.testing.assert_array_equal(d.rotations, c.rotations)
    np.testing.assert_array_equal(d.root_translation, c.root_translation)


def test_cli_convert_matches(ms, cli, tmp_path):
    out = tmp_path / "walk_cli.mclip"
    run_cli(cli, "convert", WALK, out)
    a, b = ms.load_clip(WALK), ms.load_clip(out)
    np.testing.assert_array_equal(a.rotations, b.rotations)
    np.testing.assert_array_equal(a.root_translation, b.root_translation)
    np.testing.assert_array_equal(a.offsets, b.offsets)


def test_resampled(ms):
    c = ms.load_clip(WALK)
    r = c.resampled(25.0)
    assert r.fps == 25.0 and r.num_frames == 227  # frames 0..226 within the 9.07 s span
    # Frame 5 at 25 Hz (0.2 s) is frame 6 at 30 Hz: the grids coincide there.
    np.testing.assert_allclose(r.rotations[5], c.rotations[6], atol=1e-12)
    np.testing.assert_allclose(r.root_translation[5], c.root_translation[6], atol=1e-12)


def _h36m_text(frames):
    rows = []
    for f in range(frames):
        v = [0.0] * 99
        v[0], v[1], v[2] = 10.0 * f, 0.0, 0.0  # root position increments (mm)
        v[3 + 3 * 1 + 0] = 0.01 * f  # a small joint rotation (exponential map)
        rows.append(",".join("%.6f" % x for x in v))
    return "\n".join(rows) + "\n"


@pytest.mark.parametrize("gz", [False, True])
def test_h36m_text(ms, tmp_path, gz):
    text = _h36m_text(12)
    p = tmp_path / ("walking_1.txt.gz" if gz else "walking_1.txt")
    if gz:
        with gzip.open(p, "wt") as f:
            f.write(text)
    else:
        p.write_text(text)
    c = ms.load_clip(p)
    assert c.fps == 50.0 and c.num_frames == 12 and c.num_joints == 32
    assert c.joint_names[0] == "Hips"
    assert c.parents[0] == -1
    np.testing.assert_allclose(np.linalg.norm(c.rotations, axis=-1), 1.0, atol=1e-9)


def test_errors_name_the_file(ms, tmp_path):
    assert issubclass(ms.Error, RuntimeError)
    missing = tmp_path / "nothing_here.bvh"
    with pytest.raises(ms.Error, match="nothing_here.bvh"):
        ms.load_clip(missing)
    bad = tmp_path / "broken.mclip"
    bad.write_bytes(b"MOTRCLIP" + b"\0" * 10)
    with pytest.raises(ms.Error, match="broken.mclip"):
        ms.load_clip(str(bad))
    junk = tmp_path / "junk.bvh"
    junk.write_text("HIERARCHY\nnonsense\n")
    with pytest.raises(ms.Error, match="junk.bvh"):
        ms.load_clip(junk)
    with pytest.raises(ms.Error, match="clip.xyz"):
        ms.load_clip(tmp_path / "clip.xyz")


def test_with_motion(ms, tmp_path):
    c = ms.load_clip(WALK)
    q = c.rotations[10:70].copy()
    p = c.root_translation[10:70] + [1.0, 0.0, 0.0]
    d = c.with_motion(q, p)
    assert d.num_frames == 60 and d.fps == 30.0 and d.joint_names == c.joint_names
    np.testing.assert_array_equal(d.rotations, q)
    np.testing.assert_array_equal(d.root_translation, p)
    d.save(tmp_path / "moved.mclip")
    e = ms.load_clip(tmp_path / "moved.mclip")
    np.testing.assert_array_equal(e.root_translation, p)
    assert c.with_motion(q, p, fps=60).fps == 60.0
    with pytest.raises(ms.Error, match="rotations must be"):
        c.with_motion(q[:, :5], p)
    bad = q.copy()
    bad[3, 2] = [2.0, 0, 0, 0]  # not a unit quaternion
    with pytest.raises(ms.Error):
        c.with_motion(bad, p)

"""motron_sim.Forecaster against `motron-sim forecast` (the same numbers to 1e-6), its numpy-history
and streaming forms against its clip form, sampling, allocation-free queries, errors."""
import json
import math

import numpy as np
import pytest

from conftest import BANDAI_CKPT, BYE, H36M_CKPT, SOURCE_DIR, WALK, run_cli

TURN = SOURCE_DIR / "assets/mocap/benchmark/dataset-2_walk-turn-left_active_001.bvh.gz"


def h36m_text(frames):
    """A synthetic Human3.6M exponential-map file (99 numbers a line, 50 Hz, mm)."""
    rows = []
    for f in range(frames):
        v = [0.0] * 99
        v[0] = 8.0  # the root moves 8 mm a frame
        for j in range(1, 32):
            for c in range(3):
                v[3 + 3 * j + c] = 0.2 * math.sin(0.05 * f * (1 + 0.1 * j) + c) * (
                    1 if (j + c) % 2 else 0.5)
        rows.append(",".join("%.6f" % x for x in v))
    return "\n".join(rows) + "\n"


@pytest.fixture(scope="module")
def bandai(ms):
    return ms.Forecaster(BANDAI_CKPT)


@pytest.fixture(scope="module")
def walk(ms):
    return ms.load_clip(WALK)


@pytest.fixture(scope="module")
def h36m_clip_path(tmp_path_factory):
    p = tmp_path_factory.mktemp("h36m") / "synthetic_1.txt"
    p.write_text(h36m_text(160))
    return p


def cli_forecast(cli, ckpt, clip, frame, tmp_path):
    out = tmp_path / ("forecast_%d.json" % frame)
    run_cli(cli, "forecast", "--checkpoint", ckpt, "--clip", clip, "--frame", frame, "--out", out)
    return json.loads(out.read_text())


def assert_matches_cli(p, js, atol=1e-6):
    T, Z = js["steps"], js["modes"]
    N = len(js["nodes"])
    assert p["steps"] == T and p["modes_count"] == Z and p["fps"] == js["fps"]
    assert p["node_joints"].tolist() == [n["index"] for n in js["nodes"]]
    np.testing.assert_allclose(p["pi"], js["pi"], rtol=0, atol=atol)
    preds = js["predictions"]
    np.testing.assert_allclose(p["time_ms"], [x["time_ms"] for x in preds], rtol=0, atol=atol)
    w_mean = np.array([x["w_mean"] for x in preds])
    mean = np.array([[[m["mean"] for m in node] for node in x["nodes"]] for x in preds])
    cov = np.array([[[m["cov"] for m in node] for node in x["nodes"]] for x in preds])
    assert mean.shape == (T, N, Z, 4) and cov.shape == (T, N, Z, 3, 3)
    np.testing.assert_allclose(p["w_mean"], w_mean, rtol=0, atol=atol)
    np.testing.assert_allclose(p["mean"], mean, rtol=0, atol=atol)
    np.testing.assert_allclose(p["cov"], cov, rtol=0, atol=atol)
    k = int(np.argmax(js["pi"]))
    assert p["ml_mode"] == k
    np.testing.assert_allclose(p["ml_mean"], mean[:, :, k], rtol=0, atol=atol)
    if "root_position_now" in js:
        rm = np.array([[m["mean"] for m in x["root_position"]] for x in preds])
        rc = np.array([[m["cov"] for m in x["root_position"]] for x in preds])
        np.testing.assert_allclose(p["root_mean"], rm, rtol=0, atol=atol)
        np.testing.assert_allclose(p["root_cov"], rc, rtol=0, atol=atol)
        np.testing.assert_allclose(p["root_now"], js["root_position_now"], rtol=0, atol=atol)
        np.testing.assert_allclose(p["point_root"], np.einsum("k,tkc->tc", p["pi"], rm), atol=atol)
    else:
        assert p["root_mean"] is None and p["root_now"] is None


@pytest.mark.parametrize("clip,frame", [(WALK, 49), (WALK, 120), (WALK, 226), (TURN, 80)])
def test_bandai_matches_cli(ms, cli, bandai, clip, frame, tmp_path):
    js = cli_forecast(cli, BANDAI_CKPT, clip, frame, tmp_path)
    p = bandai.predict(ms.load_clip(clip), frame)
    assert_matches_cli(p, js)
    assert p["root_mean"].shape == (25, 5, 3)


@pytest.mark.parametrize("frame", [49, 60])
def test_h36m_matches_cli(ms, cli, h36m_clip_path, frame, tmp_path):
    f = ms.Forecaster(H36M_CKPT)
    assert not f.predicts_root_position
    js = cli_forecast(cli, H36M_CKPT, h36m_clip_path, frame, tmp_path)
    p = f.predict(ms.load_clip(h36m_clip_path), frame)
    assert_matches_cli(p, js)
    # Static joints stay at the identity in the full-skeleton point estimate.
    clip = ms.load_clip(h36m_clip_path)
    static = [j for j, s in enumerate(clip.is_static) if s]
    assert static and np.array_equal(p["point"][:, static], np.tile([1.0, 0, 0, 0], (25, len(static), 1)))


def test_properties(bandai):
    assert bandai.fps == 25.0 and bandai.history == 50 and bandai.horizon == 25
    assert bandai.modes == 5 and bandai.predicts_root_position
    assert bandai.skeleton_name == "bandai" and bandai.skeleton_signature == 0x9BB511FAA3A15967
    assert bandai.node_joints == list(range(21)) and len(bandai.joint_names) == 21
    assert bandai.occluded_input == "identity"
    assert "H=50" in repr(bandai)


def test_output_structure(bandai, walk):
    p = bandai.predict(walk, 150, steps=10)
    assert p["steps"] == 10 and p["mean"].shape == (10, 21, 5, 4)
    assert math.isclose(p["pi"].sum(), 1.0, abs_tol=1e-6)
    np.testing.assert_allclose(p["time_ms"], 40.0 * np.arange(1, 11))
    # The W-Mean and the modes are unit quaternions; covariances symmetric positive definite.
    np.testing.assert_allclose(np.linalg.norm(p["w_mean"], axis=-1), 1.0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(p["modes"], axis=-1), 1.0, atol=1e-9)
    c = p["cov"]
    np.testing.assert_allclose(c, np.swapaxes(c, -1, -2), atol=1e-12)
    assert (np.linalg.eigvalsh(c) > 0).all()
    # The point estimate is the W-Mean per joint (up to sign), the modes the normalised means.
    dots = np.abs(np.einsum("tjc,tjc->tj", p["point"], p["w_mean"]))
    np.testing.assert_allclose(dots, 1.0, atol=1e-9)
    m = p["mean"] / np.linalg.norm(p["mean"], axis=-1, keepdims=True)
    np.testing.assert_allclose(p["modes"], np.transpose(m, (2, 0, 1, 3)), atol=1e-12)
    # Uncertainty grows with the horizon.
    tr = np.trace(c, axis1=-2, axis2=-1).mean(axis=(1, 2))
    assert tr[-1] > tr[0]


def test_array_history_equals_clip(bandai, walk):
    r = walk.resampled(bandai.fps)
    K = 140
    a = bandai.predict(walk, K)
    b = bandai.predict(r.rotations[K - 49:K + 1], r.root_translation[K - 49:K + 1])
    for key in ("pi", "mean", "cov", "w_mean", "root_mean", "root_cov", "point", "modes"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    # float32 input is converted.
    c = bandai.predict(r.rotations[K - 49:K + 1].astype(np.float32), r.root_translation[K - 49:K + 1])
    np.testing.assert_allclose(c["pi"], a["pi"], atol=1e-4)


def test_returned_arrays_are_copies(bandai, walk):
    a = bandai.predict(walk, 100)
    pi = a["pi"].copy()
    mean = a["mean"].copy()
    bandai.predict(walk, 200)
    np.testing.assert_array_equal(a["pi"], pi)
    np.testing.assert_array_equal(a["mean"], mean)


def test_no_allocation_after_warm_up(ms, walk):
    f = ms.Forecaster(BANDAI_CKPT)
    r = walk.resampled(f.fps)
    f.predict(walk, 100)
    for k in range(101, 106):
        f.predict(walk, k)
        assert f._last_allocations == 0
    vis = np.ones((50, 21), dtype=bool)
    vis[30:, 8] = False
    f.predict(r.rotations[0:50], r.root_translation[0:50], vis)
    for k in range(3):
        f.predict(r.rotations[k:k + 50], r.root_translation[k:k + 50], vis)
        assert f._last_allocations == 0
    s = f.stream()
    for i in range(60):
        s.observe(i / f.fps, r.rotations[i], r.root_translation[i])
        s.query()
        if i > 2:
            assert s._last_allocations == 0


def test_stream_equals_predict(bandai, walk):
    r = walk.resampled(bandai.fps)
    s = bandai.stream()
    assert s.history_frames == 50
    for i in range(10):
        s.observe(i / 25.0, r.rotations[i], r.root_translation[i])
    q = s.query()
    assert q["padded"] and q["frames_seen"] == 10
    for i in range(10, 121):
        s.observe(i / 25.0, r.rotations[i], r.root_translation[i])
    q = s.query()
    assert not q["padded"] and q["frames_seen"] == 50
    assert math.isclose(q["present_time_s"], 120 / 25.0) and q["step_s"] == 0.04
    p = bandai.predict(walk, 120)
    for key in ("pi", "mean", "cov", "w_mean", "root_mean", "root_cov", "point"):
        np.testing.assert_allclose(q[key], p[key], rtol=0, atol=1e-12, err_msg=key)
    hq, hp, hv = s.history()
    np.testing.assert_allclose(hq, r.rotations[71:121], atol=1e-12)
    np.testing.assert_allclose(hp, r.root_translation[71:121], atol=1e-12)
    assert hv.all()


def test_stream_at_the_clip_rate(bandai, walk):
    # 30 Hz observations resampled to the model's 25 Hz inside the stream: the same as the clip
    # resampled beforehand (both slerp on the same grid).
    s = bandai.stream()
    for i in range(walk.num_frames):
        s.observe(i / walk.fps, walk.rotations[i], walk.root_translation[i])
    q = s.query()
    K = int(round(q["present_time_s"] * 25))
    assert K == 226
    p = bandai.predict(walk, K)
    np.testing.assert_allclose(q["mean"], p["mean"], atol=1e-6)
    np.testing.assert_allclose(q["pi"], p["pi"], atol=1e-6)


def test_stream_occlusion_equals_masked_history(bandai, walk):
    r = walk.resampled(bandai.fps)
    vis = np.ones((r.num_frames, 21), dtype=np.uint8)
    vis[90:, 8] = 0  # Hand_L lost for the last frames
    vis[100:110, 15] = 0  # Foot_L for a while
    s = bandai.stream()
    for i in range(101 + 10):
        s.observe(i / 25.0, r.rotations[i], r.root_translation[i], vis[i])
    q = s.query()
    K = 110
    p = bandai.predict(r.rotations[K - 49:K + 1], r.root_translation[K - 49:K + 1], vis[K - 49:K + 1])
    for key in ("pi", "mean", "cov", "w_mean", "root_mean"):
        np.testing.assert_allclose(q[key], p[key], rtol=0, atol=1e-12, err_msg=key)
    hq, _, hv = s.history()
    assert not hv[-1, 8] and hv[-1, 7]
    np.testing.assert_array_equal(hq[-1, 8], [1, 0, 0, 0])  # occluded joints enter as the identity
    # Occlusion changes the forecast.
    full = bandai.predict(walk, K)
    assert np.abs(full["mean"][:, 8] - p["mean"][:, 8]).max() > 1e-4


def test_dropped_frames(bandai, walk):
    r = walk.resampled(bandai.fps)
    s = bandai.stream()
    for i in range(60):
        if i in (55, 56):
            s.observe_dropped(i / 25.0)
        else:
            s.observe(i / 25.0, r.rotations[i], r.root_translation[i])
    s.query()
    hq, _, _ = s.history()
    np.testing.assert_allclose(hq[-4], r.rotations[54], atol=1e-12)
    np.testing.assert_allclose(hq[-5], r.rotations[54], atol=1e-12)


def test_sample(bandai, walk):
    p = bandai.predict(walk, 150)
    a = bandai.sample(64, seed=7)
    b = bandai.sample(64, seed=7)
    c = bandai.sample(64, seed=8)
    assert a["rotations"].shape == (64, 25, 21, 4) and a["root"].shape == (64, 25, 3)
    assert a["modes"].shape == (64,) and ((a["modes"] >= 0) & (a["modes"] < 5)).all()
    np.testing.assert_array_equal(a["rotations"], b["rotations"])
    np.testing.assert_array_equal(a["modes"], b["modes"])
    assert not np.array_equal(a["rotations"], c["rotations"])
    np.testing.assert_allclose(np.linalg.norm(a["rotations"], axis=-1), 1.0, atol=1e-4)
    # Samples stay close to the mode they were drawn from at the first step.
    for s in range(8):
        k = a["modes"][s]
        d = np.abs(np.einsum("jc,jc->j", a["rotations"][s, 0], p["modes"][k, 0]))
        assert d.min() > 0.95
    # The ML mode dominates the draws when its weight does.
    if p["pi"].max() > 0.8:
        assert (a["modes"] == p["ml_mode"]).mean() > 0.5
    st = bandai.stream()
    with pytest.raises(Exception, match="query"):
        st.sample(4)


def test_errors(ms, bandai, walk, tmp_path):
    with pytest.raises(ms.Error, match="no_such.ckpt"):
        ms.Forecaster(tmp_path / "no_such.ckpt")
    bad = tmp_path / "broken.ckpt"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(ms.Error, match="broken.ckpt"):
        ms.Forecaster(bad)
    with pytest.raises(ms.Error, match="occluded_input"):
        ms.Forecaster(BANDAI_CKPT, occluded_input="guess")
    with pytest.raises(ms.Error, match=r"dataset-2_walk_normal_001.bvh.gz: frame 48"):
        bandai.predict(walk, 48)
    with pytest.raises(ms.Error, match="frame 227"):
        bandai.predict(walk, 227)
    with pytest.raises(ms.Error, match=r"history must be \[50, 21, 4\]"):
        bandai.predict(np.zeros((49, 21, 4)))
    with pytest.raises(ms.Error, match="steps 26"):
        bandai.predict(walk, 100, steps=26)
    with pytest.raises(ms.Error, match="dataset-1_bye_normal_001.bvh.gz"):
        bandai.predict(ms.load_clip(BYE), 100)
    s = bandai.stream()
    with pytest.raises(ms.Error):
        s.query()  # before the first observation
    s.observe(0.0, walk.rotations[0])
    with pytest.raises(ms.Error, match="increase"):
        s.observe(0.0, walk.rotations[1])
    with pytest.raises(ms.Error, match="pose must be"):
        s.observe(1.0, walk.rotations[1][:5])
    f = ms.Forecaster(BANDAI_CKPT)
    with pytest.raises(ms.Error, match="predict"):
        f.sample(3)


def test_last_visible_input(ms, walk):
    f = ms.Forecaster(BANDAI_CKPT, occluded_input="last_visible")
    assert f.occluded_input == "last_visible"
    r = walk.resampled(f.fps)
    vis = np.ones(21, dtype=bool)
    s = f.stream()
    for i in range(60):
        if i >= 50:
            vis[8] = False
        s.observe(i / 25.0, r.rotations[i], r.root_translation[i], vis)
    q = s.query()
    hq, _, hv = s.history()
    assert not hv[-1, 8]
    np.testing.assert_allclose(hq[-1, 8], r.rotations[49, 8], atol=1e-12)  # held, not identity
    # The same through predict() with the mask.
    m = np.ones((50, 21), dtype=bool)
    m[-10:, 8] = False
    p = f.predict(r.rotations[10:60], r.root_translation[10:60], m)
    np.testing.assert_allclose(p["mean"], q["mean"], atol=1e-12)


def test_stream_and_predict_keep_their_own_distributions(ms, walk):
    f = ms.Forecaster(BANDAI_CKPT)
    f.predict(walk, 100)
    a = f.sample(8, seed=1)
    r = walk.resampled(f.fps)
    s = f.stream()
    for i in range(150, 200):
        s.observe(i / 25.0, r.rotations[i], r.root_translation[i])
    s.query()
    sa = s.sample(8, seed=1)
    b = f.sample(8, seed=1)
    np.testing.assert_array_equal(a["rotations"], b["rotations"])
    assert not np.array_equal(a["rotations"], sa["rotations"])
    f.predict(walk, 120)
    np.testing.assert_array_equal(s.sample(8, seed=1)["rotations"], sa["rotations"])

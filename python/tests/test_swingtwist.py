"""The Python package against the command line on the same inputs and devices."""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import swingtwist

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.path.join(ROOT, "target", "release", "swingtwist")


def haar(n, seed=0, dtype=np.float64):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return (q / np.linalg.norm(q, axis=1, keepdims=True)).astype(dtype)


def cli_classify(joint, q, device):
    with tempfile.TemporaryDirectory() as d:
        path, out = os.path.join(d, "q.npy"), os.path.join(d, "c.npz")
        np.save(path, q)
        summary = json.loads(subprocess.run([CLI, "classify", "--joint", joint, "--input", path, "--output", out, "--device", device],
                                            check=True, capture_output=True).stdout)
        with np.load(out) as z:
            return {k: z[k] for k in z.files}, summary


@pytest.mark.parametrize("device", ["reference", "cpu"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_classify_equals_the_cli(device, dtype):
    q = haar(20_000, 1, dtype)
    joint = swingtwist.Joint.load("shoulder")
    r = joint.classify(q, device=device)
    expected, summary = cli_classify("shoulder", q, device)
    np.testing.assert_array_equal(r.status, expected["status"])
    np.testing.assert_array_equal(r.singular, expected["singular"])
    np.testing.assert_array_equal(r.swing_margin, expected["swing_margin"])
    np.testing.assert_array_equal(r.twist_margin, expected["twist_margin"])
    for key in ["total", "valid", "swing_out", "twist_out", "both_out", "invalid", "singular", "device"]:
        assert r.summary[key] == summary[key], key
    s = joint.classify(q, device=device, status_only=True)
    np.testing.assert_array_equal(s.status, expected["status"])
    assert s.swing_margin is None


def test_other_layouts_are_copied_and_bad_arrays_refused():
    joint = swingtwist.Joint.load("hip")
    q = haar(1000, 2)
    strided = np.asfortranarray(q)
    np.testing.assert_array_equal(joint.classify(strided).status, joint.classify(q).status)
    with pytest.raises(ValueError, match=r"\(N, 4\) array"):
        joint.classify(q[:, :3].copy())
    with pytest.raises(ValueError, match="int64"):
        joint.classify(np.zeros((3, 4), dtype=np.int64))


def test_clamp_keeps_dtype_and_shape_and_gives_valid_orientations():
    joint = swingtwist.Joint.load("shoulder")
    for dtype in [np.float32, np.float64]:
        q = haar(5000, 3, dtype)
        c = joint.clamp(q, device="cpu")
        assert c.dtype == dtype and c.shape == q.shape
        assert (joint.classify(c, device="reference").status == 0).all()


def test_joint_errors_are_value_errors_with_their_line():
    with pytest.raises(swingtwist.JointError, match=r"x.toml: line 4: `swing.radii_deg`"):
        swingtwist.Joint.from_toml('name = "x"\nparametrization = "axis-angle"\n[swing]\nshape = "ellipse"\n', "x.toml")
    assert issubclass(swingtwist.JointError, ValueError)
    with pytest.raises(swingtwist.JointError, match="no joint file or preset"):
        swingtwist.Joint.load("elbow")
    with pytest.raises(ValueError, match="device"):
        swingtwist.Joint.load("hip").classify(haar(4), device="tpu")


def test_shards_merge_to_the_whole_stream():
    joint = swingtwist.Joint.load("shoulder")
    whole = swingtwist.volume(joint, samples=400_000, seed=4, device="cpu")
    shards = [swingtwist.volume(joint, samples=400_000, seed=4, device="cpu", shard=(k, 4)) for k in range(1, 5)]
    merged = swingtwist.merge(shards)
    for key in ["valid", "fraction", "volume"]:
        assert merged[key] == whole[key], key
    assert [name for name, _ in swingtwist.presets()] == ["shoulder", "shoulder-polygon", "shoulder-varying-twist", "hip"]


def test_compare_and_twist_map_equal_the_cli():
    a, b = swingtwist.Joint.load("shoulder"), swingtwist.Joint.load("shoulder-polygon")
    mine = swingtwist.compare(a, b, samples=200_000, seed=2, device="cpu")
    out = subprocess.run([CLI, "compare", "shoulder", "shoulder-polygon", "--samples", "200000", "--seed", "2", "--device", "cpu"],
                         check=True, capture_output=True).stdout
    theirs = json.loads(out)
    for key in ["counts", "jaccard", "volume_both", "samples"]:
        assert mine[key] == theirs[key], key
    m = swingtwist.twist_map(a, directions=500)
    assert m["direction"].shape == (500, 3)
    np.testing.assert_allclose(np.linalg.norm(m["direction"], axis=1), 1.0, rtol=0, atol=1e-12)
    inside = m["swing_inside"]
    assert inside.any() and not inside.all()
    np.testing.assert_array_equal(m["allowed"][~inside], 0.0)
    np.testing.assert_allclose(m["allowed"][inside], np.radians(105.0), rtol=1e-12)


def test_euler_xy_angles_are_scipys_intrinsic_xyz():
    from scipy.spatial.transform import Rotation

    q = haar(5000, 8)
    swing, twist = swingtwist.decompose(q, "euler-xy")
    expected = Rotation.from_quat(q).as_euler("XYZ")
    # Away from the singular directions (beta = ±90°), where the split is undefined.
    ok = np.abs(expected[:, 1]) < np.radians(89.0)
    np.testing.assert_allclose(swing[ok], expected[ok, :2], rtol=0, atol=1e-9)
    np.testing.assert_allclose(twist[ok], expected[ok, 2], rtol=0, atol=1e-9)


def test_the_readmes_python_examples_run():
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    section = text.split("## From Python", 1)[1].split("\n## ", 1)[0]
    blocks = [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]
    assert blocks, "no Python examples in the README's From Python section"
    for block in blocks:
        exec(compile(block, "README.md (From Python)", "exec"), {})


MEMORY_PROBE = """
import json, resource, numpy as np, swingtwist
q = np.random.default_rng(11).standard_normal((10_000_000, 4), dtype=np.float32)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
r = swingtwist.Joint.load("shoulder").classify(q, device="cpu")
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
outputs = r.status.nbytes + r.singular.nbytes + r.swing_margin.nbytes + r.twist_margin.nbytes
print(json.dumps({"input": q.nbytes, "outputs": outputs, "grown": after - before, "total": r.summary["total"]}))
"""


def test_ten_million_rows_end_to_end_in_bounded_memory():
    # A fresh process, so that the peak is this run's: its growth over the input is the
    # outputs and the working set (chunks of 65,536 rows), no copy of the input.
    out = subprocess.run([sys.executable, "-c", MEMORY_PROBE], check=True, capture_output=True, text=True).stdout
    m = json.loads(out.strip().splitlines()[-1])
    print(f"10,000,000 float32 rows: input {m['input'] / 1e6:.0f} MB, outputs {m['outputs'] / 1e6:.0f} MB, "
          f"peak RSS grew {m['grown'] / 1e6:.0f} MB")
    assert m["total"] == 10_000_000
    assert 0.9 * m["outputs"] < m["grown"] < m["outputs"] + 200e6, m


def test_check_equals_the_cli_and_a_missing_adapter_is_a_runtime_error():
    for name in ["shoulder", "hip", "shoulder-varying-twist"]:
        theirs = json.loads(subprocess.run([CLI, "check", name, "--json"], check=True, capture_output=True).stdout)
        assert swingtwist.Joint.load(name).check() == theirs
    with pytest.raises(RuntimeError, match="no-such-adapter"):
        swingtwist.Joint.load("hip").classify(haar(4), device="gpu", adapter="no-such-adapter")


def test_batches_release_the_gil():
    import threading

    joint = swingtwist.Joint.load("shoulder")
    q = haar(1_000_000, 12)
    worker = threading.Thread(target=lambda: joint.classify(q, device="reference"))
    worker.start()
    # While the batch runs, this thread keeps running Python (it could not with the GIL held).
    steps = 0
    while worker.is_alive():
        steps += 1
    worker.join()
    assert steps > 10_000, f"only {steps} steps of Python ran beside the batch"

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


def cli_clamp(joint, q, device):
    with tempfile.TemporaryDirectory() as d:
        path, out = os.path.join(d, "q.npy"), os.path.join(d, "c.npy")
        np.save(path, q)
        subprocess.run([CLI, "clamp", "--joint", joint, "--input", path, "--output", out, "--device", device],
                       check=True, capture_output=True)
        return np.load(out)


# "gpu" is any adapter the machine has (lavapipe in CI, which scripts/test.sh installs): the
# tests fail, never skip, without one.
DEVICES = ["reference", "cpu", "gpu"]


@pytest.mark.parametrize("device", DEVICES + ["auto"])
@pytest.mark.parametrize("joint_name", ["paper-shoulder", "paper-hip"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_classify_and_clamp_equal_the_cli(device, joint_name, dtype):
    q = haar(20_000, 1, dtype)
    joint = swingtwist.Joint.load(joint_name)
    r = joint.classify(q, device=device)
    expected, summary = cli_classify(joint_name, q, device)
    np.testing.assert_array_equal(r.status, expected["status"])
    np.testing.assert_array_equal(r.singular, expected["singular"])
    np.testing.assert_array_equal(r.swing_margin, expected["swing_margin"])
    np.testing.assert_array_equal(r.twist_margin, expected["twist_margin"])
    # The CLI's summary less the paths it read and wrote: the same keys, the same values.
    assert set(r.summary) == set(summary) - {"input", "output"}
    for key in set(r.summary) - {"elapsed_s"}:
        assert r.summary[key] == summary[key], key
    s = joint.classify(q, device=device, status_only=True)
    np.testing.assert_array_equal(s.status, expected["status"])
    assert s.swing_margin is None
    np.testing.assert_array_equal(joint.clamp(q, device=device), cli_clamp(joint_name, q, device))


CONE = """name = "cone 40°, twist 120°"
parametrization = "axis-angle"
[swing]
shape = "ellipse"
radii_deg = [40.0, 40.0]
[twist]
min_deg = -60.0
max_deg = 60.0
"""


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("sampler", ["random", "qmc"])
def test_volumes_are_within_four_standard_errors_of_the_closed_form(device, sampler):
    # A cone of half-angle 40° holds (1 − cos 40°)/2 of the limb directions; a third of the
    # twists (120° of 360°) is allowed about each.
    exact = (1.0 - np.cos(np.radians(40.0))) / 2.0 / 3.0
    n = 1_000_000
    v = swingtwist.volume(swingtwist.Joint.from_toml(CONE), samples=n, sampler=sampler, seed=7, device=device)
    sigma = np.sqrt(exact * (1.0 - exact) / n)
    assert v["samples"] == n
    assert abs(v["fraction"] - exact) < 4.0 * sigma, (v["fraction"], exact, sigma)
    np.testing.assert_allclose(v["volume"], v["fraction"] * 8.0 * np.pi**2, rtol=1e-15)


def test_the_benchmarks_numpy_script_agrees_with_swingtwist():
    sys.path.insert(0, os.path.join(ROOT, "python", "benchmarks"))
    import numpy_peer

    q = haar(200_000, 9)
    peer = numpy_peer.classify(q, **numpy_peer.SHOULDER)
    ours = swingtwist.Joint.load("paper-shoulder").classify(q, device="reference", status_only=True).status
    np.testing.assert_array_equal(peer, ours)


def test_other_layouts_are_copied_and_bad_arrays_refused():
    joint = swingtwist.Joint.load("paper-hip")
    q = haar(1000, 2)
    strided = np.asfortranarray(q)
    np.testing.assert_array_equal(joint.classify(strided).status, joint.classify(q).status)
    with pytest.raises(ValueError, match=r"\(N, 4\) array"):
        joint.classify(q[:, :3].copy())
    with pytest.raises(ValueError, match="int64"):
        joint.classify(np.zeros((3, 4), dtype=np.int64))


def test_clamp_keeps_dtype_and_shape_and_gives_valid_orientations():
    joint = swingtwist.Joint.load("paper-shoulder")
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
        swingtwist.Joint.load("paper-hip").classify(haar(4), device="tpu")


def test_shards_merge_to_the_whole_stream():
    joint = swingtwist.Joint.load("paper-shoulder")
    whole = swingtwist.volume(joint, samples=400_000, seed=4, device="cpu")
    shards = [swingtwist.volume(joint, samples=400_000, seed=4, device="cpu", shard=(k, 4)) for k in range(1, 5)]
    merged = swingtwist.merge(shards)
    for key in ["counts", "fraction", "volume"]:
        assert merged[key] == whole[key], key
    assert [name for name, _ in swingtwist.presets()] == ["left-shoulder", "right-shoulder", "left-hip", "right-hip", "paper-shoulder", "paper-shoulder-polygon", "paper-shoulder-varying-twist", "paper-hip"]


def test_compare_and_twist_map_equal_the_cli():
    a, b = swingtwist.Joint.load("paper-shoulder"), swingtwist.Joint.load("paper-shoulder-polygon")
    mine = swingtwist.compare(a, b, samples=200_000, seed=2, device="cpu")
    out = subprocess.run([CLI, "compare", "paper-shoulder", "paper-shoulder-polygon", "--samples", "200000", "--seed", "2", "--device", "cpu"],
                         check=True, capture_output=True).stdout
    theirs = json.loads(out)
    for key in ["overlap", "jaccard", "volume_both", "samples"]:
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
import json, numpy as np, swingtwist

def status_kib(key):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return int(line.split()[1]) * 1024

q = np.random.default_rng(11).standard_normal((10_000_000, 4), dtype=np.float32)
joint = swingtwist.Joint.load("paper-shoulder")
joint.classify(q[:1000], device="cpu")  # the thread pool and lanes set up before measuring
open("/proc/self/clear_refs", "w").write("5")  # the peak RSS reset to the RSS now
before = status_kib("VmRSS")
r = joint.classify(q, device="cpu")
after = status_kib("VmHWM")
outputs = r.status.nbytes + r.singular.nbytes + r.swing_margin.nbytes + r.twist_margin.nbytes
print(json.dumps({"input": q.nbytes, "outputs": outputs, "grown": after - before, "rows": r.summary["rows"]}))
"""


def test_ten_million_rows_end_to_end_in_bounded_memory():
    # A fresh process, so that the peak is this run's: its growth over the input is the
    # outputs and the working set (the device's chunks: 262,144 rows on the CPU), no copy of the input.
    out = subprocess.run([sys.executable, "-c", MEMORY_PROBE], check=True, capture_output=True, text=True).stdout
    m = json.loads(out.strip().splitlines()[-1])
    print(f"10,000,000 float32 rows: input {m['input'] / 1e6:.0f} MB, outputs {m['outputs'] / 1e6:.0f} MB, "
          f"peak RSS grew {m['grown'] / 1e6:.0f} MB")
    assert m["rows"] == 10_000_000
    assert m["outputs"] <= m["grown"] < m["outputs"] + 100e6, m


def test_check_equals_the_cli_and_a_missing_adapter_is_a_runtime_error():
    for name in ["paper-shoulder", "paper-hip", "paper-shoulder-varying-twist"]:
        theirs = json.loads(subprocess.run([CLI, "check", name, "--json"], check=True, capture_output=True).stdout)
        assert swingtwist.Joint.load(name).check() == theirs
    with pytest.raises(RuntimeError, match="no-such-adapter"):
        swingtwist.Joint.load("paper-hip").classify(haar(4), device="gpu", adapter="no-such-adapter")


def test_batches_release_the_gil():
    import threading

    joint = swingtwist.Joint.load("paper-shoulder")
    q = haar(1_000_000, 12)
    worker = threading.Thread(target=lambda: joint.classify(q, device="reference"))
    worker.start()
    # While the batch runs, this thread keeps running Python (it could not with the GIL held).
    steps = 0
    while worker.is_alive():
        steps += 1
    worker.join()
    assert steps > 10_000, f"only {steps} steps of Python ran beside the batch"


def test_the_stubs_name_what_the_extension_has():
    # _native.pyi and the extension are two copies of one interface: the same names, and the
    # same parameters in the same order.
    import ast
    import inspect

    from swingtwist import _native

    stub = ast.parse(open(os.path.join(ROOT, "python", "swingtwist", "_native.pyi"), encoding="utf-8").read())

    def params(f):
        return [a.arg for a in f.args.args if a.arg != "self"]

    stubbed = {}
    for node in stub.body:
        if isinstance(node, ast.FunctionDef):
            stubbed[node.name] = params(node)
        elif isinstance(node, ast.ClassDef):
            stubbed[node.name] = None
            for member in node.body:
                if isinstance(member, ast.FunctionDef):
                    stubbed[f"{node.name}.{member.name}"] = params(member)
    native = {}
    for name, value in vars(_native).items():
        if name.startswith("_"):
            continue
        if isinstance(value, type):
            native[name] = None
            for member in vars(value):
                if not member.startswith("_"):
                    attr = getattr(value, member)
                    # Properties have no signature (and their stubs no parameters).
                    has_signature = getattr(attr, "__text_signature__", None) is not None
                    native[f"{name}.{member}"] = ([p for p in inspect.signature(attr).parameters if p != "self"]
                                                  if has_signature else [])
        else:
            native[name] = list(inspect.signature(value).parameters)
    assert set(stubbed) == set(native)
    for name, expected in native.items():
        assert stubbed[name] == expected, name


def test_threads_share_one_gpu_and_get_their_own_results():
    import threading

    joint = swingtwist.Joint.load("paper-hip")
    inputs = [haar(50_000, 20 + k) for k in range(3)]
    expected = [joint.classify(q, device="gpu").status for q in inputs]
    results = [None] * len(inputs)

    def run(k):
        results[k] = joint.classify(inputs[k], device="gpu").status

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(inputs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(len(inputs)):
        np.testing.assert_array_equal(results[k], expected[k])


@pytest.mark.parametrize("device", DEVICES)
def test_empty_and_invalid_rows(device):
    joint = swingtwist.Joint.load("paper-shoulder")
    for dtype in [np.float32, np.float64]:
        empty = np.zeros((0, 4), dtype=dtype)
        r = joint.classify(empty, device=device)
        assert r.status.shape == (0,) and r.summary["rows"] == 0
        c = joint.clamp(empty, device=device)
        assert c.shape == (0, 4) and c.dtype == dtype
        bad = np.array([[0, 0, 0, 0], [np.nan, 0, 0, 1], [np.inf, 0, 0, 1], [0, 0, 0, 1]], dtype=dtype)
        r = joint.classify(bad, device=device)
        np.testing.assert_array_equal(r.status, [4, 4, 4, 0])
        assert r.summary["counts"]["invalid"] == 3
        assert np.isnan(joint.clamp(bad, device=device)[:3]).all()


def test_grid_volumes_equal_the_cli():
    joint = swingtwist.Joint.load("paper-shoulder")
    mine = swingtwist.volume(joint, samples=100_000, sampler="grid", device="cpu")
    out = subprocess.run([CLI, "volume", "--joint", "paper-shoulder", "--samples", "100000", "--sampler", "grid", "--device", "cpu"],
                         check=True, capture_output=True).stdout
    theirs = json.loads(out)
    assert mine["stream_samples"] == mine["samples"] != 100_000
    for key in ["stream_samples", "samples", "counts", "fraction", "grid", "accuracy"]:
        assert mine[key] == theirs[key], key


def test_volume_merge_and_compare_give_the_clis_keys():
    # One definition of each summary (swingtwist::summary) for both: the same keys, every one.
    joint = swingtwist.Joint.load("paper-shoulder")
    run = lambda *args: json.loads(subprocess.run([CLI, *args], check=True, capture_output=True).stdout)
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for k in (1, 2):
            mine = swingtwist.volume(joint, samples=20_000, seed=3, device="cpu", shard=(k, 2))
            theirs = run("volume", "--joint", "paper-shoulder", "--samples", "20000", "--seed", "3", "--device", "cpu", "--shard", f"{k}/2")
            assert sorted(mine) == sorted(theirs)
            assert mine["shard"] == theirs["shard"] == f"{k}/2"
            files.append(os.path.join(tmp, f"{k}.json"))
            with open(files[-1], "w") as f:
                json.dump(theirs, f)
            if k == 1:
                first = mine
        merged_mine = swingtwist.merge([first, mine])
        merged_theirs = run("merge", *files)
        assert sorted(merged_mine) == sorted(merged_theirs)
        assert merged_mine["complete"] is True and merged_theirs["complete"] is True
        assert swingtwist.merge([first])["complete"] is False
    b = swingtwist.Joint.load("paper-shoulder-polygon")
    mine = swingtwist.compare(joint, b, samples=20_000, seed=2, device="cpu")
    theirs = run("compare", "paper-shoulder", "paper-shoulder-polygon", "--samples", "20000", "--seed", "2", "--device", "cpu")
    assert sorted(mine) == sorted(theirs)
    with pytest.raises(ValueError, match="shard `3/2`"):
        swingtwist.volume(joint, samples=100, device="cpu", shard=(3, 2))
    with pytest.raises(ValueError, match="device `tpu`: use one of auto, gpu, cpu, reference"):
        swingtwist.volume(joint, samples=100, device="tpu")


def _keys(value, prefix=""):
    """Every key of a JSON object, nested ones as `outer.inner` (lists' objects by their first)."""
    keys = set()
    if isinstance(value, dict):
        for k, v in value.items():
            keys.add(prefix + k)
            keys |= _keys(v, prefix + k + ".")
    elif isinstance(value, list) and value and isinstance(value[0], dict):
        keys |= _keys(value[0], prefix)
    return keys


def test_every_summary_has_the_clis_keys():
    """Each function that has a command gives that command's JSON keys, nested ones included,
    less the paths the command reads and writes."""
    def cli(*args):
        return json.loads(subprocess.run([CLI, *args], check=True, capture_output=True).stdout)

    paths = {"input", "output"}
    joint = swingtwist.Joint.load("left-shoulder")
    q = haar(5_000, 4)
    _, theirs = cli_classify("left-shoulder", q, "cpu")
    mine = joint.classify(q, device="cpu").summary
    assert _keys(mine) == _keys(theirs) - paths
    assert set(mine["counts"]) == {"valid", "swing_out", "twist_out", "both_out", "invalid"}
    assert _keys(joint.check()) == _keys(cli("check", "left-shoulder", "--json"))
    volume_args = ["--joint", "left-shoulder", "--samples", "20000", "--seed", "5", "--device", "cpu"]
    shards = [cli("volume", *volume_args, "--shard", f"{k}/2") for k in (1, 2)]
    mine = [swingtwist.volume(joint, samples=20_000, seed=5, device="cpu", shard=(k, 2)) for k in (1, 2)]
    assert [_keys(m) for m in mine] == [_keys(t) for t in shards]
    with tempfile.TemporaryDirectory() as d:
        files = []
        for k, shard in enumerate(shards):
            files.append(os.path.join(d, f"{k}.json"))
            with open(files[-1], "w") as f:
                json.dump(shard, f)
        assert _keys(swingtwist.merge(mine)) == _keys(cli("merge", *files))
    other = swingtwist.Joint.load("right-shoulder")
    mine = swingtwist.compare(joint, other, samples=20_000, device="cpu")
    theirs = cli("compare", "left-shoulder", "right-shoulder", "--samples", "20000", "--device", "cpu")
    assert _keys(mine) == _keys(theirs)

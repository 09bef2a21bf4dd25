"""Classify and clamp of one array of orientations from Python, against the library call
that each wraps (timed in Rust on the same memory), the command line on the same rows (an
.npy), and a NumPy script of the kind users write today (numpy_peer.py), in one run.

    target/python-venv/bin/python python/benchmarks/bench_python.py [--rows 10000000] [--device cpu]

Each figure is the best of ``--repeats`` runs after one untimed run; Python and the library
call alternate. Prints a table, then one JSON object.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

import swingtwist
from swingtwist import _native

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import numpy_peer  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))


def seconds(run):
    """The wall-clock time of ``run()`` (seconds), and its result."""
    started = time.perf_counter()
    result = run()
    return time.perf_counter() - started, result


def best(repeats, run):
    """The least of ``repeats`` wall-clock times of ``run()`` after one untimed run, and its
    result."""
    result = run()
    return min(seconds(run)[0] for _ in range(repeats)), result


def cli_seconds(cli, repeats, args):
    """The best wall-clock time of the command (process start, reading and writing included)
    and the best of its own ``elapsed_s``."""
    walls, inner = [], []
    for _ in range(repeats):
        started = time.perf_counter()
        out = subprocess.run([cli, *args], check=True, capture_output=True).stdout
        walls.append(time.perf_counter() - started)
        inner.append(json.loads(out)["elapsed_s"])
    return min(walls), min(inner)


def main():
    if not hasattr(_native, "library_seconds"):
        sys.exit("bench_python.py times the library call with _native.library_seconds, which only a build "
                 "with the test-hooks feature has: MATURIN_PEP517_ARGS=\"--features test-hooks\" pip install ./python")
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=10_000_000)
    parser.add_argument("--device", default="cpu", choices=["auto", "gpu", "cpu", "reference"])
    parser.add_argument("--adapter", default=None)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cli", default=os.path.join(ROOT, "target", "release", "swingtwist"))
    args = parser.parse_args()

    joint = swingtwist.Joint.load("paper-shoulder")
    q64 = np.random.default_rng(0).standard_normal((args.rows, 4))
    q64 /= np.linalg.norm(q64, axis=1, keepdims=True)
    q32 = q64.astype(np.float32)
    device = {"device": args.device, "adapter": args.adapter}
    cli_device = ["--device", args.device] + (["--adapter", args.adapter] if args.adapter else [])

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, q in [("float64", q64), ("float32", q32)]:
            path = os.path.join(tmp, f"q-{name}.npy")
            np.save(path, q)
            ops = [
                ("classify", lambda q=q: joint.classify(q, **device), "classify", ["classify", "--output", os.path.join(tmp, "c.npz")]),
                ("classify --status-only", lambda q=q: joint.classify(q, status_only=True, **device), "status",
                 ["classify", "--status-only", "--output", os.path.join(tmp, "s.npz")]),
                ("clamp", lambda q=q: joint.clamp(q, **device), "clamp", ["clamp", "--output", os.path.join(tmp, "c.npy")]),
            ]
            for label, python_call, library_op, cli_args in ops:
                # Python and the library call in turn, so that both see the same machine.
                library = (lambda q=q, op=library_op: _native.library_seconds(joint._native, q, op, args.device, args.adapter))
                python_call(), q.dtype == np.float64 and library()
                python_s, library_s = float("inf"), None
                for _ in range(args.repeats):
                    python_s = min(python_s, seconds(python_call)[0])
                    if q.dtype == np.float64:
                        library_s = min(library_s or float("inf"), library())
                wall_s, elapsed_s = cli_seconds(args.cli, args.repeats,
                                                [*cli_args, "--joint", "paper-shoulder", "--input", path, *cli_device])
                rows.append({"op": label, "dtype": name, "python_s": python_s, "library_s": library_s,
                             "cli_wall_s": wall_s, "cli_elapsed_s": elapsed_s})
        peer_s, peer_status = best(args.repeats, lambda: numpy_peer.classify(q64, **numpy_peer.SHOULDER))
    ours = joint.classify(q64, status_only=True, **device).status
    agree = int((peer_status == ours).sum())

    n = args.rows
    print(f"{n:,} rows, paper-shoulder preset, device {args.device}; best of {args.repeats}; M rows/s (seconds)")
    print(f"{'operation':24} {'dtype':8} {'Python':>16} {'library':>16} {'Python/library':>15} {'CLI (wall)':>16} {'CLI (elapsed_s)':>16}")
    fmt = lambda s: "-" if s is None else f"{n / s / 1e6:6.1f} ({s:6.3f})"
    for r in rows:
        ratio = "-" if r["library_s"] is None else f"{r['python_s'] / r['library_s']:.3f}"
        print(f"{r['op']:24} {r['dtype']:8} {fmt(r['python_s']):>16} {fmt(r['library_s']):>16} {ratio:>15} "
              f"{fmt(r['cli_wall_s']):>16} {fmt(r['cli_elapsed_s']):>16}")
    print(f"NumPy script (status only, float64): {fmt(peer_s)}; its statuses equal swingtwist's on {agree:,} of {n:,} rows")
    print(json.dumps({
        "rows": n, "device": args.device, "adapter": args.adapter, "repeats": args.repeats,
        "machine": {"cpu": platform.processor() or platform.machine(), "threads": os.cpu_count(),
                    "python": platform.python_version(), "numpy": np.__version__},
        "results": rows, "numpy_peer_s": peer_s, "numpy_peer_agrees": agree,
    }))


if __name__ == "__main__":
    main()

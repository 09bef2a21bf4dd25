"""Sharded volume runs on existing engines: Dask (a LocalCluster of two workers) and a Slurm
job array's body (each task run here without Slurm), merged and equal to one whole run."""

import glob
import json
import os
import subprocess
import sys
import tempfile

import swingtwist

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CLI = os.path.join(ROOT, "target", "release", "swingtwist")
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "examples"))


def test_dask_shards_merge_to_one_run():
    import dask_volume
    from dask import distributed

    whole = swingtwist.volume(swingtwist.Joint.load("paper-hip"), samples=600_000, seed=3, device="cpu")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            merged = dask_volume.distributed_volume(client, "paper-hip", samples=600_000, seed=3, shards=6)
    for key in ["counts", "samples", "fraction", "ci95", "volume"]:
        assert merged[key] == whole[key], key


def test_slurm_array_tasks_merge_to_one_run():
    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, SWINGTWIST=CLI, JOINT="paper-shoulder", SAMPLES="500000", SEED="5", OUT=out, SLURM_ARRAY_TASK_COUNT="4")
        for k in range(1, 5):
            subprocess.run(["bash", os.path.join(os.path.dirname(HERE), "examples", "slurm_volume.sh")],
                           env=dict(env, SLURM_ARRAY_TASK_ID=str(k)), check=True, capture_output=True)
        shards = sorted(glob.glob(os.path.join(out, "shard-*.json")))
        assert len(shards) == 4
        merged = json.loads(subprocess.run([CLI, "merge", *shards], check=True, capture_output=True).stdout)
    whole = json.loads(subprocess.run([CLI, "volume", "--joint", "paper-shoulder", "--samples", "500000", "--seed", "5"],
                                      check=True, capture_output=True).stdout)
    for key in ["counts", "samples", "fraction", "volume"]:
        assert merged[key] == whole[key], key

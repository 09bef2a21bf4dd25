"""Swing-twist range-of-motion limits for ball-and-socket joints, on NumPy arrays.

Quaternions are ``[x, y, z, w]`` rows of an ``(N, 4)`` float32 or float64 array. A
C-contiguous array is read in place (float32 rows are widened a chunk at a time); any other
layout is copied once into C order. Batches release the GIL. Each device is set up on its
first use and kept for the process (one per device and adapter name); ``SWINGTWIST_CPU_PATH``
is read once a process, as in the CLI.
"""

import json
import os
import tempfile
from dataclasses import dataclass
from typing import Optional

import numpy as np


def _private_runtime_dir():
    """Without XDG_RUNTIME_DIR the Vulkan drivers print an error line on every device search,
    which reads like a failure: point it at a private directory of ours, as the CLI does."""
    current = os.environ.get("XDG_RUNTIME_DIR")
    if current and os.path.isdir(current):
        return
    path = os.path.join(tempfile.gettempdir(), f"swingtwist-runtime-{os.getuid()}")
    try:
        os.makedirs(path, mode=0o700, exist_ok=True)
        info = os.lstat(path)
        if info.st_uid == os.getuid() and info.st_mode & 0o077 == 0 and os.path.isdir(path):
            os.environ["XDG_RUNTIME_DIR"] = path
    except OSError:
        pass


if hasattr(os, "getuid"):
    _private_runtime_dir()

from . import _native  # noqa: E402
from ._native import JointError  # noqa: E402

__all__ = ["Joint", "Classification", "JointError", "volume", "merge", "compare", "twist_map", "decompose", "presets"]


@dataclass
class Classification:
    """What ``Joint.classify`` returns: arrays of shape (N,) and the CLI's summary."""

    status: np.ndarray
    swing_margin: Optional[np.ndarray]
    twist_margin: Optional[np.ndarray]
    singular: np.ndarray
    summary: dict


class Joint:
    """A joint's limits: a preset or a joint file (TOML, as the CLI reads them)."""

    def __init__(self, native):
        self._native = native

    @staticmethod
    def load(name: str) -> "Joint":
        """A preset by name (``swingtwist.presets()``), or a joint file at that path."""
        return Joint(_native.Joint.load(name))

    @staticmethod
    def from_toml(text: str, source_name: str = "<string>") -> "Joint":
        """A joint from a joint file's text; ``source_name`` labels errors."""
        return Joint(_native.Joint.from_toml(text, source_name))

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def parametrization(self) -> str:
        return self._native.parametrization

    def classify(self, q, device: str = "auto", adapter: Optional[str] = None, status_only: bool = False) -> Classification:
        """Statuses (0 valid, 1 swing-out, 2 twist-out, 3 both-out, 4 invalid input), margins
        (radians, positive inside) and singular flags of each orientation of ``q``."""
        status, swing, twist, singular, summary = self._native.classify(q, device, adapter, status_only)
        return Classification(status, swing, twist, singular, json.loads(summary))

    def clamp(self, q, device: str = "auto", adapter: Optional[str] = None) -> np.ndarray:
        """The nearest valid orientations, in ``q``'s dtype and shape (float32 results valid
        as the float32 values returned)."""
        return self._native.clamp(q, device, adapter)

    def check(self) -> dict:
        """The limits summarized, as ``swingtwist check --json``: shape, radii or vertex
        count, swing area, twist range, warnings."""
        return json.loads(self._native.check())

    def __repr__(self) -> str:
        return f"Joint({self.name!r}, {self.parametrization})"


def volume(joint: Joint, samples: int = 10_000_000, sampler: str = "random", seed: int = 0,
           device: str = "auto", adapter: Optional[str] = None, shard=(1, 1)) -> dict:
    """The fraction and volume of SO(3) the joint allows, as ``swingtwist volume`` reports it;
    ``shard=(K, N)`` runs shard K of N of the stream (``--shard K/N``), for ``merge``."""
    k, n = shard
    return json.loads(_native.volume(joint._native, int(samples), sampler, int(seed), device, adapter, int(k), int(n)))


def merge(shards) -> dict:
    """Volume results of shards of one stream merged exactly, as ``swingtwist merge``."""
    return json.loads(_native.merge([json.dumps(s) for s in shards]))


def presets():
    """The built-in joints: a list of (name, title)."""
    return _native.presets()


def compare(a: Joint, b: Joint, samples: int = 10_000_000, sampler: str = "random", seed: int = 0,
            device: str = "auto", adapter: Optional[str] = None) -> dict:
    """Volumes of A∩B, A∖B, B∖A and their Jaccard index from one sample stream, as
    ``swingtwist compare`` reports them."""
    return json.loads(_native.compare(a._native, b._native, int(samples), sampler, int(seed), device, adapter))


def twist_map(joint: Joint, directions: int = 2000) -> dict:
    """Over ``directions`` equal-area limb directions: ``direction`` (M, 3), ``swing_inside``,
    ``twist_min`` and ``twist_max`` (radians; NaN where the twist is unlimited) and
    ``allowed`` (radians of allowed twist; 0 outside the swing region)."""
    d, inside, lo, hi, allowed = _native.twist_map(joint._native, int(directions))
    return {"direction": d, "swing_inside": inside, "twist_min": lo, "twist_max": hi, "allowed": allowed}


def decompose(q, parametrization: str = "axis-angle"):
    """The swing parameters (N, 2) and twists (N,) of ``q`` in radians (q = q_swing ⊗ q_twist):
    axis-angle (sx, sy), or euler-xy (alpha, beta) with alpha, beta and the twist scipy's
    intrinsic ``Rotation.as_euler("XYZ")`` angles."""
    return _native.decompose(q, parametrization)

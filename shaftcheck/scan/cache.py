"""Content-addressed cache of unit results, so an unchanged rerun is near-instant and an interrupted
scan resumes with only the missing units.

Key = SHA-256 of (model digest, plan digest, solver version, unit index). The model digest covers the
normalised spec (through the model built from it) and the rule set; the plan digest covers every rule
number used (Q_max, case parameters), the speeds, phases, inclinations and solver settings. An entry is
an ``.npz`` written atomically whose payload carries its own SHA-256: a truncated or corrupted entry is
detected on load and recomputed.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

from shaftcheck.atomic import write_bytes
from shaftcheck.scan.unit import UnitResult


def unit_key(model_digest: str, plan_digest: str, solver_version: str, unit: tuple[int, int, int]) -> str:
    text = json.dumps([model_digest, plan_digest, solver_version, list(unit)], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _payload_bytes(result: UnitResult) -> bytes:
    arrays = result.to_arrays()
    meta = json.dumps(arrays.pop("meta"), sort_keys=True)
    buf = io.BytesIO()
    np.savez(buf, meta=np.frombuffer(meta.encode(), dtype=np.uint8), **arrays)
    return buf.getvalue()


class UnitCache:
    """A directory of unit results; ``None`` directory = no caching."""

    def __init__(self, directory: str | os.PathLike[str] | None):
        self.directory = Path(directory) if directory is not None else None
        self.hits = 0
        self.misses = 0
        self.corrupt = 0
        if self.directory is not None:
            self.directory.mkdir(parents=True, exist_ok=True)

    def _path(self, key: str) -> Path:
        assert self.directory is not None
        return self.directory / key[:2] / f"{key}.npz"

    def get(self, key: str) -> UnitResult | None:
        if self.directory is None:
            return None
        path = self._path(key)
        try:
            blob = path.read_bytes()
        except FileNotFoundError:
            self.misses += 1
            return None
        try:
            digest, payload = blob[:64].decode("ascii"), blob[64:]
            if hashlib.sha256(payload).hexdigest() != digest:
                raise ValueError("checksum mismatch")
            with np.load(io.BytesIO(payload), allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files if k != "meta"}
                arrays["meta"] = json.loads(bytes(data["meta"]).decode())
            result = UnitResult.from_arrays(arrays)
        except Exception:
            self.corrupt += 1
            path.unlink(missing_ok=True)
            return None
        self.hits += 1
        return result

    def put(self, key: str, result: UnitResult) -> None:
        if self.directory is None or not result.ok:
            return  # failures are not cached: a rerun reports them again
        payload = _payload_bytes(result)
        digest = hashlib.sha256(payload).hexdigest().encode("ascii")
        path = self._path(key)
        write_bytes(path, digest + payload)

"""Read the outputs of `sph run` into numpy arrays.

`run.mcap` holds `foxglove.PointCloud` snapshots on `/particles` and the global
series on `/diagnostics`, both JSON-encoded; `series.csv` one row per output
time; `summary.json` the run's figures. See the project's README, "Running".
"""

from __future__ import annotations

import base64
import csv
import json
import os
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Optional

import numpy as np

__all__ = [
    "Snapshot",
    "Run",
    "read_series",
    "read_line",
    "Line",
    "read_snapshots",
    "read_diagnostics",
    "read_summary",
    "read_run",
]

# foxglove.PackedElementField numeric types.
_TYPES = {1: np.uint8, 2: np.int8, 3: np.uint16, 4: np.int16, 5: np.uint32, 6: np.int32, 7: np.float32, 8: np.float64}


@dataclass
class Snapshot:
    """One particle snapshot: the simulated time and a column per field."""

    t: float
    columns: Dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    @property
    def names(self) -> List[str]:
        return list(self.columns)


def read_series(path: str) -> Dict[str, np.ndarray]:
    """`series.csv` as float arrays by column name."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file, expected a header row")
    header, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body], dtype=float).reshape(len(body), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}


@dataclass
class Line:
    """A line probe (`probes/NAME.csv`): the output times, the points and, for
    each field, an array of shape (times, points)."""

    time: np.ndarray
    fields: Dict[str, np.ndarray]
    points: Optional[np.ndarray] = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]


def read_line(path: str, points: Optional[list] = None) -> Line:
    """A line probe's file `probes/NAME.csv` (columns `time,<field>_<k>`);
    `points`, the positions `summary.json` lists for it, are kept as given."""
    columns = read_series(path)
    time = columns.pop("time")
    grouped: Dict[str, Dict[int, np.ndarray]] = {}
    for name, values in columns.items():
        field_name, _, k = name.rpartition("_")
        grouped.setdefault(field_name, {})[int(k)] = values
    fields = {
        f: np.stack([by_k[k] for k in sorted(by_k)], axis=1).reshape(len(time), len(by_k))
        for f, by_k in grouped.items()
    }
    return Line(time, fields, None if points is None else np.asarray(points, dtype=float))


def _messages(path: str):
    """(topic, log_time, data) of every message, in file order; a file with no
    summary section (a killed run) is streamed up to its last complete chunk."""
    from mcap.reader import NonSeekingReader, make_reader

    with open(path, "rb") as f:
        head = f.read(8)
        if not head.startswith(b"\x89MCAP"):
            raise ValueError(f"{path}: not an MCAP file (no MCAP magic bytes at its start)")
        f.seek(0)
        try:
            reader = make_reader(f)
            origin = _origin(reader)
            msgs = [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages(log_time_order=False)]
            return origin, msgs
        except Exception:
            pass
        f.seek(0)
        msgs = []
        try:
            for _, c, m in NonSeekingReader(f).iter_messages(log_time_order=False):
                msgs.append((c.topic, m.log_time, m.data))
        except Exception:
            pass  # the cut tail
        f.seek(0)
        return _streamed_origin(f), msgs


def _streamed_origin(f) -> int:
    """The time origin of a file read as a stream (no summary section)."""
    from mcap.records import Metadata
    from mcap.stream_reader import StreamReader

    try:
        for rec in StreamReader(f, skip_magic=False).records:
            if isinstance(rec, Metadata) and rec.name == "sph.time":
                return int(rec.metadata.get("origin_ns", "0"))
    except Exception:
        pass
    return 0


def _origin(reader) -> int:
    """Log time of simulated time 0 (metadata record `sph.time`), ns."""
    try:
        for m in reader.iter_metadata():
            if m.name == "sph.time":
                return int(m.metadata.get("origin_ns", "0"))
    except Exception:
        pass
    return 0


def _decode(msg: dict, t: float) -> Snapshot:
    raw = base64.b64decode(msg["data"])
    stride = int(msg["point_stride"])
    if stride <= 0 or len(raw) % stride:
        raise ValueError(f"point data of {len(raw)} bytes is not a multiple of the stride {stride}")
    n = len(raw) // stride
    fields = msg["fields"]
    dtype = np.dtype(
        {
            "names": [f["name"] for f in fields],
            "formats": [np.dtype(_TYPES[f["type"]]).newbyteorder("<") for f in fields],
            "offsets": [f["offset"] for f in fields],
            "itemsize": stride,
        }
    )
    points = np.frombuffer(raw, dtype=dtype, count=n)
    return Snapshot(t, {name: np.ascontiguousarray(points[name]) for name in dtype.names})


def read_snapshots(path: str) -> Iterator[Snapshot]:
    """The `/particles` snapshots of `run.mcap`, in time order."""
    origin, msgs = _messages(path)
    out = []
    for topic, log_time, data in msgs:
        if topic != "/particles":
            continue
        out.append((log_time, json.loads(data)))
    out.sort(key=lambda m: m[0])
    for log_time, msg in out:
        yield _decode(msg, (log_time - origin) / 1e9)


def read_diagnostics(path: str) -> Dict[str, np.ndarray]:
    """The `/diagnostics` messages of `run.mcap` as arrays by key, in time order."""
    _, msgs = _messages(path)
    rows = sorted((m for m in msgs if m[0] == "/diagnostics"), key=lambda m: m[1])
    decoded = [json.loads(d) for _, _, d in rows]
    keys: List[str] = []
    for r in decoded:
        keys.extend(k for k in r if k not in keys)
    return {k: np.array([r.get(k, np.nan) for r in decoded], dtype=float) for k in keys}


def read_summary(path: str) -> dict:
    """`summary.json`."""
    with open(path) as f:
        return json.load(f)


@dataclass
class Run:
    """The outputs of one `sph run` folder."""

    folder: str
    series: Dict[str, np.ndarray]
    summary: Optional[dict]
    lines: Dict[str, Line] = field(default_factory=dict)

    def snapshots(self) -> Iterator[Snapshot]:
        """The snapshots of `run.mcap` (read when asked: they can be large)."""
        return read_snapshots(os.path.join(self.folder, "run.mcap"))

    def last_snapshot(self) -> Optional[Snapshot]:
        last = None
        for s in self.snapshots():
            last = s
        return last


def read_run(folder: str) -> Run:
    """`series.csv`, `summary.json` and the line probes (`Run.lines`, by name)
    of a run folder (snapshots on demand)."""
    summary_path = os.path.join(folder, "summary.json")
    summary = read_summary(summary_path) if os.path.exists(summary_path) else None
    lines = {}
    for p in (summary or {}).get("probes", []):
        if p.get("kind") == "line":
            lines[p["name"]] = read_line(os.path.join(folder, p["file"]), p.get("points"))
    return Run(folder, read_series(os.path.join(folder, "series.csv")), summary, lines)

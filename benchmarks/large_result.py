"""Peak memory, time and stored bytes of the 12 x 73 x 140 container grid (issue 13 item 5).

Runs the case in this process as the worker does (``worker.pipeline.run_case_arrays``), splits
it as the store does and encodes every array (``api.results.arrays``), then writes the JSON
view (``api.results.stream``) to nowhere. Prints figures, never pass/fail:

    .venv/bin/python benchmarks/large_result.py
"""
from __future__ import annotations

import json
import resource
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from api.results.arrays import encode, split  # noqa: E402
from api.results.stream import iter_json  # noqa: E402
from worker.pipeline import run_case_arrays  # noqa: E402


def peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main() -> None:
    case = json.loads((Path(__file__).resolve().parents[1] / "examples" / "container-case.json").read_text())
    case["conditions"] = {"speeds": [float(v) for v in np.linspace(0, 11, 12)],
                          "headings_deg": [float(v) for v in np.linspace(0, 180, 73)],
                          "omegas": [float(v) for v in np.linspace(0.2, 2.0, 140)]}
    t0 = time.perf_counter()
    document = run_case_arrays(case)
    run_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    skeleton, arrays = split(document)
    blobs = {a.name: encode(a.data) for a in arrays}
    encode_s = time.perf_counter() - t0
    raw = sum(a.data.nbytes for a in arrays)
    stored = sum(len(b) for b in blobs.values()) + len(json.dumps(skeleton))
    t0 = time.perf_counter()
    size = sum(len(chunk) for chunk in iter_json(skeleton, {a.name: a.data for a in arrays}.__getitem__))
    json_s = time.perf_counter() - t0
    print(f"grid 12 x 73 x 140 = 122640 cases, {len(arrays)} arrays")
    print(f"run {run_s:.1f} s, peak RSS {peak_mib():.0f} MiB")
    print(f"arrays {raw / 2**20:.1f} MiB raw, stored {stored / 2**20:.1f} MiB (npy+zlib + skeleton), "
          f"encode {encode_s:.2f} s")
    print(f"JSON view {size / 2**20:.1f} MiB streamed in {json_s:.2f} s")


if __name__ == "__main__":
    main()

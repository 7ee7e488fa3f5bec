"""Peak memory, time and stored bytes of the 12 x 73 x 140 container grid (issue 13 item 5).

Runs the case in this process as the worker does (``worker.pipeline.run_case_arrays``), splits
it as the store does and encodes every array (``api.results.arrays``), then writes the JSON
view (``api.results.stream``) to nowhere. Prints figures, never pass/fail:

    .venv/bin/python benchmarks/large_result.py                      # as the worker runs it
    .venv/bin/python benchmarks/large_result.py --block-cases 10000000  # one strip-theory call
    .venv/bin/python benchmarks/large_result.py --stages             # + tracemalloc peak per stage

Wall time on a shared machine is inflated by the other load; the CPU time of this process
(all its threads) is printed beside it, with the load average. ``--stages`` traces every
allocation (slower) and prints, per solver stage, the calls, the peak of traced memory above
what was allocated when the stage began, the absolute traced peak during it, and its time.
"""
from __future__ import annotations

import argparse
import functools
import json
import os
import resource
import sys
import time
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from api.results.arrays import encode, split  # noqa: E402
from api.results.stream import iter_json  # noqa: E402
from worker import case_blocks  # noqa: E402
from worker.pipeline import run_case_arrays  # noqa: E402

#: (module, function) of the stages traced by --stages, in pipeline order.
STAGES = {
    "solver.strip": ("compute_sections", "sectional_complex", "radiation_matrix", "incident_terms",
                     "froude_krylov_sectional", "diffraction_weights", "surge_froude_krylov_moments",
                     "potential_sums", "assemble_exciting", "system_matrix", "solve_with_roll_damping",
                     "solve_strip"),
    "solver.resistance": ("gerritsma_beukelman", "salvesen", "boese", "snnm", "added_resistance"),
    "worker.case_blocks": ("merge_strips", "merge_resistances"),
    "worker.pipeline": ("raos_document",),
    "solver.seastates": ("sea_state_results",),
}


def rss_mib() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


class StageTracer:
    """Wraps the :data:`STAGES` functions: per stage the calls, the traced peak above its entry
    (nested stages fold into their caller's peak), the absolute traced peak and the time."""

    def __init__(self) -> None:
        self.rows: dict[str, list[float]] = {}
        self.stack: list[list[int]] = []

    def install(self) -> None:
        import importlib

        for module_name, names in STAGES.items():
            module = importlib.import_module(module_name)
            for name in names:
                setattr(module, name, self.wrap(getattr(module, name), name))

    def wrap(self, fn: Any, label: str) -> Any:
        @functools.wraps(fn)
        def traced(*args: Any, **kwargs: Any) -> Any:
            current, peak = tracemalloc.get_traced_memory()
            if self.stack:
                self.stack[-1][0] = max(self.stack[-1][0], peak)
            tracemalloc.reset_peak()
            frame = [current]
            self.stack.append(frame)
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - t0
                self.stack.pop()
                top = max(tracemalloc.get_traced_memory()[1], frame[0])
                if self.stack:
                    self.stack[-1][0] = max(self.stack[-1][0], top)
                row = self.rows.setdefault(label, [0, 0.0, 0.0, 0.0])
                row[0] += 1
                row[1] = max(row[1], (top - current) / 2**20)
                row[2] = max(row[2], top / 2**20)
                row[3] += elapsed
        return traced

    def report(self) -> None:
        print(f"{'stage':28s} {'calls':>5s} {'above entry MiB':>15s} {'traced peak MiB':>15s} {'time s':>7s}")
        for name, (calls, above, top, seconds) in self.rows.items():
            print(f"{name:28s} {calls:5d} {above:15.1f} {top:15.0f} {seconds:7.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--block-cases", type=int, default=case_blocks.BLOCK_CASES,
                        help="cases per strip-theory call (default the worker's)")
    parser.add_argument("--stages", action="store_true", help="tracemalloc peak and time per solver stage")
    args = parser.parse_args()
    case_blocks.BLOCK_CASES = args.block_cases
    case = json.loads((Path(__file__).resolve().parents[1] / "examples" / "container-case.json").read_text())
    case["conditions"] = {"speeds": [float(v) for v in np.linspace(0, 11, 12)],
                          "headings_deg": [float(v) for v in np.linspace(0, 180, 73)],
                          "omegas": [float(v) for v in np.linspace(0.2, 2.0, 140)]}
    tracer = StageTracer()
    if args.stages:
        tracer.install()
        tracemalloc.start()
    import solver.resistance, solver.seastates, solver.strip  # noqa: F401  (the worker's modules, loaded)

    idle = rss_mib()
    load = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    document = run_case_arrays(case)
    run_s, run_cpu = time.perf_counter() - t0, time.process_time() - c0
    peak = peak_mib()
    t0 = time.perf_counter()
    skeleton, arrays = split(document)
    blobs = {a.name: encode(a.data) for a in arrays}
    encode_s = time.perf_counter() - t0
    raw = sum(a.data.nbytes for a in arrays)
    stored = sum(len(b) for b in blobs.values()) + len(json.dumps(skeleton))
    t0 = time.perf_counter()
    size = sum(len(chunk) for chunk in iter_json(skeleton, {a.name: a.data for a in arrays}.__getitem__))
    json_s = time.perf_counter() - t0
    print(f"grid 12 x 73 x 140 = 122640 cases, {len(arrays)} arrays, {args.block_cases} cases per strip call, "
          f"load average {load:.1f} on {os.cpu_count()} cores")
    print(f"run {run_s:.1f} s wall, {run_cpu:.1f} s CPU; peak RSS {peak:.0f} MiB, idle {idle:.0f} MiB, "
          f"peak - idle {peak - idle:.0f} MiB = {(peak - idle) * 2**20 / raw:.1f} x the arrays")
    print(f"arrays {raw / 2**20:.1f} MiB raw, stored {stored / 2**20:.1f} MiB (npy+zlib + skeleton), "
          f"encode {encode_s:.2f} s")
    print(f"JSON view {size / 2**20:.1f} MiB streamed in {json_s:.2f} s")
    if args.stages:
        tracer.report()


if __name__ == "__main__":
    main()

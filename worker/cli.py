"""``seakeep worker``, ``seakeep sweep`` and ``seakeep solve`` (dispatched by seakeep/cli.py).

- ``seakeep worker [--concurrency N] [--pool prefork|solo|threads] [--loglevel L]
  [--hostname H]``: a Celery worker executing ``seakeep.run_job`` from the configured
  broker (``SEAKEEP_BROKER_URL``; default the embedded SQLite broker under SEAKEEP_HOME).
- ``seakeep sweep``: one sweeper pass (worker.sweeper), printing what it changed.
- ``seakeep solve CASE.json -o RESULT.json [--quiet]``: run one case locally, with no
  database or broker, through the same runner as the worker (worker.runner.run_spec),
  after the same wire-schema validation as ``POST /v1/jobs``; writes the same result
  document the API serves. Exit codes: 0 done, 2 bad case (the JSON pointer and the
  problem are printed on stderr), 1 the analysis failed otherwise, 130 interrupted.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

EXIT_OK, EXIT_FAILED, EXIT_BAD_CASE, EXIT_INTERRUPTED = 0, 1, 2, 130


# --- seakeep worker -------------------------------------------------------------------------

def worker_argv(args: argparse.Namespace) -> list[str]:
    """The ``celery worker`` arguments for the parsed ``seakeep worker`` options."""
    argv = ["worker", f"--concurrency={args.concurrency}", f"--pool={args.pool}",
            f"--loglevel={args.loglevel}", f"--hostname={args.hostname}",
            # no broadcast chatter between workers: the jobs table is the shared state,
            # and the embedded SQL transport has no fanout exchanges at all
            "--without-gossip", "--without-mingle", "--without-heartbeat"]
    return argv


def worker_process_main(argv: list[str] | None = None) -> int:
    """``seakeep worker``: lower this process's priority (``Settings.worker_nice``, before the pool
    forks: its children inherit it), then :func:`worker_main`. Only the command does this, so a
    test that runs :func:`worker_main` in its own process is not re-niced."""
    from api.settings import get_settings

    nice = get_settings().worker_nice
    if nice:
        os.nice(nice)
    return worker_main(argv)


def worker_main(argv: list[str] | None = None) -> int:
    """Run a Celery worker in this process until it is stopped (SIGTERM / Ctrl-C)."""
    from api.settings import get_settings

    settings = get_settings()
    parser = argparse.ArgumentParser(prog="seakeep worker",
                                     description="Run a Celery worker that executes queued jobs.")
    parser.add_argument("--concurrency", type=int, default=1,
                        help="jobs run at once (pool processes or threads; default 1)")
    parser.add_argument("--pool", choices=("prefork", "solo", "threads"), default="prefork",
                        help="prefork (default: hard time limits enforced), solo (one job in "
                             "this process: the embedded default) or threads")
    parser.add_argument("--loglevel", default=settings.log_level, help="default: %(default)s")
    parser.add_argument("--hostname", default=f"seakeep-{os.getpid()}@%h",
                        help="Celery node name (default seakeep-PID@HOST)")
    args = parser.parse_args(argv)
    if args.concurrency < 1:
        parser.error("--concurrency must be at least 1")

    from api.db.migrate import schema_ready
    from worker.celery_app import get_celery_app

    if settings.is_embedded_broker or settings.is_embedded_database:
        settings.ensure_home()
    if not schema_ready("seakeep worker", settings.database_url, doing="running jobs"):
        return EXIT_FAILED
    app = get_celery_app()
    import worker.tasks  # noqa: F401 - registers seakeep.run_job and the worker hooks

    app.worker_main(worker_argv(args))
    return 0


# --- seakeep sweep --------------------------------------------------------------------------

def sweep_main(argv: list[str] | None = None) -> int:
    """One sweeper pass: re-enqueue stale or lost jobs, fail those out of attempts."""
    parser = argparse.ArgumentParser(prog="seakeep sweep",
                                     description="Re-enqueue lost or stale jobs once.")
    parser.parse_args(argv)

    from api.settings import get_settings
    from worker.sweeper import sweep

    counts = sweep(get_settings())
    print(json.dumps(counts, sort_keys=True))
    return 0


# --- seakeep solve --------------------------------------------------------------------------

class BadCase(Exception):
    """A case file that cannot be run: its problems as (RFC 6901 pointer, what is wrong)."""

    def __init__(self, pointer: str, problem: str,
                 more: list[tuple[str, str]] | None = None) -> None:
        self.problems = [(pointer, problem), *(more or [])]
        super().__init__("; ".join(f"{p or '/'}: {d}" for p, d in self.problems))


def load_case(path: str) -> dict[str, Any]:
    """Read and validate a case file (``-`` = stdin); the spec the pipeline receives.

    Validation is the API's own wire schema (``api.schemas.case``), so ``seakeep solve``
    and ``POST /v1/jobs`` accept and reject the same documents.
    """
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise BadCase("", f"cannot read the case file: {exc.strerror or exc}") from exc
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise BadCase("", f"not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
                      ) from exc
    if not isinstance(document, dict):
        raise BadCase("", "a case document is a JSON object")
    if document.get("hull_id") is not None and document.get("hull") is None:
        raise BadCase("/hull_id", "a registered hull needs the service; give 'hull' and "
                                  "'mass' inline to solve locally")
    return validate_case(document)


def validate_case(document: dict[str, Any]) -> dict[str, Any]:
    """Validate ``document`` as ``POST /v1/jobs`` does; returns the spec the job would store.

    The wire schema (``api.schemas.case.CaseIn``, its errors in ``api.problems`` words) and
    the API's own spec builder (``api.jobs.inline.inline_spec``: geometry check, speeds in
    m/s) make both paths accept, reject and run the same documents.
    """
    from pydantic import ValidationError

    from api.jobs.inline import inline_spec
    from api.problems import validation_items
    from api.schemas.case import CaseIn
    from solver.errors import SolverError

    try:
        case = CaseIn.model_validate(document)
    except ValidationError as exc:
        items = [(i["pointer"], i["detail"]) for i in validation_items(exc.errors())]
        raise BadCase(*items[0], more=items[1:]) from exc
    try:
        spec = inline_spec(case)
    except SolverError as exc:
        raise BadCase(exc.pointer, exc.message) from exc
    return spec


def _write_result(document: dict[str, Any], output: str) -> None:
    """Write the (strict JSON, checked by the runner) result document, indented by 2.

    orjson: ~10x the standard library on a large document (0.26 s of a 2 s S175 solve); it
    writes the same JSON values (floats in their shortest round-trip form)."""
    import orjson

    data = orjson.dumps(document, option=orjson.OPT_INDENT_2 | orjson.OPT_APPEND_NEWLINE)
    if output == "-":
        sys.stdout.flush()  # what was printed before goes first
        binary = getattr(sys.stdout, "buffer", None)
        binary.write(data) if binary is not None else sys.stdout.write(data.decode("utf-8"))
        sys.stdout.flush()
    else:
        Path(output).write_bytes(data)


def solve_main(argv: list[str] | None = None) -> int:
    """``seakeep solve CASE.json -o RESULT.json [--quiet]``; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="seakeep solve",
        description="Run one case file locally (no server) and write its result document.")
    parser.add_argument("case", help="case document (JSON; '-' reads stdin)")
    parser.add_argument("-o", "--output", required=True, help="result file ('-' = stdout)")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--csv", metavar="FILE", help="also write the long-form CSV table (as ?format=csv)")
    parser.add_argument("--plots", metavar="DIR", help="also write every plot of the result as DIR/<name>.svg")
    args = parser.parse_args(argv)

    from worker.progress import ProgressBar
    from worker.runner import run_spec

    try:
        spec = load_case(args.case)
    except BadCase as exc:
        for pointer, problem in exc.problems:  # one line per problem: pointer, then words
            print(f"seakeep solve: {args.case}: {pointer or '/'}: {problem}", file=sys.stderr)
        return EXIT_BAD_CASE
    bar = ProgressBar(sys.stderr, enabled=not args.quiet)
    try:
        outcome = run_spec(spec, bar)
    except KeyboardInterrupt:
        bar.close()
        print("seakeep solve: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    bar.close()
    if outcome.status != "succeeded":
        error = outcome.error or {}
        where = f"{error['pointer'] or '/'}: " if "pointer" in error else ""
        print(f"seakeep solve: {args.case}: {where}{error.get('detail', outcome.status)}",
              file=sys.stderr)
        return EXIT_BAD_CASE if "pointer" in error else EXIT_FAILED
    assert outcome.document is not None
    try:
        _write_result(outcome.document, args.output)
        if args.csv:
            from api.results.csv_export import to_csv

            Path(args.csv).write_text(to_csv(outcome.document), encoding="utf-8")
        if args.plots:
            _write_plots(outcome.document, spec, Path(args.plots))
    except (OSError, ValueError) as exc:
        print(f"seakeep solve: cannot write the output: {exc}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def _write_plots(document: dict[str, Any], spec: dict[str, Any], folder: Path) -> None:
    """Every plot the result supports (the names of ``GET /v1/jobs/{id}/plots``) as SVG files."""
    from api.plots.catalog import catalog
    from api.plots.render import render

    folder.mkdir(parents=True, exist_ok=True)
    for ref in catalog(document, spec):
        (folder / f"{ref.name}.svg").write_bytes(render(ref, document, spec))

"""The one command-line entry point, ``seakeep``.

Each sub-command lives in the module that owns its behaviour; this file only
dispatches, importing lazily so that ``seakeep section`` does not pull in the
web stack and ``seakeep serve`` does not pull in Celery.
"""
from __future__ import annotations

import importlib
import os
import sys

#: name -> ("module:function", one-line help). Each function takes ``argv``
#: (the arguments after the sub-command) and returns a process exit code.
COMMANDS: dict[str, tuple[str, str]] = {
    "serve": ("api.server:main", "run the HTTP API (embedded default: SQLite + in-process worker)"),
    "worker": ("worker.cli:worker_process_main", "run a Celery worker that executes queued jobs"),
    "sweep": ("worker.cli:sweep_main", "re-enqueue lost or stale jobs (also runs inside workers)"),
    "solve": ("worker.cli:solve_main", "run one case file locally: seakeep solve CASE.json -o RESULT.json"),
    "migrate": ("api.db.migrate:main", "apply (or revert) the database migrations"),
    "keys": ("api.auth.keys_cli:main", "create, list and revoke API keys"),
    "section": ("seakeep.section_cmd:main", "print the 2D hydrodynamic coefficients of one section"),
    "openapi": ("api.openapi_export:main", "write the OpenAPI description (openapi/openapi.json)"),
}


#: Commands that run many solves side by side (worker processes, the embedded worker of serve):
#: one BLAS thread per process. Several processes per machine with a BLAS thread pool each
#: oversubscribe the cores and spin idle threads (a 12 x 73 x 140 grid took 14.8 s of CPU with
#: the default threads against 7.5 s with one) and starve the API's requests. Set before numpy is
#: imported; a value in the environment wins.
SINGLE_BLAS_THREAD = ("worker", "serve")
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _usage() -> str:
    width = max(len(n) for n in COMMANDS)
    lines = ["usage: seakeep COMMAND [ARGS...]", "", "commands:"]
    lines += [f"  {name:<{width}}  {help_}" for name, (_, help_) in COMMANDS.items()]
    lines += ["", "Run 'seakeep COMMAND --help' for the options of one command."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in {"-h", "--help", "help"}:
        print(_usage())
        return 0
    if argv[0] in {"-V", "--version"}:
        from seakeep import __version__

        print(__version__)
        return 0
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"seakeep: unknown command {name!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    target, _ = COMMANDS[name]
    if name in SINGLE_BLAS_THREAD:
        for variable in BLAS_THREAD_VARIABLES:
            os.environ.setdefault(variable, "1")
    module_name, func_name = target.split(":")
    func = getattr(importlib.import_module(module_name), func_name)
    return int(func(rest) or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

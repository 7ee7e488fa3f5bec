"""``python -m worker.health [--timeout S] [--all | --node NAME]``: is this host's seakeep worker alive?

The worker container's health check (docker-compose.yml). It sends Celery's remote-control
``ping`` through the broker to the workers whose node name ends in ``@<this hostname>`` (the
``seakeep worker`` default node name is ``seakeep-<pid>@<hostname>``; a container's hostname is
its own) and exits 0 when one answers within ``--timeout`` seconds, else 1. An answer means the
worker's consumer runs and is connected to the broker; the prefork pool's main process answers
while its children run jobs (a ``--pool solo`` worker cannot answer during a job). ``--all``
accepts an answer from any worker of the broker (a check from another host); ``--node`` only
from that node name (``seakeep-<pid>@<hostname>``).
The embedded SQLite broker has no remote control: exit 2 with a message.
"""
from __future__ import annotations

import argparse
import re
import socket
import sys


def ping(timeout: float, pattern: str | None) -> list[str]:
    """Node names of the workers that answered a ping within ``timeout`` s (those whose name
    matches the regular expression ``pattern``, unless it is None)."""
    from worker.celery_app import get_celery_app

    app = get_celery_app()
    options = {} if pattern is None else {"pattern": pattern, "matcher": "pcre"}
    # limit=1: return at the first answer instead of waiting out the timeout for more
    replies = app.control.ping(timeout=timeout, limit=1, **options)
    return sorted(name for reply in replies for name in reply)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m worker.health", description=__doc__.split("\n\n")[0])
    parser.add_argument("--timeout", type=float, default=5.0, help="seconds to wait for an answer (default %(default)s)")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--all", action="store_true", help="any worker on the broker, not only this host's")
    which.add_argument("--node", help="only this Celery node name (seakeep-PID@HOST)")
    args = parser.parse_args(argv)

    from api.settings import get_settings

    settings = get_settings()
    if settings.is_embedded_broker:
        print("worker health: the embedded broker has no remote control; nothing to ping", file=sys.stderr)
        return 2
    host = None if args.all else args.node or f"*@{socket.gethostname()}"
    pattern = None if host is None else "^" + ".*".join(map(re.escape, host.split("*"))) + "$"
    try:
        nodes = ping(args.timeout, pattern)
    except Exception as exc:  # noqa: BLE001 - broker unreachable: unhealthy, one line
        print(f"worker health: the broker is unreachable ({type(exc).__name__})", file=sys.stderr)
        return 1
    if not nodes:
        print(f"worker health: no worker{'' if host is None else ' ' + host} answered within {args.timeout:g} s",
              file=sys.stderr)
        return 1
    print(f"worker health: {', '.join(nodes)} answered")
    return 0


if __name__ == "__main__":
    sys.exit(main())

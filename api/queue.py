"""Send "run job X" to the broker, by task name (api never imports worker).

Called only after the job row is committed. A broker that is down does not fail the request:
the job stays queued (``enqueued_at`` null) and the sweeper re-sends it; the job's
``progress_message`` says so, in words that name no host, port or password (clients read it:
the exception, which does, goes to the log).
"""
from __future__ import annotations

import logging
import threading

from api.settings import Settings

log = logging.getLogger("seakeep.api.queue")

TASK_NAME = "seakeep.run_job"
#: Seconds to wait for the broker before giving up on one send (the sweeper retries later).
SEND_TIMEOUT_S = 3.0

_apps: dict[str, object] = {}
_lock = threading.Lock()


def _celery(broker_url: str):  # type: ignore[no-untyped-def]
    with _lock:
        app = _apps.get(broker_url)
        if app is None:
            from celery import Celery

            app = Celery("seakeep-api", broker=broker_url)
            options: dict[str, object] = {"max_retries": 1, "interval_start": 0, "interval_step": 0.5,
                                          "interval_max": 0.5}
            if broker_url.startswith(("redis://", "rediss://")):
                options["socket_connect_timeout"] = SEND_TIMEOUT_S
            app.conf.update(
                broker_connection_retry_on_startup=False,
                broker_connection_timeout=SEND_TIMEOUT_S,
                broker_transport_options=options,
                task_ignore_result=True,
            )
            _apps[broker_url] = app
        return app


#: Why a send failed, as clients are told (``progress_message``).
BROKER_UNREACHABLE = "the broker is unreachable"


def enqueue(job_id: str, settings: Settings) -> str | None:
    """Send task ``seakeep.run_job(job_id)`` to ``settings.queue_name``; None on success, else
    :data:`BROKER_UNREACHABLE` (the details, which name the broker's host, are logged)."""
    try:
        _celery(settings.broker_url).send_task(TASK_NAME, args=[job_id], queue=settings.queue_name,
                                                 retry=False)
    except Exception as exc:  # noqa: BLE001 - any broker failure leaves the job for the sweeper
        log.warning("could not send job %s to the broker (%s: %s); the sweeper will re-send it",
                    job_id, type(exc).__name__, exc)
        return BROKER_UNREACHABLE
    return None

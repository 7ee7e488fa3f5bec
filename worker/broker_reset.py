"""Notice that the Redis broker lost its messages (a restart without persistence, a flush).

A Redis restarted without AOF comes back empty: every queued job's message is gone, and the
sweeper's back-off re-send (``requeue_queued_after_s``, 5 min by default) would find them
only much later. Redis with AOF (``appendfsync everysec``) keeps them, up to the last second
before a crash. So each sweeper pass compares a marker key in the broker's database with the
server's ``INFO server`` ``run_id`` (a random id Redis draws at every start):

- marker missing (the data is gone) or naming another ``run_id`` (the server restarted, and
  the second before a crash may be lost even with AOF): the broker was **reset**, every queued
  job is re-sent (:func:`worker.sweeper.sweep`) and then the marker is set to the new
  ``run_id``;
- marker equal to ``run_id``: nothing happened.

A re-sent message whose original still exists is harmless (``claim`` runs a job once). Several
sweepers (one per worker) notice the same reset; a short lock key (``SET NX EX``) lets one of
them re-send, and if it dies before setting the marker the lock expires and another one does.
The embedded SQL broker keeps its messages in the SQLite file: nothing to watch there.
"""
from __future__ import annotations

import logging
import threading
from typing import Any

from api.settings import Settings

log = logging.getLogger(__name__)

#: Seconds a sweeper holds the right to re-send after a reset (it re-sends within a pass).
RESEND_LOCK_S = 60
#: Seconds to wait for Redis before a pass gives up on the check (it runs again next pass).
TIMEOUT_S = 3.0

_clients: dict[str, Any] = {}
_clients_lock = threading.Lock()


def marker_key(settings: Settings) -> str:
    """The marker's key, one per queue (deployments sharing a Redis keep apart by queue)."""
    return f"seakeep:broker-run-id:{settings.queue_name}"


def _client(url: str) -> Any:
    import redis

    with _clients_lock:
        client = _clients.get(url)
        if client is None:
            client = _clients[url] = redis.Redis.from_url(
                url, socket_connect_timeout=TIMEOUT_S, socket_timeout=TIMEOUT_S)
        return client


class BrokerReset:
    """A reset seen by this sweeper, which holds the right to re-send: call :meth:`done`
    once every queued job was sent again (sets the marker, frees the lock)."""

    def __init__(self, settings: Settings, run_id: str) -> None:
        self.settings = settings
        self.run_id = run_id

    def done(self) -> None:
        client = _client(self.settings.broker_url)
        key = marker_key(self.settings)
        client.set(key, self.run_id)
        client.delete(key + ":resending")


def check(settings: Settings) -> BrokerReset | None:
    """A :class:`BrokerReset` when the Redis broker was reset since the marker was set and
    this process is the one to re-send; None otherwise (no reset, another sweeper re-sends,
    not a Redis broker, or Redis unreachable: the pass's sends fail and are retried anyway)."""
    if not settings.broker_url.startswith(("redis://", "rediss://")):
        return None
    try:
        client = _client(settings.broker_url)
        run_id = str(client.info("server")["run_id"])
        key = marker_key(settings)
        marker = client.get(key)
        if marker is not None and marker.decode() == run_id:
            return None
        if not client.set(key + ":resending", run_id, nx=True, ex=RESEND_LOCK_S):
            return None  # another sweeper is re-sending
    except Exception:  # noqa: BLE001 - Redis down: nothing can be sent now; checked next pass
        log.warning("broker check failed (the broker is unreachable?)", exc_info=True)
        return None
    log.warning("broker %s: its messages may be lost (marker %s, server run_id %s): re-sending "
                "every queued job", "reset" if marker is None else "restarted",
                "missing" if marker is None else "of another run", run_id)
    return BrokerReset(settings, run_id)

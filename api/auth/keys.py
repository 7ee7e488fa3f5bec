"""API keys: ``sk_<prefix>_<secret>``; only the sha256 of the secret is stored.

The prefix is public (shown by ``seakeep keys list``) and finds the row; the secret is
compared in constant time against its stored hash.

A verified key is remembered in this process for :data:`CACHE_TTL_S` seconds (keyed by the
database and the sha256 of the whole key, never the key itself), so that a client's stream of
requests costs one ``api_keys`` SELECT per key every few seconds instead of one per request.
The price: a key revoked by another process (``seakeep keys revoke``, another API process) is
still accepted by this one for at most :data:`CACHE_TTL_S` seconds; a revocation through this
process (:func:`revoke_key`: the admin API, the dashboard) takes effect here once it is committed.
"""
from __future__ import annotations

import hashlib
import hmac
import secrets
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass

from sqlalchemy import URL, event, select
from sqlalchemy.orm import Session

from api.db.models import ApiKey, utcnow

SCOPES = ("jobs:write", "jobs:read", "lookups:read", "admin")
ADMIN = "admin"


class KeyError_(ValueError):
    """A malformed scope list or key."""


def hash_secret(secret: str) -> str:
    """sha256 hex digest of a key's secret part."""
    return hashlib.sha256(secret.encode()).hexdigest()


def check_scopes(scopes: Iterable[str]) -> list[str]:
    """The scopes, validated against ``SCOPES`` (sorted, without duplicates)."""
    scopes = sorted({s.strip() for s in scopes if s.strip()})
    unknown = [s for s in scopes if s not in SCOPES]
    if unknown:
        raise KeyError_(f"unknown scope(s) {', '.join(unknown)}; allowed: {', '.join(SCOPES)}")
    if not scopes:
        raise KeyError_(f"at least one scope is needed; allowed: {', '.join(SCOPES)}")
    return scopes


def create_key(session: Session, owner: str, scopes: Iterable[str], name: str = "") -> str:
    """Store a new key for ``owner`` with ``scopes`` and return its plaintext (shown once)."""
    scopes = check_scopes(scopes)
    prefix = secrets.token_hex(6)
    secret = secrets.token_hex(24)
    session.add(ApiKey(prefix=prefix, secret_hash=hash_secret(secret), owner=owner,
                       scopes=scopes, name=name))
    session.flush()
    return f"sk_{prefix}_{secret}"


@dataclass(frozen=True)
class Principal:
    """Who is calling: the key's owner and scopes (``admin`` implies every scope)."""

    key_id: str
    prefix: str
    owner: str
    scopes: frozenset[str]

    @property
    def is_admin(self) -> bool:
        return ADMIN in self.scopes

    def has(self, scope: str) -> bool:
        return self.is_admin or scope in self.scopes


def split_key(plaintext: str) -> tuple[str, str] | None:
    """(prefix, secret) of a well-formed key, else None."""
    parts = plaintext.strip().split("_", 2)
    if len(parts) != 3 or parts[0] != "sk" or not parts[1] or not parts[2]:
        return None
    return parts[1], parts[2]


#: Seconds a verified key is trusted without reading its row again: the longest time a key
#: revoked by another process stays usable in this one.
CACHE_TTL_S = 5.0
#: Keys remembered at most (the oldest are forgotten first).
CACHE_MAX_KEYS = 1024
#: (database URL, sha256 of the whole key) -> (principal, monotonic time it expires)
_verified: dict[tuple[URL, bytes], tuple[Principal, float]] = {}
_verified_lock = threading.Lock()


def _cache_key(session: Session, plaintext: str) -> tuple[URL, bytes] | None:
    bind = session.bind  # the engine: no connection is checked out for it
    if bind is None:
        return None
    return bind.engine.url, hashlib.sha256(plaintext.encode()).digest()


def forget_verified(prefix: str | None = None) -> None:
    """Forget the cached verifications of the key with ``prefix`` (every key when None)."""
    with _verified_lock:
        for key in [k for k, (p, _) in _verified.items() if prefix is None or p.prefix == prefix]:
            del _verified[key]


def cached_principal(database_url: URL, plaintext: str) -> Principal | None:
    """The principal of a key that :func:`verify_key` verified on the database at ``database_url``
    less than :data:`CACHE_TTL_S` ago, without any I/O; None when it is not cached (then verify it).
    For hot async routes (``api.lookups``) that answer from memory without a thread hand-off."""
    cached = _verified.get((database_url, hashlib.sha256(plaintext.encode()).digest()))
    return cached[0] if cached is not None and cached[1] > time.monotonic() else None


def verify_key(session: Session, plaintext: str, touch: bool = True) -> Principal | None:
    """The principal of a valid, unrevoked key, else None; records ``last_used_at`` (at most
    once a minute). A key verified less than :data:`CACHE_TTL_S` ago is not read again."""
    parts = split_key(plaintext)
    if parts is None:
        return None
    cache_key = _cache_key(session, plaintext)
    now_s = time.monotonic()
    cached = _verified.get(cache_key) if cache_key is not None else None
    if cached is not None and cached[1] > now_s:
        return cached[0]
    principal = _verify_row(session, *parts, touch=touch)
    if principal is not None and cache_key is not None:
        with _verified_lock:
            if len(_verified) >= CACHE_MAX_KEYS:
                _verified.pop(next(iter(_verified)))
            _verified[cache_key] = (principal, now_s + CACHE_TTL_S)
    return principal


def _verify_row(session: Session, prefix: str, secret: str, touch: bool) -> Principal | None:
    row = session.scalar(select(ApiKey).where(ApiKey.prefix == prefix))
    if row is None or row.revoked_at is not None:
        return None
    if not hmac.compare_digest(row.secret_hash, hash_secret(secret)):
        return None
    now = utcnow()
    # Written at most once a minute: every request would otherwise be a write (SQLite locks).
    if touch and (row.last_used_at is None or (now - row.last_used_at).total_seconds() > 60):
        row.last_used_at = now
    return Principal(key_id=row.id, prefix=row.prefix, owner=row.owner, scopes=frozenset(row.scopes))


def revoke_key(session: Session, prefix: str) -> bool:
    """Revoke the key with ``prefix``; False when there is none (or it is revoked already)."""
    row = session.scalar(select(ApiKey).where(ApiKey.prefix == prefix))
    if row is None or row.revoked_at is not None:
        return False
    row.revoked_at = utcnow()
    # this process stops accepting it at the commit (a request verified in between would
    # otherwise cache the row as it was); other processes within CACHE_TTL_S
    forget_verified(prefix)
    event.listen(session, "after_commit", lambda _s: forget_verified(prefix), once=True)
    return True

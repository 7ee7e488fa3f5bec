"""Dashboard sign-in: an API key exchanged for a server-side session, CSRF and Origin checks.

- ``POST /admin/login`` with a valid key (scope ``admin`` or ``jobs:read``) stores a row in
  ``admin_sessions`` (only the sha256 of the cookie's token) and sets the cookie
  ``seakeep_session``: HttpOnly, SameSite=Strict, Path=/admin, Max-Age = :data:`SESSION_TTL_S`,
  and Secure when the request came over HTTPS. Logout deletes the row; a revoked key's
  sessions are refused at once (the look-up joins the key).
- Every state-changing form carries the session's ``csrf_token`` (compared in constant time)
  and must come from this origin (``Origin``, else ``Referer``, when the browser sends one):
  SameSite=Strict already keeps the cookie off cross-site requests; these are the second wall.
- Scripts and checks send ``Authorization: Bearer <key>`` instead: no cookie, so no CSRF check.
"""
from __future__ import annotations

import hashlib
import hmac
import secrets
from dataclasses import dataclass
from datetime import timedelta
from urllib.parse import urlsplit

from fastapi import Request, Response
from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from api.auth.keys import Principal, verify_key
from api.db.models import AdminSession, ApiKey, utcnow

COOKIE = "seakeep_session"
#: Lifetime of a dashboard session, s (8 h: a working day; then the key is asked again).
SESSION_TTL_S = 8 * 3600
#: Scopes that may sign in: operators (admin) and engineers (jobs:read, their own job pages).
LOGIN_SCOPES = ("admin", "jobs:read")


@dataclass(frozen=True)
class Caller:
    """Who is looking at a page: the key's principal and, when signed in by cookie, the session's
    CSRF token (None for a Bearer request)."""

    principal: Principal
    csrf_token: str | None = None
    token_hash: str | None = None


class SignInRequired(Exception):
    """No (valid) session: the browser is sent to the login page (``reason`` says why)."""

    def __init__(self, reason: str = "") -> None:
        super().__init__(reason)
        self.reason = reason


def _hash(token: str) -> str:
    return hashlib.sha256(token.encode()).hexdigest()


def start(session: Session, principal: Principal) -> tuple[str, str]:
    """A new session for ``principal``: (cookie token, CSRF token). Expired rows are deleted on the way."""
    now = utcnow()
    session.execute(delete(AdminSession).where(AdminSession.expires_at < now))
    token, csrf = secrets.token_urlsafe(32), secrets.token_urlsafe(24)
    session.add(AdminSession(token_hash=_hash(token), key_id=principal.key_id, csrf_token=csrf,
                             created_at=now, expires_at=now + timedelta(seconds=SESSION_TTL_S)))
    session.flush()
    return token, csrf


def end(session: Session, caller: Caller) -> None:
    """Logout: the session row is deleted (the cookie no longer opens anything)."""
    if caller.token_hash is not None:
        session.execute(delete(AdminSession).where(AdminSession.token_hash == caller.token_hash))


def set_cookie(response: Response, request: Request, token: str) -> None:
    response.set_cookie(COOKIE, token, max_age=SESSION_TTL_S, path="/admin", httponly=True,
                        samesite="strict", secure=request.url.scheme == "https")


def clear_cookie(response: Response, request: Request) -> None:
    response.delete_cookie(COOKIE, path="/admin", httponly=True, samesite="strict",
                           secure=request.url.scheme == "https")


def from_cookie(session: Session, token: str) -> Caller | None:
    """The caller of an unexpired session whose key is not revoked, else None."""
    row = session.execute(
        select(AdminSession, ApiKey).join(ApiKey, ApiKey.id == AdminSession.key_id)
        .where(AdminSession.token_hash == _hash(token))).first()
    if row is None:
        return None
    stored, key = row
    if stored.expires_at <= utcnow() or key.revoked_at is not None:
        return None
    principal = Principal(key_id=key.id, prefix=key.prefix, owner=key.owner, scopes=frozenset(key.scopes))
    return Caller(principal, stored.csrf_token, stored.token_hash)


def caller(request: Request, session: Session) -> Caller:
    """The page's caller: a Bearer key (401 problem when invalid) or the session cookie
    (:class:`SignInRequired` when missing, forged, expired or of a revoked key)."""
    from api.deps import current_key
    from fastapi.security import HTTPAuthorizationCredentials

    header = request.headers.get("authorization")
    if header is not None:
        scheme, _, credentials = header.partition(" ")
        creds = HTTPAuthorizationCredentials(scheme=scheme, credentials=credentials.strip()) \
            if scheme.lower() == "bearer" else None
        return Caller(current_key(session, creds))
    token = request.cookies.get(COOKIE)
    if not token:
        raise SignInRequired()
    found = from_cookie(session, token)
    if found is None:
        raise SignInRequired("your session has ended or is not valid: sign in again")
    return found


def login(session: Session, key: str) -> Principal | None:
    """The principal of ``key`` when it may sign in (valid, unrevoked, admin or jobs:read)."""
    principal = verify_key(session, key)
    if principal is None or not any(principal.has(s) for s in LOGIN_SCOPES):
        return None
    return principal


def same_origin(request: Request) -> bool:
    """False when the browser says the request comes from another origin (``Origin``, else
    ``Referer``); True when it says nothing (an old client: the CSRF token still decides)."""
    own = f"{request.url.scheme}://{request.headers.get('host', '')}"
    origin = request.headers.get("origin")
    if origin is not None:
        return origin == own
    referer = request.headers.get("referer")
    if referer:
        parts = urlsplit(referer)
        return f"{parts.scheme}://{parts.netloc}" == own
    return True


def csrf_ok(request: Request, who: Caller, submitted: str | None) -> bool:
    """A state-changing request is allowed: Bearer callers always (no ambient credential); a
    cookie session only from this origin and with its CSRF token."""
    if who.csrf_token is None:
        return True
    return same_origin(request) and submitted is not None and hmac.compare_digest(submitted, who.csrf_token)

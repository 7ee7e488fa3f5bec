"""FastAPI dependencies as ``Annotated`` aliases, so a route signature reads like its contract.

``SettingsDep`` the app's settings; ``SessionDep`` one session per request (commits when the
route returns, before the response is sent; rolls back on an exception); ``CurrentKey`` the
caller's verified API key; ``ReadKey`` / ``WriteKey`` / ``AdminKey`` the same with a scope checked.
"""
from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Annotated

from fastapi import Depends, Path, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from sqlalchemy.orm import Session

from api.auth.keys import Principal, verify_key
from api.problems import Problem
from api.settings import Settings
from api.db.session import request_session, transaction


# Dependencies that do no I/O are ``async def``: FastAPI runs a sync one on anyio's thread
# pool, a hand-off per dependency per request (a POST made six).

async def get_settings_dep(request: Request) -> Settings:
    return request.app.state.settings


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]


def get_session(request: Request) -> Iterator[Session]:
    """The request's session, on one connection held from its first statement to its end
    (``api.db.session.RequestSession``)."""
    with transaction(lambda: request_session(request.app.state.sessionmaker)) as session:
        yield session


SessionDep = Annotated[Session, Depends(get_session, scope="function")]

_bearer = HTTPBearer(auto_error=False, description="API key: `Authorization: Bearer sk_<prefix>_<secret>`")
_CHALLENGE = {"WWW-Authenticate": 'Bearer realm="seakeep"'}


def current_key(
    session: SessionDep,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> Principal:
    """The verified caller; 401 (with ``WWW-Authenticate``) for a missing, unknown or revoked key."""
    if credentials is None:
        raise Problem(401, "an API key is required: send 'Authorization: Bearer sk_<prefix>_<secret>'",
                      slug="unauthorized", headers=_CHALLENGE)
    principal = verify_key(session, credentials.credentials)
    if principal is None:
        raise Problem(401, "the API key is not valid (unknown, malformed or revoked)", slug="unauthorized",
                      headers={"WWW-Authenticate": 'Bearer realm="seakeep", error="invalid_token"'})
    return principal


CurrentKey = Annotated[Principal, Depends(current_key)]


def require(scope: str) -> Callable[[Principal], Principal]:
    """A dependency that answers 403 unless the caller's key has ``scope`` (admin has all)."""

    async def check(principal: CurrentKey) -> Principal:
        if not principal.has(scope):
            raise Problem(403, f"this API key lacks the scope {scope!r} (it has: "
                          f"{', '.join(sorted(principal.scopes)) or 'none'})", slug="forbidden",
                          required_scope=scope)
        return principal

    return check


ReadKey = Annotated[Principal, Depends(require("jobs:read"))]
WriteKey = Annotated[Principal, Depends(require("jobs:write"))]
AdminKey = Annotated[Principal, Depends(require("admin"))]


#: Ids in paths (uuid strings, key prefixes): letters, digits, '-' and '_'. Anything else (a
#: NUL byte, which PostgreSQL refuses in a query parameter, or 5 kB of text) is a 422 naming
#: the parameter instead of reaching the database.
ID_PATTERN = r"^[A-Za-z0-9_-]+$"
ID_MAX_LENGTH = 64
JobId = Annotated[str, Path(pattern=ID_PATTERN, max_length=ID_MAX_LENGTH, description="job id")]
HullId = Annotated[str, Path(pattern=ID_PATTERN, max_length=ID_MAX_LENGTH, description="hull id")]
KeyPrefix = Annotated[str, Path(pattern=ID_PATTERN, max_length=32, description="public prefix of the key")]

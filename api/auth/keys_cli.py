"""``seakeep keys create|list|revoke``: manage API keys in the configured database.

``create`` prints the new key alone on its LAST line (scripts take ``tail -n1``). The database
is the one the server uses (``SEAKEEP_DATABASE_URL``, default SQLite under ``SEAKEEP_HOME``).
"""
from __future__ import annotations

import argparse
import sys

from sqlalchemy import select

from api.auth.keys import SCOPES, KeyError_, create_key, revoke_key
from api.db.models import ApiKey
from api.db.session import session_scope
from api.settings import get_settings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="seakeep keys", description="Manage API keys.")
    sub = parser.add_subparsers(dest="action", required=True)
    create = sub.add_parser("create", help="create a key; prints it alone on the last line")
    create.add_argument("--scopes", required=True, help=f"comma separated: {','.join(SCOPES)}")
    create.add_argument("--owner", default="default", help="owner of the rows the key sees")
    create.add_argument("--name", default="", help="a label for the key")
    sub.add_parser("list", help="list keys (prefix, owner, scopes, state)")
    revoke = sub.add_parser("revoke", help="revoke a key by its prefix")
    revoke.add_argument("prefix")
    args = parser.parse_args(argv)

    settings = get_settings()
    from api.db.migrate import schema_ready

    if settings.is_embedded_database:
        settings.ensure_home()  # `seakeep keys create` works before `serve`: it migrates SQLite too
    if not schema_ready("seakeep keys", settings.database_url, doing="managing keys"):
        return 1
    with session_scope(settings) as session:
        if args.action == "create":
            try:
                key = create_key(session, args.owner, args.scopes.split(","), args.name)
            except KeyError_ as exc:
                print(f"seakeep keys: {exc}", file=sys.stderr)
                return 2
            print(f"created key for owner {args.owner!r} with scopes {args.scopes}; it is shown only once:")
            print(key)
        elif args.action == "list":
            for row in session.scalars(select(ApiKey).order_by(ApiKey.created_at)):
                state = "revoked" if row.revoked_at else "active"
                used = row.last_used_at.isoformat() if row.last_used_at else "never"
                print(f"{row.prefix}\t{row.owner}\t{','.join(row.scopes)}\t{state}\tlast used {used}\t{row.name}")
        else:
            if not revoke_key(session, args.prefix):
                print(f"seakeep keys: no active key with prefix {args.prefix!r}", file=sys.stderr)
                return 1
            print(f"revoked {args.prefix}")
    return 0

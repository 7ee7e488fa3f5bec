"""Apply or revert the Alembic migrations: ``seakeep migrate [--revision head] [--downgrade REV]``.

The schema is created only here (never ``metadata.create_all``). The database URL comes from
the caller or the settings (``SEAKEEP_DATABASE_URL``, default SQLite under ``SEAKEEP_HOME``).

:func:`check_schema` is THE rule every process applies before it uses a database (``seakeep
serve``, ``seakeep worker``, ``seakeep keys``, ``/readyz``), so that a rolling upgrade works as
the README says (the new release migrates first; its migrations keep the previous release
working):

- at this build's head: ok;
- unmigrated, or at an older revision this build ships: refused, "run `seakeep migrate`"
  (the embedded SQLite database is migrated on the spot instead, where the caller asks);
- at a revision this build does not know (a newer release migrated it): accepted, logged.
"""
from __future__ import annotations

import argparse
import logging
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory

import migrations
from api.db.session import make_engine

MIGRATIONS_DIR = Path(migrations.__file__).resolve().parent

log = logging.getLogger(__name__)


def alembic_config(url: str) -> Config:
    """An Alembic config for ``url`` (env.py reads it from ``attributes["url"]``)."""
    cfg = Config(str(MIGRATIONS_DIR / "alembic.ini"))
    cfg.set_main_option("script_location", str(MIGRATIONS_DIR))
    cfg.attributes["url"] = url
    # Keep the application's logging as it is (fileConfig would replace its handlers).
    cfg.attributes["configure_logging"] = False
    return cfg


def upgrade(url: str, revision: str = "head") -> None:
    """Upgrade the database at ``url`` to ``revision``."""
    command.upgrade(alembic_config(url), revision)


def downgrade(url: str, revision: str) -> None:
    """Downgrade the database at ``url`` to ``revision`` (``"base"`` drops everything)."""
    command.downgrade(alembic_config(url), revision)


def head() -> str:
    """The newest revision shipped with this version of seakeep."""
    heads = ScriptDirectory.from_config(alembic_config("")).get_heads()
    return heads[0]


@lru_cache(maxsize=1)
def known_revisions() -> frozenset[str]:
    """Every revision shipped with this version of seakeep (read once: the files do not change)."""
    return frozenset(script.revision for script in ScriptDirectory.from_config(alembic_config("")).walk_revisions())


def needs_migration(revision: str | None) -> bool:
    """Whether a database at ``revision`` is behind this build: unmigrated (None) or at a revision
    this build ships other than its head. A revision this build does not know is a newer build's
    (a rolling upgrade migrated the database first; its migrations keep the previous release
    working, README "Production"), so it is not behind."""
    return revision is None or (revision != head() and revision in known_revisions())


def current(url: str) -> str | None:
    """The revision the database at ``url`` is at (None for an unmigrated database)."""
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            return MigrationContext.configure(conn).get_current_revision()
    finally:
        engine.dispose()


def is_up_to_date(url: str) -> bool:
    """True when the database at ``url`` is at the head revision."""
    return current(url) == head()


class SchemaBehind(RuntimeError):
    """The database is unmigrated or at an older revision than this build's head."""


@dataclass(frozen=True)
class SchemaState:
    """What :func:`schema_state` found: ``ready`` (this build may use the database) and a
    one-line ``report`` ("ok", or which revision and what to do)."""

    revision: str | None
    ready: bool
    report: str


def schema_state(revision: str | None) -> SchemaState:
    """The rule (module docstring) applied to a database at ``revision``."""
    if revision == head():
        return SchemaState(revision, True, "ok")
    if needs_migration(revision):
        return SchemaState(revision, False, f"not migrated (at {revision or 'no revision'}, need {head()}): "
                           "run `seakeep migrate`")
    return SchemaState(revision, True, f"ok (at revision {revision}, newer than this build's {head()})")


def check_schema(url: str, *, migrate_embedded: bool = False, doing: str = "using it") -> str | None:
    """Apply the rule to the database at ``url`` before using it.

    Returns None at the head revision, else a line to print (the embedded database was
    migrated, or a newer release's revision is accepted: also logged). Raises
    :class:`SchemaBehind` (its message says to run ``seakeep migrate``) when the database is
    behind, unless ``migrate_embedded`` and it is SQLite, which is then migrated to head.
    ``doing`` ends the accepted line ("serving", "running jobs"). Errors reaching the database
    propagate (callers word them without the URL).
    """
    state = schema_state(current(url))
    if state.ready and state.revision == head():
        return None
    if state.ready:
        log.info("database at revision %s, newer than this build's %s (a newer release migrated it): "
                 "accepted", state.revision, head())
        return (f"the database is at revision {state.revision}, newer than this build's {head()} "
                f"(a newer release migrated it): {doing}")
    if migrate_embedded and url.startswith("sqlite"):
        upgrade(url)
        return f"migrated the embedded database {_redacted(url)} to revision {head()}"
    raise SchemaBehind(f"the database is at {state.revision or 'no revision (empty)'}, older than this "
                       f"build's {head()}: run `seakeep migrate` first (with the same SEAKEEP_DATABASE_URL)")


def schema_ready(prog: str, url: str, doing: str) -> bool:
    """:func:`check_schema` for a command-line program ``prog`` (the embedded database is
    migrated on the spot): False, with the reason on stderr (no URL, no traceback), when the
    program must not use the database."""
    try:
        note = check_schema(url, migrate_embedded=True, doing=doing)
    except SchemaBehind as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return False
    except Exception as exc:  # noqa: BLE001 - unreachable database: one line, no URL, no traceback
        print(f"{prog}: cannot reach the database ({type(exc).__name__}); check SEAKEEP_DATABASE_URL "
              "and that the server is up", file=sys.stderr)
        return False
    if note:
        print(f"{prog}: {note}", file=sys.stderr)
    return True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="seakeep migrate",
        description="Apply the database migrations (SEAKEEP_DATABASE_URL, default SQLite under SEAKEEP_HOME).",
    )
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--revision", default="head", help="upgrade to this revision (default: head)")
    group.add_argument("--downgrade", metavar="REV", help="downgrade to REV ('base' drops all tables)")
    parser.add_argument("--database-url", help="override SEAKEEP_DATABASE_URL")
    args = parser.parse_args(argv)

    from api.settings import get_settings

    url = args.database_url or get_settings().database_url
    shown = _redacted(url)
    try:
        if args.downgrade:
            downgrade(url, args.downgrade)
            print(f"seakeep migrate: {shown} downgraded to {args.downgrade}")
        else:
            upgrade(url, args.revision)
            print(f"seakeep migrate: {shown} at revision {current(url)}")
    except Exception as exc:  # noqa: BLE001 - a CLI reports any failure in one line
        print(f"seakeep migrate: failed on {shown}: {exc}", file=sys.stderr)
        return 1
    return 0


def _redacted(url: str) -> str:
    from sqlalchemy.engine import make_url

    return make_url(url).render_as_string(hide_password=True)

"""Start the practice page from the command line: check the settings, open the store, say where, serve.

``serve`` returns the exit status: 2 with a one-line message for a bad roster, token or database, else 0 when
uvicorn stops.
"""

import os
import secrets
import sqlite3
import sys

import uvicorn

from ..answers.printable import printable
from . import connections
from .app import create_app
from .roster import RosterError, read_roster
from .store import Unwritable


def serve(host, port, db, teacher_token=None, workers=None, roster_path=None):
    """Serve the page on host:port with attempts in the SQLite file db; the exit status."""
    given = teacher_token or os.environ.get("DERIVATIONS_TEACHER_TOKEN")
    token = given or secrets.token_urlsafe(18)
    try:
        roster = read_roster(roster_path) if roster_path else None
        app = create_app(db, token, workers=workers, roster=roster)
    except RosterError as error:
        return _refused(f"--roster: {error}")
    except ValueError as error:
        return _refused(str(error))
    except Unwritable as error:
        return _refused(f"--db: '{printable(db)}' {error}")
    except sqlite3.Error as error:
        return _refused(f"--db: cannot open '{printable(db)}' as an SQLite database: {error}")
    where = f"http://{'[' + host + ']' if ':' in host else host}:{port}"
    print(f"practice page: {where}/   attempts: {printable(db)}", flush=True)
    if not given:
        print(f"teacher token: {token}   (teacher's page: {where}/teacher)", flush=True)
    if roster is not None:
        print(f"roster: {len(roster)} students from {printable(roster_path)}; checks need their codes", flush=True)
    sys.setswitchinterval(0.001)  # the event loop waits at most 1 ms (not 5) for the GIL a variant build holds
    uvicorn.Server(connections.config(app, host, port)).run()
    return 0


def _refused(message):
    """Exit status 2, after the one-line message on stderr."""
    print(f"derivations serve: {message}", file=sys.stderr)
    return 2

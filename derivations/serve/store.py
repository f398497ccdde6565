"""Attempts in SQLite: one row per checked answer, committed (WAL, synchronous=FULL) before the answer is sent.

This is the only module that touches storage. A course that outgrows one machine replaces ``connect`` and
the SQL placeholders here (``?`` becomes ``%s`` with psycopg) to point at PostgreSQL; nothing else changes.
"""

import sqlite3
import threading
import time

SCHEMA = """
CREATE TABLE IF NOT EXISTS attempts (
    id INTEGER PRIMARY KEY,
    at REAL NOT NULL,
    student TEXT NOT NULL,
    variant TEXT NOT NULL,
    quantity TEXT NOT NULL,
    answer TEXT NOT NULL,
    verdict TEXT NOT NULL,
    code TEXT NOT NULL,
    score REAL,
    feedback TEXT NOT NULL
)
"""
COLUMNS = ("id", "at", "student", "variant", "quantity", "answer", "verdict", "code", "score", "feedback")


def connect(path):
    """A connection in write-ahead-log mode, synced at each commit: a killed server loses nothing it acknowledged."""
    connection = sqlite3.connect(path, check_same_thread=False, isolation_level=None, timeout=30)
    connection.execute("PRAGMA journal_mode=WAL")
    connection.execute("PRAGMA synchronous=FULL")
    connection.execute(SCHEMA)
    return connection


class Attempts:
    """The attempts table; one connection, used by one thread at a time."""

    def __init__(self, path):
        self.path = path
        self.connection = connect(path)
        self.lock = threading.Lock()

    def add(self, *, student, variant, quantity, answer, verdict, code, score, feedback):
        """Store one attempt and commit it; its id once the commit has returned."""
        with self.lock:
            cursor = self.connection.execute(
                "INSERT INTO attempts (at, student, variant, quantity, answer, verdict, code, score, feedback) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (time.time(), student, variant, quantity, answer, verdict, code, score, feedback))
            return cursor.lastrowid  # autocommit mode: the INSERT is committed when execute returns

    def recent(self, limit=200, quantity=None):
        """The latest attempts, newest first, as dicts."""
        where, parameters = ("WHERE quantity = ?", (quantity,)) if quantity else ("", ())
        with self.lock:
            rows = self.connection.execute(
                f"SELECT {', '.join(COLUMNS)} FROM attempts {where} ORDER BY id DESC LIMIT ?",
                (*parameters, limit)).fetchall()
        return [dict(zip(COLUMNS, row)) for row in rows]

    def counts(self):
        """{quantity: {code: n}} over every attempt."""
        with self.lock:
            rows = self.connection.execute(
                "SELECT quantity, code, COUNT(*) FROM attempts GROUP BY quantity, code ORDER BY quantity, code"
            ).fetchall()
        found = {}
        for quantity, code, n in rows:
            found.setdefault(quantity, {})[code] = n
        return found

    def total(self):
        with self.lock:
            return self.connection.execute("SELECT COUNT(*) FROM attempts").fetchone()[0]

    def close(self):
        with self.lock:
            self.connection.close()

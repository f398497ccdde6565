"""Attempts in SQLite: one row per checked answer, committed (WAL, synchronous=FULL) before the answer is sent.

``verified`` is 1 when a roster code vouched for the student, 0 for a practice attempt under a typed name;
``working`` is the student's working as typed, NULL when the attempt had none. A database written before a column
existed gains it at start (``ALTER TABLE``, inside a write transaction, so two servers starting on one file add it
once). The file must be writable when the server starts (a probe write, rolled back), and must still be the same file at
each write: a database removed under a running server is an error, not attempts written to a deleted file.

This is the only module that touches storage. A course that outgrows one machine replaces ``connect`` and
the SQL placeholders here (``?`` becomes ``%s`` with psycopg) to point at PostgreSQL; nothing else changes.
"""

import os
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
    feedback TEXT NOT NULL,
    verified INTEGER NOT NULL DEFAULT 0,
    working TEXT
)
"""
COLUMNS = ("id", "at", "student", "variant", "quantity", "answer", "verdict", "code", "score", "feedback", "verified",
           "working")
ADDED = {"verified": "INTEGER NOT NULL DEFAULT 0", "working": "TEXT"}  # columns an older database may lack


class Unwritable(sqlite3.Error):
    """The attempts file cannot be written (read-only, or removed while the server runs)."""


def connect(path):
    """A connection in write-ahead-log mode, synced at each commit: a killed server loses nothing it acknowledged."""
    connection = sqlite3.connect(path, check_same_thread=False, isolation_level=None, timeout=30)
    connection.execute("PRAGMA journal_mode=WAL")
    connection.execute("PRAGMA synchronous=FULL")
    try:
        connection.execute(SCHEMA)
        _migrate(connection)
        _probe(connection)
    except Unwritable:
        connection.close()
        raise
    return connection


def _migrate(connection):
    """Add each of ADDED's columns the table lacks, checked and added in one write transaction."""
    present = {row[1] for row in connection.execute("PRAGMA table_info(attempts)")}
    if set(ADDED) <= present:
        return
    try:
        connection.execute("BEGIN IMMEDIATE")
        present = {row[1] for row in connection.execute("PRAGMA table_info(attempts)")}
        for column, declared in ADDED.items():
            if column not in present:
                connection.execute(f"ALTER TABLE attempts ADD COLUMN {column} {declared}")
        connection.execute("COMMIT")
    except sqlite3.Error as error:
        raise Unwritable(f"cannot be brought up to date: {error}") from None
    finally:
        if connection.in_transaction:
            connection.execute("ROLLBACK")


def _probe(connection):
    """Write a row and roll it back: a read-only file fails here, at start, not at the first student's check."""
    try:
        connection.execute("BEGIN IMMEDIATE")
        connection.execute("INSERT INTO attempts (at, student, variant, quantity, answer, verdict, code, feedback) "
                           "VALUES (0, '', '', '', '', '', '', '')")
    except sqlite3.Error as error:
        raise Unwritable(f"cannot be written: {error}") from None
    finally:
        if connection.in_transaction:
            connection.execute("ROLLBACK")


class Attempts:
    """The attempts table; one connection, used by one thread at a time."""

    def __init__(self, path):
        self.path = path
        self.connection = connect(path)
        self.file = _identity(path)
        self.lock = threading.Lock()

    def add(self, *, student, variant, quantity, answer, verdict, code, score, feedback, verified=False, working=None):
        """Store one attempt and commit it; its id once the commit has returned. Unwritable when it cannot be."""
        with self.lock:
            if _identity(self.path) != self.file:
                raise Unwritable(f"{self.path} was removed or replaced while the server ran")
            try:
                cursor = self.connection.execute(
                    "INSERT INTO attempts (at, student, variant, quantity, answer, verdict, code, score, feedback, "
                    "verified, working) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    (time.time(), student, variant, quantity, answer, verdict, code, score, feedback, int(verified),
                     working))
            except sqlite3.Error as error:
                raise Unwritable(f"cannot be written: {error}") from None
            return cursor.lastrowid  # autocommit mode: the INSERT is committed when execute returns

    def recent(self, limit=200, quantity=None, before=None):
        """The latest attempts (with ids below ``before``, when given), newest first, as dicts."""
        clauses = [(clause, value) for clause, value in (("quantity = ?", quantity), ("id < ?", before))
                   if value is not None]
        where = ("WHERE " + " AND ".join(c for c, _ in clauses)) if clauses else ""
        with self.lock:
            rows = self.connection.execute(
                f"SELECT {', '.join(COLUMNS)} FROM attempts {where} ORDER BY id DESC LIMIT ?",
                (*(v for _, v in clauses), limit)).fetchall()
        return [dict(zip(COLUMNS, row)) for row in rows]

    def every(self, batch=1000):
        """Every attempt, oldest first, as dicts, read ``batch`` rows at a time (the lock is not held between)."""
        after = 0
        while True:
            with self.lock:
                rows = self.connection.execute(
                    f"SELECT {', '.join(COLUMNS)} FROM attempts WHERE id > ? ORDER BY id LIMIT ?",
                    (after, batch)).fetchall()
            if not rows:
                return
            yield from (dict(zip(COLUMNS, row)) for row in rows)
            after = rows[-1][0]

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


def _identity(path):
    """(device, inode) of the file at ``path``, None when there is none."""
    try:
        found = os.stat(path)
    except OSError:
        return None
    return found.st_dev, found.st_ino

"""Connections a classroom's server can afford: idle and slow ones are closed, and each has its bounds.

uvicorn closes a keep-alive connection idle past ``timeout_keep_alive``, but not one that never sends a
request, nor one that sends its headers a byte at a time. ``Deadline`` is uvicorn's h11 protocol with one
more timer: a request's headers must arrive within REQUEST_SECONDS of the connection's start or of the last
response, else the connection is closed. The body has its own deadline in the app.
"""

import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

REQUEST_SECONDS = 10      # from a connection's start, or its last response, to a request's complete headers
KEEP_ALIVE_SECONDS = 5    # an idle keep-alive connection
HEADER_BYTES = 16 * 1024  # h11's bound on an incomplete request line and headers
CONNECTIONS = 512         # open at once; beyond, uvicorn answers 503


class Deadline(H11Protocol):
    """h11 with a deadline for each request's headers."""

    def connection_made(self, transport):
        super().connection_made(transport)
        self._arm()

    def data_received(self, data):
        super().data_received(data)
        if self._waiting is not None and self.cycle is not self._since:  # a request's headers are in
            self._disarm()

    def on_response_complete(self):
        super().on_response_complete()
        if not self.transport.is_closing():
            self._arm()

    def connection_lost(self, exc):
        self._disarm()
        super().connection_lost(exc)

    def _arm(self):
        self._disarm()
        self._since = self.cycle
        self._waiting = self.loop.call_later(REQUEST_SECONDS, self._expired)

    def _disarm(self):
        if getattr(self, "_waiting", None) is not None:
            self._waiting.cancel()
        self._waiting = None

    def _expired(self):
        self._waiting = None
        running = self.cycle is not self._since and self.cycle is not None and not self.cycle.response_complete
        if not running and not self.transport.is_closing():
            self.transport.close()


def config(app, host, port):
    """uvicorn's Config for ``app`` on ``host:port`` with the bounds above."""
    return uvicorn.Config(app, host=host, port=port, log_level="warning", http=Deadline, lifespan="on",
                          timeout_keep_alive=KEEP_ALIVE_SECONDS, h11_max_incomplete_event_size=HEADER_BYTES,
                          limit_concurrency=CONNECTIONS, server_header=False)

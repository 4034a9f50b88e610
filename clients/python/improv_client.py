"""Direct the actors of a running Improv stage from Python, and hear what happens on it.

A thin ctypes layer over libimprov-client (clients/c), so it speaks the same NATS subjects
(docs/NETWORK.md) and behaves the same way: every call ends within its timeout, and every
failure is an ImprovError carrying the library's code and reason.

    from improv_client import Client
    with Client("nats://127.0.0.1:4222", "lobby") as stage:
        stage.send('Gregor "Sit"')
        for event in stage.events(seconds=10):
            print(event["t"], event["actor"], event["event"])

The library is found as IMPROV_CLIENT_LIBRARY names it, else as the system's loader finds
libimprov-client.so (set LD_LIBRARY_PATH for one installed under a prefix of your own).
"""

import ctypes
import json
import os
import time

__all__ = ["Client", "ImprovError"]

_BUFFER = 1 << 16


class ImprovError(Exception):
    """A call the library refused or that failed: `code` is its IMPROV_E* value (negative)."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


class _Options(ctypes.Structure):
    _fields_ = [
        ("url", ctypes.c_char_p),
        ("stage", ctypes.c_char_p),
        ("credentials_file", ctypes.c_char_p),
        ("user", ctypes.c_char_p),
        ("password", ctypes.c_char_p),
        ("token", ctypes.c_char_p),
        ("actor", ctypes.c_char_p),
        ("timeout_ms", ctypes.c_int),
    ]


def _load():
    lib = ctypes.CDLL(os.environ.get("IMPROV_CLIENT_LIBRARY", "libimprov-client.so.0"))
    handle = ctypes.c_void_p
    lib.improv_connect_with.argtypes = [ctypes.POINTER(_Options), ctypes.POINTER(handle)]
    lib.improv_send.argtypes = [handle, ctypes.c_char_p]
    lib.improv_send_as.argtypes = [handle, ctypes.c_char_p, ctypes.c_char_p]
    lib.improv_receive.argtypes = [handle, ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t]
    lib.improv_pending_size.argtypes = [handle]
    lib.improv_pending_size.restype = ctypes.c_size_t
    lib.improv_property.argtypes = [handle, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p,
                                    ctypes.c_size_t]
    lib.improv_error.argtypes = [handle]
    lib.improv_error.restype = ctypes.c_char_p
    lib.improv_close.argtypes = [handle]
    lib.improv_close.restype = None
    return lib


_lib = None


def _text(value):
    return None if value is None else value.encode("utf-8")


class Client:
    """A connection to one stage. Use it from one thread at a time."""

    IMPROV_EBUFFER = -6

    def __init__(self, url="nats://127.0.0.1:4222", stage="improv", *, actor=None,
                 timeout_ms=0, credentials_file=None, user=None, password=None, token=None):
        global _lib
        if _lib is None:
            _lib = _load()
        options = _Options(_text(url), _text(stage), _text(credentials_file), _text(user),
                           _text(password), _text(token), _text(actor), timeout_ms)
        self._handle = ctypes.c_void_p()
        code = _lib.improv_connect_with(ctypes.byref(options), ctypes.byref(self._handle))
        if code != 0:
            message = self._error()
            self.close()
            raise ImprovError(code, message)
        self._buffer = ctypes.create_string_buffer(_BUFFER)

    def _error(self):
        return _lib.improv_error(self._handle).decode("utf-8", "replace")

    def _check(self, code):
        if code < 0:
            raise ImprovError(code, self._error())
        return code

    def send(self, directive):
        """Sends one directive, e.g. 'Gregor "Sit"'; raises ImprovError when it is refused."""
        self._check(_lib.improv_send(self._handle, directive.encode("utf-8")))

    def send_as(self, actor, directive):
        """Sends one directive as the player of actor, on the actor's own subject (the one a
        player's credentials file of `improv creds --player` allows); raises ImprovError when
        it is refused or denied."""
        self._check(_lib.improv_send_as(self._handle, _text(actor), directive.encode("utf-8")))

    def receive(self, timeout_ms=1000):
        """The next event (a dict, as docs/TRACE.md defines it), or None when none came."""
        n = _lib.improv_receive(self._handle, timeout_ms, self._buffer, len(self._buffer))
        if n == self.IMPROV_EBUFFER:
            self._buffer = ctypes.create_string_buffer(_lib.improv_pending_size(self._handle))
            n = _lib.improv_receive(self._handle, 0, self._buffer, len(self._buffer))
        if self._check(n) == 0:
            return None
        return json.loads(self._buffer.raw[:n].decode("utf-8"))

    def events(self, seconds):
        """Every event that comes within `seconds`."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            event = self.receive(max(1, int(min(left, 1.0) * 1000)))
            if event is not None:
                yield event

    def property(self, owner, name):
        """The blackboard's current value of owner's property name (None when it has none)."""
        n = _lib.improv_property(self._handle, owner.encode("utf-8"), name.encode("utf-8"),
                                 self._buffer, len(self._buffer))
        if n == -9:  # IMPROV_ENOTFOUND
            return None
        return json.loads(self._buffer.raw[:self._check(n)].decode("utf-8"))

    def close(self):
        if self._handle:
            _lib.improv_close(self._handle)
            self._handle = ctypes.c_void_p()

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        self.close()

    def __del__(self):
        if _lib is not None:
            self.close()

"""The exceptions of libtofu: one per ``tofu_status`` error code.

Every failing call of the C library raises the subclass of :class:`TofuError`
that matches its status, with the library's sentence (``tofu_last_error()``)
as the message. Where a built-in exception means the same thing the class
also derives from it, so ``except ValueError`` catches bad arguments too.
"""

from __future__ import annotations

from typing import Dict, Optional, Type

__all__ = [
    "TofuError",
    "InvalidArgument",
    "OutOfMemory",
    "TofuIOError",
    "ParseError",
    "Unsupported",
    "Unstable",
    "DeviceError",
    "PluginError",
    "StateError",
    "InternalError",
    "Cancelled",
    "FrozenError",
    "OutOfRange",
]


class TofuError(Exception):
    """Base of every libtofu error.

    Attributes:
        message: the library's sentence about the failure.
        status: the ``tofu_status`` code (negative).
        status_name: its C name, e.g. ``"TOFU_E_INVALID_ARGUMENT"``.
    """

    status: int = 0
    status_name: str = ""

    def __init__(self, message: str = "", status: Optional[int] = None) -> None:
        super().__init__(message)
        self.message = message
        if status is not None:
            self.status = status

    def __str__(self) -> str:
        return self.message


class InvalidArgument(TofuError, ValueError):
    """A parameter is missing, NaN, out of range or of the wrong shape (TOFU_E_INVALID_ARGUMENT)."""

    status = -1
    status_name = "TOFU_E_INVALID_ARGUMENT"


class OutOfMemory(TofuError, MemoryError):
    """The library could not allocate (TOFU_E_OUT_OF_MEMORY)."""

    status = -2
    status_name = "TOFU_E_OUT_OF_MEMORY"


class TofuIOError(TofuError, OSError):
    """A file could not be opened or read (TOFU_E_IO)."""

    status = -3
    status_name = "TOFU_E_IO"


class ParseError(TofuError, ValueError):
    """A file or a string (e.g. a device config) is malformed (TOFU_E_PARSE)."""

    status = -4
    status_name = "TOFU_E_PARSE"


class Unsupported(TofuError, NotImplementedError):
    """The optional part of the library was not built (TOFU_E_UNSUPPORTED)."""

    status = -5
    status_name = "TOFU_E_UNSUPPORTED"


class Unstable(TofuError, ArithmeticError):
    """A tick produced a non-finite state and was rolled back (TOFU_E_UNSTABLE)."""

    status = -6
    status_name = "TOFU_E_UNSTABLE"


class DeviceError(TofuError):
    """A haptic device reported a fault (TOFU_E_DEVICE)."""

    status = -7
    status_name = "TOFU_E_DEVICE"


class PluginError(TofuError):
    """A device plugin could not be found or loaded (TOFU_E_PLUGIN)."""

    status = -8
    status_name = "TOFU_E_PLUGIN"


class StateError(TofuError, RuntimeError):
    """The call is not valid in this state, e.g. a world owned by a running Runner (TOFU_E_STATE)."""

    status = -9
    status_name = "TOFU_E_STATE"


class InternalError(TofuError):
    """A fault of the library itself, a bug to report (TOFU_E_INTERNAL)."""

    status = -10
    status_name = "TOFU_E_INTERNAL"


class Cancelled(TofuError):
    """A step stopped early by ``World.cancel()`` (TOFU_E_CANCELLED); the ticks before it stay done."""

    status = -11
    status_name = "TOFU_E_CANCELLED"


class FrozenError(InvalidArgument, AttributeError):
    """An attribute of a frozen object was set, e.g. ``world.material.spring_k = 50``
    (a Material is frozen: make another with ``m.replace(spring_k=50)``)."""


class OutOfRange(InvalidArgument, IndexError):
    """An index past the end, e.g. a frame of a recording (``reader[10**6]``)."""


_BY_STATUS: Dict[int, Type[TofuError]] = {
    c.status: c
    for c in (
        InvalidArgument,
        OutOfMemory,
        TofuIOError,
        ParseError,
        Unsupported,
        Unstable,
        DeviceError,
        PluginError,
        StateError,
        InternalError,
        Cancelled,
    )
}


def _error_class(status: int) -> Type[TofuError]:
    """The exception class of a status (TofuError for a code this version does not know)."""
    return _BY_STATUS.get(status, TofuError)

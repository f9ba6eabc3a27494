"""Reading parsed TOML or JSON data strictly: typed values at named key paths, known keys only.

:class:`Fields` wraps one table (a mapping) at a key path such as ``arms.left``. Each getter
takes a key, checks its type and range and names the key path in the error; a number must be
finite (TOML and JSON both spell ``nan`` and ``inf``, and every comparison with NaN is false,
so a range check alone lets it through). :meth:`Fields.done` refuses every key no getter
asked for, so that a typo (``speed_ms``) is an error instead of a silent default. Errors are
:class:`~sas.errors.InputError` ``SOURCE: PATH: WHAT``.

Used by the scene loader (:mod:`sas.scene.reading`), and meant for any other file of settings.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from sas.errors import InputError


class Fields:
    """The table ``data`` found at key path ``path`` of the file ``source``."""

    def __init__(self, data: Any, source: str, path: str = "") -> None:
        self.source = source
        self.path = path
        if not isinstance(data, Mapping):
            raise self.error(f"must be a table, not {_kind(data)}")
        self.data: Mapping[str, Any] = data
        self._read: set[str] = set()

    def error(self, what: str, key: str | None = None) -> InputError:
        """An :class:`InputError` about ``key`` (or the table itself)."""
        where = self.key_path(key) if key is not None else self.path or "the top level"
        return InputError(f"{self.source}: {where}: {what}")

    def key_path(self, key: str) -> str:
        """The dotted path of ``key`` in the file."""
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        """Whether ``key`` is given (it counts as read)."""
        self._read.add(key)
        return key in self.data

    def table(self, key: str) -> Fields:
        """The sub-table ``key`` (empty if absent)."""
        self._read.add(key)
        return Fields(self.data.get(key, {}), self.source, self.key_path(key))

    def tables(self, key: str) -> dict[str, Fields]:
        """The named sub-tables of table ``key`` (``[areas.left]``, ``[areas.right]``)."""
        outer = self.table(key)
        outer._read.update(outer.data)
        return {
            str(name): Fields(v, self.source, outer.key_path(name))
            for name, v in outer.data.items()
        }

    def table_list(self, key: str) -> list[Fields]:
        """The array of tables ``key`` (``[[objects.tomato.parts]]``; empty if absent)."""
        value = self._value(key, [])
        if not isinstance(value, list):
            raise self.error(f"must be an array of tables, not {_kind(value)}", key)
        return [Fields(v, self.source, f"{self.key_path(key)}[{i}]") for i, v in enumerate(value)]

    def number(
        self,
        key: str,
        default: float | None = None,
        low: float = -math.inf,
        high: float = math.inf,
        low_open: bool = False,
    ) -> float:
        """A finite number in [low, high] (``low_open``: (low, high]); ``default`` if absent,
        required if ``default`` is None."""
        value = self._value(key, default)
        return self._check_number(value, self.key_path(key), low, high, low_open)

    def integer(self, key: str, default: int | None = None, low: int = 0, high: int = 2**31) -> int:
        """An integer in [low, high]."""
        value = self._value(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(f"must be an integer, not {_kind(value)}", key)
        if not low <= value <= high:
            raise self.error(f"must be between {low} and {high}, not {value}", key)
        return value

    def numbers(
        self, key: str, length: int, low: float = -math.inf, high: float = math.inf
    ) -> tuple[float, ...]:
        """A list of exactly ``length`` finite numbers in [low, high] (required)."""
        value = self._value(key, None)
        if not isinstance(value, list) or len(value) != length:
            raise self.error(f"must be a list of {length} numbers, not {_kind(value)}", key)
        return tuple(
            self._check_number(v, f"{self.key_path(key)}[{i}]", low, high, False)
            for i, v in enumerate(value)
        )

    def string(self, key: str, default: str | None = None, choices: tuple[str, ...] = ()) -> str:
        """A string, one of ``choices`` if given."""
        value = self._value(key, default)
        if not isinstance(value, str):
            raise self.error(f"must be a string, not {_kind(value)}", key)
        if choices and value not in choices:
            raise self.error(f"must be one of {', '.join(choices)}, not {value!r}", key)
        return value

    def strings(self, key: str, default: tuple[str, ...] | None = None) -> tuple[str, ...]:
        """A list of strings."""
        value = self._value(key, None if default is None else list(default))
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(f"must be a list of strings, not {_kind(value)}", key)
        return tuple(value)

    def flag(self, key: str, default: bool) -> bool:
        """``true`` or ``false``."""
        value = self._value(key, default)
        if not isinstance(value, bool):
            raise self.error(f"must be true or false, not {_kind(value)}", key)
        return value

    def done(self) -> None:
        """Refuse the keys no getter asked for, naming the known ones."""
        unknown = sorted(str(k) for k in self.data if k not in self._read)
        if unknown:
            known = ", ".join(sorted(self._read)) or "none"
            noun = "key" if len(unknown) == 1 else "keys"
            raise self.error(f"unknown {noun} {', '.join(unknown)} (known: {known})")

    def _value(self, key: str, default: Any) -> Any:
        self._read.add(key)
        if key in self.data:
            return self.data[key]
        if default is None:
            raise self.error("is missing", key)
        return default

    def _check_number(
        self, value: Any, where: str, low: float, high: float, low_open: bool
    ) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"{self.source}: {where}: must be a number, not {_kind(value)}")
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise InputError(f"{self.source}: {where}: must be a finite number, not {number}")
        if number < low or number > high or (low_open and number == low):
            bracket = "(" if low_open else "["
            raise InputError(
                f"{self.source}: {where}: must be in {bracket}{low:g}, {high:g}], not {number:g}"
            )
        return number


def _kind(value: Any) -> str:
    """How a wrong value is named in an error: its text if short, else its type."""
    text = repr(value).lower() if isinstance(value, bool) else repr(value)
    return text if len(text) <= 40 else f"a {type(value).__name__}"

"""The problem library: ``mdplab.problems.make(name, **params)`` builds a registered problem's
model, ``mdplab.problems.list()`` describes them all (docs/problems.md)."""

from __future__ import annotations

import builtins
from typing import Any

from . import _core
from ._core import InvalidArgument, Mdp


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def spec(name: str, **params: Any) -> str:
    """The problem spec ``NAME:key=value,...`` that the CLI's --problem takes."""
    if not isinstance(name, str) or not name:
        raise InvalidArgument(f"a problem name must be a non-empty string, got {name!r}")
    if not params:
        return name
    return name + ":" + ",".join(f"{k}={_text(v)}" for k, v in params.items())


def make(name: str, **params: Any) -> Mdp:
    """Builds problem ``name`` with ``params`` (e.g. ``make('recycling-robot', alpha=0.8)``).
    Unknown names or keys and bad values raise InvalidArgument (a ValueError) listing what is
    accepted. Grid problems carry their layout in ``mdplab.problems.grid(name, **params)``."""
    m, _ = _core._make_problem(spec(name, **params))
    return m


def grid(name: str, **params: Any):
    """The grid layout of a grid problem as a dict (rows, cols, cell_state, cell_kind,
    action_moves, ...), or None for a problem that is not a grid."""
    _, g = _core._make_problem(spec(name, **params))
    return g


def list() -> builtins.list:  # noqa: A001 - the name the issue asks for
    """Every registered problem: dicts with name, description and parameters (each a dict with
    name, default, description, type, choices)."""
    return _core._problem_list()


def names() -> builtins.list:
    """The names of every registered problem."""
    return [p["name"] for p in _core._problem_list()]

"""A drop-in for pymdptoolbox: ``import mdplab.mdptoolbox as mdptoolbox`` (or
``from mdplab.mdptoolbox import mdp, example``) and a pymdptoolbox script runs unchanged, with
exact, certified values. docs/python.md lists where results differ from pymdptoolbox's, and
why."""

from . import example, mdp

__all__ = ["example", "mdp"]

"""The error of a malformed problem statement, shared by every module of :mod:`aerotraj.ocp`."""

__all__ = ["ProblemError", "NotSolvedError"]


class ProblemError(ValueError):
    """The problem statement is malformed (unknown name, missing span, bad bound)."""


class NotSolvedError(ValueError):
    """A step that needs a converged solution (``verify()``) was asked of a failed solve."""

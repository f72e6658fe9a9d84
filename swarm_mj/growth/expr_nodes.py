"""The nodes of a parsed genome expression (:mod:`swarm_mj.growth.expr` builds them) and
their evaluator.

Every node has a static ``type``: ``int`` (:data:`INT`), ``bool`` (:data:`BOOL`) or
``state`` (:data:`STATE`, a port state code). A node evaluates on all agents at once
(:meth:`Node.vector`, env values are ``(N,)`` int64 arrays or ints; on an env of ints only,
one agent, it gives numpy scalars). Arithmetic is int64. Integer division and modulo are
floor operations as in Python; ``a // 0`` and ``a % 0`` are 0.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

INT, BOOL, STATE = "int", "bool", "state"


def _vfloordiv(a, b):
    a, b = np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64)
    safe = np.where(b == 0, 1, b)
    return np.where(b == 0, 0, np.floor_divide(a, safe))


def _vmod(a, b):
    a, b = np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64)
    safe = np.where(b == 0, 1, b)
    return np.where(b == 0, 0, np.mod(a, safe))


_VECTOR_OPS = {
    "+": np.add, "-": np.subtract, "*": np.multiply, "//": _vfloordiv, "%": _vmod,
    "==": np.equal, "!=": np.not_equal, "<": np.less, "<=": np.less_equal,
    ">": np.greater, ">=": np.greater_equal,
}


class Node:
    """An expression node; ``type`` is ``int``, ``bool`` or ``state``."""

    type: str

    def vector(self, env: Mapping[str, object]):
        raise NotImplementedError

    def names(self) -> set[str]:
        return set()


@dataclass
class Const(Node):
    value: int
    type: str

    def vector(self, env):
        return bool(self.value) if self.type == BOOL else self.value


@dataclass
class Var(Node):
    name: str
    type: str

    def vector(self, env):
        return env[self.name]

    def names(self):
        return {self.name}


@dataclass
class Neg(Node):
    arg: Node
    type: str = INT

    def vector(self, env):
        return np.negative(self.arg.vector(env))

    def names(self):
        return self.arg.names()


@dataclass
class Not(Node):
    arg: Node
    type: str = BOOL

    def vector(self, env):
        return np.logical_not(self.arg.vector(env))

    def names(self):
        return self.arg.names()


@dataclass
class BinOp(Node):
    op: str
    left: Node
    right: Node
    type: str

    def vector(self, env):
        return _VECTOR_OPS[self.op](self.left.vector(env), self.right.vector(env))

    def names(self):
        return self.left.names() | self.right.names()


@dataclass
class BoolOp(Node):
    op: str  # "and" | "or"
    args: list[Node]
    type: str = BOOL

    def vector(self, env):
        fn = np.logical_and if self.op == "and" else np.logical_or
        out = self.args[0].vector(env)
        for a in self.args[1:]:
            out = fn(out, a.vector(env))
        return out

    def names(self):
        return set().union(*(a.names() for a in self.args))


@dataclass
class Member(Node):
    arg: Node
    items: list[Node]
    negate: bool
    type: str = BOOL

    def vector(self, env):
        v = self.arg.vector(env)
        hit = np.zeros(np.shape(v), dtype=bool)
        for it in self.items:
            hit = np.logical_or(hit, np.equal(v, it.vector(env)))
        return np.logical_not(hit) if self.negate else hit

    def names(self):
        return self.arg.names().union(*(it.names() for it in self.items))


@dataclass
class Ternary(Node):
    cond: Node
    then: Node
    other: Node
    type: str

    def vector(self, env):
        return np.where(self.cond.vector(env), self.then.vector(env), self.other.vector(env))

    def names(self):
        return self.cond.names() | self.then.names() | self.other.names()

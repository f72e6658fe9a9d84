"""Genome expressions: a hand-written tokenizer and a recursive-descent parser.

Grammar (lowest precedence first; ``docs/genome.md`` has the user-facing version)::

    expr       := or_expr [ "if" or_expr "else" expr ]
    or_expr    := and_expr { "or" and_expr }
    and_expr   := not_expr { "and" not_expr }
    not_expr   := "not" not_expr | comparison
    comparison := sum [ CMP sum | ["not"] "in" "{" expr { "," expr } "}" ]
    sum        := term { ("+" | "-") term }
    term       := unary { ("*" | "//" | "%") unary }
    unary      := "-" unary | atom
    atom       := INTEGER | NAME | "true" | "false" | "(" expr ")"
    action     := TARGET ":=" expr        (TARGET: a port name or a gradient name)

Every expression is statically typed: ``int`` (integers, parameters, gradients), ``bool``
(comparisons, and/or/not, true/false) or ``state`` (port names and the state names
``open``, ``busy``, ``closed``). States are compared with ``==``/``!=``/``in`` only.
Integer division and modulo are floor operations as in Python; ``a // 0`` and ``a % 0`` are 0.

The parser builds the nodes of :mod:`.expr_nodes`, which evaluate on all agents at once
(:meth:`~swarm_mj.growth.expr_nodes.Node.vector`, env values are ``(N,)`` int64 arrays or
ints). No ``eval``/``exec`` is used anywhere.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from swarm_mj.errors import UserError
from swarm_mj.growth.expr_nodes import (
    BOOL,
    INT,
    STATE,
    BinOp,
    BoolOp,
    Const,
    Member,
    Neg,
    Node,
    Not,
    Ternary,
    Var,
)
from swarm_mj.growth.ports import STATE_CODES

KEYWORDS = frozenset({"if", "else", "and", "or", "not", "in", "true", "false"})
_CMP = ("==", "!=", "<=", ">=", "<", ">")
_SYMBOLS = (":=", "==", "!=", "<=", ">=", "//", "<", ">", "+", "-", "*", "%", "(", ")",
            "{", "}", ",")


class ExprError(Exception):
    """A malformed expression. ``found``/``expected`` become a :class:`UserError`."""

    def __init__(self, found: str, expected: str, column: int | None = None):
        self.found = found
        self.expected = expected
        self.column = column
        super().__init__(f"found {found}, expected {expected}")


@dataclass(frozen=True)
class Token:
    kind: str  # "int", "name", "op", "end"
    text: str
    col: int  # 1-based column


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into tokens; raises :class:`ExprError` on a stray character."""
    out: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if c.isdigit():
            j = i
            while j < n and text[j].isdigit():
                j += 1
            out.append(Token("int", text[i:j], i + 1))
            i = j
            continue
        if c.isalpha() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            out.append(Token("name", text[i:j], i + 1))
            i = j
            continue
        for sym in _SYMBOLS:
            if text.startswith(sym, i):
                out.append(Token("op", sym, i + 1))
                i += len(sym)
                break
        else:
            hint = {"=": "'==' (comparison) or ':=' (assignment)", ":": "':='",
                    "!": "'!='", "&": "'and'", "|": "'or'", "/": "'//'"}.get(
                c, "an operator, a name or an integer")
            raise ExprError(f"character {c!r} at column {i + 1}", hint, i + 1)
    out.append(Token("end", "", n + 1))
    return out


# ---------------------------------------------------------------------------------- parser

class _Parser:
    def __init__(self, text: str, types: Mapping[str, str]):
        self.toks = tokenize(text)
        self.pos = 0
        self.types = types

    @property
    def tok(self) -> Token:
        return self.toks[self.pos]

    def _describe(self, tok: Token) -> str:
        return "end of expression" if tok.kind == "end" else f"{tok.text!r} at column {tok.col}"

    def fail(self, expected: str, tok: Token | None = None):
        tok = tok or self.tok
        raise ExprError(self._describe(tok), expected, tok.col)

    def accept(self, text: str) -> bool:
        t = self.tok
        if t.kind in ("op", "name") and t.text == text:
            self.pos += 1
            return True
        return False

    def expect(self, text: str):
        if not self.accept(text):
            self.fail(f"{text!r}")

    def need(self, node: Node, typ: str, tok: Token) -> Node:
        if node.type != typ:
            raise ExprError(f"a {node.type} value at column {tok.col}", f"a {typ} value",
                            tok.col)
        return node

    def parse_expr(self) -> Node:
        start = self.tok
        then = self.parse_or()
        if self.accept("if"):
            ctok = self.tok
            cond = self.need(self.parse_or(), BOOL, ctok)
            self.expect("else")
            otok = self.tok
            other = self.parse_expr()
            if other.type != then.type:
                raise ExprError(f"a {other.type} value at column {otok.col}",
                                f"a {then.type} value like the branch at column {start.col}",
                                otok.col)
            return Ternary(cond, then, other, then.type)
        return then

    def _bool_chain(self, op: str, sub) -> Node:
        start = self.tok
        first = sub()
        args = [first]
        while self.accept(op):
            tok = self.tok
            args.append(self.need(sub(), BOOL, tok))
        if len(args) == 1:
            return first
        self.need(first, BOOL, start)
        return BoolOp(op, args)

    def parse_or(self) -> Node:
        return self._bool_chain("or", self.parse_and)

    def parse_and(self) -> Node:
        return self._bool_chain("and", self.parse_not)

    def parse_not(self) -> Node:
        if self.accept("not"):
            tok = self.tok
            return Not(self.need(self.parse_not(), BOOL, tok))
        return self.parse_comparison()

    def parse_comparison(self) -> Node:
        ltok = self.tok
        left = self.parse_sum()
        t = self.tok
        if t.kind == "op" and t.text in _CMP:
            self.pos += 1
            rtok = self.tok
            right = self.parse_sum()
            if left.type == BOOL or right.type == BOOL:
                bad = ltok if left.type == BOOL else rtok
                raise ExprError(f"a bool value at column {bad.col}", "an int or state value "
                                "(booleans are combined with and/or/not)", bad.col)
            if left.type != right.type:
                raise ExprError(f"a {right.type} value at column {rtok.col}",
                                f"a {left.type} value to compare with", rtok.col)
            if left.type == STATE and t.text not in ("==", "!="):
                raise ExprError(f"{t.text!r} at column {t.col}", "'==' or '!=' between port "
                                "states", t.col)
            nxt = self.tok
            if nxt.kind == "op" and nxt.text in _CMP:
                self.fail("no second comparison (combine comparisons with and/or)", nxt)
            return BinOp(t.text, left, right, BOOL)
        negate = False
        if t.kind == "name" and t.text == "not" and self.toks[self.pos + 1].text == "in":
            self.pos += 1
            negate = True
        if self.accept("in"):
            if left.type == BOOL:
                raise ExprError(f"a bool value at column {ltok.col}", "an int or state value",
                                ltok.col)
            self.expect("{")
            items = []
            while True:
                itok = self.tok
                item = self.parse_expr()
                if item.type != left.type:
                    raise ExprError(f"a {item.type} value at column {itok.col}",
                                    f"a {left.type} value like the left side", itok.col)
                items.append(item)
                if self.accept("}"):
                    break
                if not self.accept(","):
                    self.fail("',' or '}'")
            return Member(left, items, negate)
        if negate:
            self.fail("'in'")
        return left

    def _arith(self, ops, sub) -> Node:
        ltok = self.tok
        left = sub()
        while self.tok.kind == "op" and self.tok.text in ops:
            op = self.tok.text
            self.pos += 1
            rtok = self.tok
            right = sub()
            self.need(left, INT, ltok)
            self.need(right, INT, rtok)
            left = BinOp(op, left, right, INT)
        return left

    def parse_sum(self) -> Node:
        return self._arith(("+", "-"), self.parse_term)

    def parse_term(self) -> Node:
        return self._arith(("*", "//", "%"), self.parse_unary)

    def parse_unary(self) -> Node:
        if self.accept("-"):
            tok = self.tok
            return Neg(self.need(self.parse_unary(), INT, tok))
        return self.parse_atom()

    def parse_atom(self) -> Node:
        t = self.tok
        if t.kind == "int":
            self.pos += 1
            return Const(int(t.text), INT)
        if t.kind == "name":
            if t.text in ("true", "false"):
                self.pos += 1
                return Const(int(t.text == "true"), BOOL)
            if t.text in STATE_CODES:
                self.pos += 1
                return Const(STATE_CODES[t.text], STATE)
            if t.text in KEYWORDS:
                self.fail("a value (integer, name or '(')")
            if t.text not in self.types:
                raise ExprError(f"unknown name {t.text!r} at column {t.col}",
                                "a parameter, a gradient (e.g. x_g), a port (e.g. X_in) or a "
                                "state (open/busy/closed)", t.col)
            self.pos += 1
            return Var(t.text, self.types[t.text])
        if self.accept("("):
            inner = self.parse_expr()
            self.expect(")")
            return inner
        self.fail("a value (integer, name or '(')")

    def finish(self):
        if self.tok.kind != "end":
            self.fail("end of expression")


def parse_expression(text: str, types: Mapping[str, str], want: str | None = None) -> Node:
    """Parse ``text`` with the names in ``types`` (name -> type); check its type is ``want``."""
    p = _Parser(text, types)
    if p.tok.kind == "end":
        p.fail("an expression")
    node = p.parse_expr()
    p.finish()
    if want is not None and node.type != want:
        raise ExprError(f"a {node.type} expression", f"a {want} expression", 1)
    return node


def parse_condition(text: object, types: Mapping[str, str], src: str, where: str,
                    what: str = "a condition string") -> Node:
    """The boolean condition ``text`` of genome field ``where`` (file ``src``), parsed with the
    names in ``types``; a value that is not a string, or not a boolean expression over those
    names, is a :class:`UserError` naming ``where`` (``what`` says what a string should be)."""
    if not isinstance(text, str):
        raise UserError(src, where, f"{text!r} ({type(text).__name__})", what)
    try:
        return parse_expression(text, types, BOOL)
    except ExprError as err:
        raise UserError(src, where, f"{err.found} in {text!r}", err.expected) from None


@dataclass(frozen=True)
class Action:
    """``target := value``; ``kind`` is ``"port"`` or ``"gradient"``."""

    target: str
    kind: str
    value: Node
    text: str


def parse_action(text: str, types: Mapping[str, str], targets: Mapping[str, str]) -> Action:
    """Parse ``TARGET := expr``; ``targets`` maps assignable names to ``"port"``/``"gradient"``."""
    p = _Parser(text, types)
    t = p.tok
    if t.kind != "name" or t.text not in targets:
        p.fail("a port (e.g. X_out) or a gradient (e.g. x_g) to assign, as 'TARGET := value'")
    p.pos += 1
    p.expect(":=")
    vtok = p.tok
    if vtok.kind == "end":
        p.fail("a value after ':='")
    value = p.parse_expr()
    p.finish()
    kind = targets[t.text]
    p.need(value, STATE if kind == "port" else INT, vtok)
    if isinstance(value, Const) and value.type == STATE and value.value == STATE_CODES["busy"]:
        raise ExprError(f"'busy' at column {vtok.col}", "'open' or 'closed' (a port becomes "
                        "busy only by holding links)", vtok.col)
    return Action(t.text, kind, value, text)

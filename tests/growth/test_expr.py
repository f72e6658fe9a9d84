"""The expression language: precedence, types and semantics, without eval."""

import pytest

from swarm_mj.errors import UserError
from swarm_mj.growth.expr import (
    BOOL,
    INT,
    STATE,
    ExprError,
    parse_action,
    parse_condition,
    parse_expression,
)
from swarm_mj.growth.ports import BUSY, CLOSED, OPEN

TYPES = {"x_g": INT, "y_g": INT, "xN": INT, "X_in": STATE, "X_out": STATE}
ENV = {"x_g": 3, "y_g": -1, "xN": 5, "X_in": OPEN, "X_out": BUSY}


@pytest.mark.parametrize("text,value", [
    ("1 + 2 * 3", 7), ("(1 + 2) * 3", 9), ("-x_g + 1", -2), ("7 // 2", 3), ("-7 // 2", -4),
    ("-7 % 3", 2), ("5 // 0", 0), ("5 % 0", 0), ("x_g - 1 - 1", 1), ("x_g * 2 % 4", 2),
    ("1 if x_g > 2 else 2", 1), ("1 if x_g > 5 else 2 if x_g > 2 else 3", 2),
    ("xN - 1 if X_out == busy else 0", 4),
])
def test_int_expressions(text, value):
    node = parse_expression(text, TYPES, INT)
    assert int(node.vector(ENV)) == value


def test_expressions_on_all_agents_at_once():
    """(N,) env values give (N,) results, element by element the values worked by hand
    (floor division and modulo as in Python, 0 for a zero divisor)."""
    import numpy as np
    env = {**ENV, "x_g": np.array([7, -7, 5, 3]), "y_g": np.array([2, 2, 0, -2])}
    cases = [("x_g // y_g", [3, -4, 0, -2]), ("x_g % y_g", [1, 1, 0, -1]),
             ("x_g if y_g > 0 else xN", [7, -7, 5, 5]), ("-x_g * y_g + 1", [-13, 15, 1, 7])]
    for text, values in cases:
        assert parse_expression(text, TYPES, INT).vector(env).tolist() == values, text
    hit = parse_expression("x_g in {3, 5} or not y_g != 2", TYPES, BOOL).vector(env)
    assert hit.tolist() == [True, True, True, True]
    hit = parse_expression("x_g not in {3, 5} and X_in == open", TYPES, BOOL).vector(env)
    assert hit.tolist() == [True, True, False, False]


@pytest.mark.parametrize("text,value", [
    ("x_g >= 0 and x_g % 2 == 1", True), ("not x_g > 2", False), ("x_g in {1, 3}", True),
    ("x_g not in {1, 3}", False), ("X_in in {open, closed}", True), ("X_out != busy", False),
    ("true or false and false", True), ("(true or false) and false", False),
    ("not not true", True), ("y_g == -1", True), ("x_g in {xN - 2}", True),
])
def test_bool_expressions(text, value):
    node = parse_expression(text, TYPES, BOOL)
    assert bool(node.vector(ENV)) == value


@pytest.mark.parametrize("text,found", [
    ("", "end of expression"), ("x_g >", "end of expression"), ("x_g >= 0 and", "end"),
    ("1 +* 2", "'*'"), ("x_g == open", "state"), ("X_in < open", "'<'"),
    ("x_g and true", "int"), ("(1", "end"), ("1 2", "'2'"), ("zN", "unknown name 'zN'"),
    ("x_g in {1, open}", "state"), ("x_g in {1", "end"), ("1 if true", "end"),
    ("1 if true else open", "state"), ("x_g @ 1", "'@'"), ("true == false", "bool"),
    ("eval(1)", "unknown name 'eval'"), ("__import__", "unknown name"),
])
def test_errors(text, found):
    with pytest.raises(ExprError) as info:
        parse_expression(text, TYPES, None)
    assert found in info.value.found, info.value.found


def test_actions():
    targets = {"x_g": "gradient", "X_out": "port", "X_in": "port"}
    act = parse_action("X_out := open if x_g < xN - 1 else closed", TYPES, targets)
    assert act.kind == "port" and act.target == "X_out" and act.value.vector(ENV) == OPEN
    act = parse_action("x_g := x_g + 1", TYPES, targets)
    assert act.kind == "gradient" and act.value.vector(ENV) == 4
    for bad in ("xN := 3", "X_out = open", "X_out :=", "X_out := 1", "x_g := closed",
                "X_out := busy", "X_out := open extra"):
        with pytest.raises(ExprError):
            parse_action(bad, TYPES, targets)
    assert parse_action("X_in := X_out", TYPES, targets).value.vector(ENV) == BUSY
    assert CLOSED == 2


def test_a_genome_condition_is_parsed_or_refused_in_one_line_naming_its_field():
    """Rules, roles and closing conditions share parse_condition: the same messages."""
    assert parse_condition("x_g == 0", TYPES, "g.toml", "rule[0].when").type == BOOL
    with pytest.raises(UserError) as err:
        parse_condition(5, TYPES, "g.toml", "rule[3].when")
    assert str(err.value).startswith("g.toml: rule[3].when: found 5 (int)")
    assert "expected a condition string" in str(err.value)
    with pytest.raises(UserError) as err:
        parse_condition("x_g + 1", TYPES, "g.toml", "role[0].when")
    assert err.value.where == "role[0].when" and "in 'x_g + 1'" in str(err.value)

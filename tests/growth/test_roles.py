"""Roles: the first [[role]] whose condition holds on an agent's own state names it; bad
role tables are one-line errors."""

import numpy as np
import pytest

from swarm_mj.errors import UserError
from swarm_mj.growth import load_genome
from swarm_mj.growth.genome import compile_genome
from swarm_mj.growth.roles import NO_ROLE, assign_roles, role_code

BASE = {
    "genome": {"name": "t", "ports": ["X", "Y"]},
    "parameters": {"xN": 5, "yN": 3},
    "rule": [{"when": "x_g >= 0", "do": ["X_out := open"]}],
}


def genome(roles):
    return compile_genome({**BASE, "role": roles}, "t.toml")


def test_moving_creature_differentiates_head_and_feet_along_the_structure():
    g = load_genome("moving_creature")
    assert g.role_names == ("head", "foot")
    # body 0..4 (x_g), legs at x_g 1 and 3 of two agents each (y_g 1, 2), one free agent
    grad = np.array([[0, -1], [1, 0], [2, -1], [3, 0], [4, -1],
                     [-1, 1], [-1, 2], [-1, 1], [-1, 2], [-1, -1]])
    z = np.zeros_like(grad, dtype=np.int8)
    roles = assign_roles(g, grad, z, z)
    head, foot = role_code(g, "head"), role_code(g, "foot")
    assert roles.tolist() == [head, 0, 0, 0, 0, 0, foot, 0, foot, NO_ROLE]


def test_pushing_creature_makes_the_middle_of_the_body_its_pusher():
    g = load_genome("pushing_creature")
    assert g.role_names == ("pusher", "foot")
    grad = np.array([[0, -1], [1, 0], [2, -1], [3, 0], [4, -1],
                     [-1, 1], [-1, 2], [-1, 1], [-1, 2], [-1, -1]])
    z = np.zeros_like(grad, dtype=np.int8)
    pusher, foot = role_code(g, "pusher"), role_code(g, "foot")
    assert assign_roles(g, grad, z, z).tolist() == [0, 0, pusher, 0, 0, 0, foot, 0, foot,
                                                    NO_ROLE]
    # the middle follows the body's length: xN = 7 puts the pusher at x_g = 3
    g7 = load_genome("pushing_creature", {"xN": 7})
    grad7 = np.array([[k, -1] for k in range(7)])
    z7 = np.zeros_like(grad7, dtype=np.int8)
    assert np.flatnonzero(assign_roles(g7, grad7, z7, z7) == pusher).tolist() == [3]


def test_first_matching_role_wins():
    g = genome([{"name": "end", "when": "x_g == xN - 1 or x_g == 0"},
                {"name": "body", "when": "x_g >= 0"},
                {"name": "open", "when": "Y_out == open"},
                {"name": "body", "when": "y_g > 1"}])
    assert g.role_names == ("end", "body", "open")
    end, body, opn = 1, 2, 3
    # x_g, y_g; Y_out (column 1 of outs): open = 0, closed = 2
    grad = np.array([[0, 5], [4, 0], [2, 3], [-1, 0], [-1, 2], [-1, 1], [4, 3]])
    outs = np.array([[0, 0], [0, 0], [0, 0], [0, 0], [0, 2], [0, 2], [0, 2]], dtype=np.int8)
    ins = np.zeros_like(outs)
    assert assign_roles(g, grad, ins, outs).tolist() == [end, end, body, opn, body, NO_ROLE,
                                                         end]


def test_a_genome_without_roles_gives_no_role():
    g = compile_genome(BASE, "t.toml")
    assert g.roles == () and assign_roles(g, np.zeros((3, 2)), np.zeros((3, 2)),
                                          np.zeros((3, 2))).tolist() == [0, 0, 0]


@pytest.mark.parametrize("roles, where", [
    ({"name": "x"}, "role"),
    ([{"name": "head", "when": "x_g =="}], "role[0].when"),
    ([{"name": "head", "when": "x_g + 1"}], "role[0].when"),
    ([{"name": "2head"}], "role[0].name"),
    ([{"name": "none"}], "role[0].name"),
    ([{"name": "head", "colour": "red"}], "role[0].colour"),
    ([{"name": "head", "when": "z_g == 0"}], "role[0].when"),
    ([{"name": "head", "when": 5}], "role[0].when"),
    # role codes are int8: a 127th distinct name is refused
    ([{"name": f"r{k}"} for k in range(127)], "role[126].name"),
])
def test_bad_role_tables_name_the_key(roles, where):
    with pytest.raises(UserError) as err:
        genome(roles)
    assert err.value.where == where and "t.toml" in str(err.value)

"""Genome files: the presets are Algorithm 1, and every malformed genome is a UserError."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarm_mj.errors import UserError
from swarm_mj.growth import BUSY, CLOSED, OPEN, load_genome
from swarm_mj.growth.genome import PRESET_DIR

GOOD = """\
[genome]
name = "t"
ports = ["X", "Y"]

[parameters]
xN = 5

[initial.seed]
X_in = "closed"
X_out = "open"
x_g = 0

[[rule]]
when = "x_g >= 0"
do = ["X_out := open if x_g < xN - 1 else closed"]
"""


def write(tmp_path, text, name="g.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_presets_are_algorithm_1():
    chain = load_genome("chain")
    assert chain.name == "chain" and chain.port_names == ("X",) and chain.params == {"xN": 4}
    assert [r.when_text for r in chain.rules] == ["x_g >= 0"]
    assert [a.text for a in chain.rules[0].do] == ["X_out := open if x_g < xN - 1 else closed"]
    creature = load_genome("creature", {"xN": 7, "yN": 3})
    assert creature.port_names == ("X", "Y") and creature.params == {"xN": 7, "yN": 3}
    assert [r.when_text for r in creature.rules] == [
        "x_g >= 0", "x_g >= 0 and x_g % 2 == 1", "x_g >= 0", "y_g > 0"]
    assert [[a.text for a in r.do] for r in creature.rules] == [
        ["X_out := open if x_g < xN - 1 else closed"], ["Y_out := open", "y_g := 0"],
        ["Y_in := closed"], ["X_in := closed", "Y_out := open if y_g < yN - 1 else closed"]]
    for g in (chain, creature):
        assert g.seed_init.grad[0] == 0 and g.seed_init.in_state[0] == CLOSED
        assert g.seed_init.out_state[0] == OPEN
        assert set(g.other_init.grad) == {-1} and set(g.other_init.in_state) == {OPEN}
        assert set(g.other_init.out_state) == {CLOSED}
    assert creature.source == str(PRESET_DIR / "creature.toml")


def test_a_path_works_and_defaults_apply(tmp_path):
    g = load_genome(write(tmp_path, GOOD))
    assert g.params == {"xN": 5} and g.capacity_in == (1, 1) and g.capacity_out == (1, 1)
    assert g.seed_init.grad == (0, -1) and g.seed_init.in_state == (CLOSED, OPEN)
    assert g.other_init.out_state == (CLOSED, CLOSED)
    g2 = load_genome(write(tmp_path, GOOD.replace('ports = ["X", "Y"]',
                                                  'ports = ["X", "Y"]\ncapacity = {Y_out = 2}')))
    assert g2.capacity_out == (1, 2) and g2.capacity_in == (1, 1)


BAD_CASES = [
    # (description, text transformation, expected substrings of the message)
    ("toml syntax", lambda t: t.replace('xN = 5', 'xN = = 5'), ["line 6", "TOML"]),
    ("unknown top key", lambda t: t + "\n[extra]\na = 1\n", ["extra", "unknown key"]),
    ("unknown genome key", lambda t: t.replace('name = "t"', 'name = "t"\ncolour = 1'),
     ["genome.colour", "unknown key"]),
    ("no ports", lambda t: t.replace('ports = ["X", "Y"]', 'ports = []'), ["genome.ports"]),
    ("bad port name", lambda t: t.replace('["X", "Y"]', '["X", "Y_1"]'), ["genome.ports[1]"]),
    ("duplicate port", lambda t: t.replace('["X", "Y"]', '["X", "x"]'), ["genome.ports[1]"]),
    ("unknown port type", lambda t: t.replace('x_g = 0', 'x_g = 0\nZ_in = "open"'),
     ["initial.seed.Z_in", "unknown key"]),
    ("bad state", lambda t: t.replace('X_out = "open"', 'X_out = "half"'),
     ["initial.seed.X_out", "'half'", '"open" or "closed"']),
    ("busy initial", lambda t: t.replace('X_out = "open"', 'X_out = "busy"'),
     ["initial.seed.X_out"]),
    ("wrong type parameter", lambda t: t.replace('xN = 5', 'xN = "5"'),
     ["parameters.xN", "str", "an integer"]),
    ("bool parameter", lambda t: t.replace('xN = 5', 'xN = true'), ["parameters.xN", "bool"]),
    ("keyword parameter", lambda t: t.replace('xN = 5', 'xN = 5\nopen = 1'),
     ["parameters.open"]),
    ("bad expression", lambda t: t.replace('"x_g >= 0"', '"x_g >= "'),
     ["rule[0].when", "end of expression"]),
    ("undefined parameter", lambda t: t.replace('xN - 1', 'zN - 1'),
     ["rule[0].do[0]", "unknown name 'zN'"]),
    ("condition not bool", lambda t: t.replace('"x_g >= 0"', '"x_g + 1"'),
     ["rule[0].when", "bool"]),
    ("port set to int", lambda t: t.replace('"X_out := open if x_g < xN - 1 else closed"',
                                            '"X_out := 3"'), ["rule[0].do[0]", "state"]),
    ("gradient set to state", lambda t: t.replace('"X_out := open if x_g < xN - 1 else closed"',
                                                  '"x_g := open"'), ["rule[0].do[0]", "int"]),
    ("assign busy", lambda t: t.replace('"X_out := open if x_g < xN - 1 else closed"',
                                        '"X_out := busy"'), ["rule[0].do[0]", "busy"]),
    ("unknown target", lambda t: t.replace('"X_out := open if x_g < xN - 1 else closed"',
                                           '"Z_out := open"'), ["rule[0].do[0]", "'Z_out'"]),
    ("missing :=", lambda t: t.replace('X_out := open if', 'X_out = open if'),
     ["rule[0].do[0]", "':='"]),
    ("state ordering", lambda t: t.replace('"x_g >= 0"', '"X_in < open"'),
     ["rule[0].when", "'=='"]),
    ("stray character", lambda t: t.replace('"x_g >= 0"', '"x_g >= 0 & x_g < 3"'),
     ["rule[0].when", "'&'"]),
    ("unbalanced", lambda t: t.replace('"x_g >= 0"', '"(x_g >= 0"'), ["rule[0].when", "')'"]),
    ("do not a list", lambda t: t.replace('do = [', 'do = 3 #['), ["rule[0].do"]),
    ("unknown rule key", lambda t: t.replace('when =', 'iff = "true"\nwhen ='),
     ["rule[0].iff", "unknown key"]),
    ("capacity zero", lambda t: t.replace('ports = ["X", "Y"]', 'ports = ["X", "Y"]\ncapacity = 0'),
     ["genome.capacity", ">= 1"]),
    ("capacity unknown port", lambda t: t.replace('ports = ["X", "Y"]',
                                                  'ports = ["X", "Y"]\ncapacity = {Z = 2}'),
     ["genome.capacity.Z", "unknown port"]),
    ("chained comparison", lambda t: t.replace('"x_g >= 0"', '"0 <= x_g < 3"'),
     ["rule[0].when", "second comparison"]),
]


@pytest.mark.parametrize("what,edit,expected", BAD_CASES, ids=[c[0] for c in BAD_CASES])
def test_malformed_genome_names_file_and_key(tmp_path, what, edit, expected):
    path = write(tmp_path, edit(GOOD))
    with pytest.raises(UserError) as info:
        load_genome(path)
    msg = str(info.value)
    assert str(path) in msg, msg
    for part in expected:
        assert part in msg, (part, msg)
    assert "found" in msg and "expected" in msg
    assert len(msg.splitlines()) == 1


def test_bad_overrides_and_names():
    with pytest.raises(UserError, match=r"--param: zN: .*unknown parameter"):
        load_genome("chain", {"zN": 3})
    with pytest.raises(UserError, match=r"--param: xN: found '7' \(str\)"):
        load_genome("chain", {"xN": "7"})
    with pytest.raises(UserError, match=r"--genome: found 'blob'.*chain, comb, creature"):
        load_genome("blob")
    with pytest.raises(UserError, match="no such file"):
        load_genome("/nonexistent/genome.toml")


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "swarm_mj.cli", "grow", *args],
                          capture_output=True, text=True, timeout=60)


CLI_BAD_ARGS = [
    ["--genome", "BROKEN", "--agents", "5"],
    ["--genome", "chain", "--agents", "5", "--param", "xN7"],
    ["--genome", "chain", "--agents", "5", "--param", "yN=3"],
    ["--genome", "chain", "--agents", "zero"],
    ["--genome", "chain", "--agents", "0"],
    ["--genome", "chain", "--agents", "5", "--loss", "1.5"],
    ["--genome", "chain", "--agents", "5", "--graph", "ring"],
    ["--genome", "chain", "--agents", "5", "--cutoff", "-1"],
    ["--genome", "chain", "--agents", "5", "--seed", "-3"],
    ["--genome", "chain", "--agents", "5", "--latency", "3:1"],
    ["--genome", "nosuchpreset", "--agents", "5"],
]


def _fix(tmp_path, args):
    if args[1] == "BROKEN":
        return ["--genome", str(write(tmp_path, GOOD.replace("xN - 1", "zN - 1"))), *args[2:]]
    return args


@pytest.mark.parametrize("args", CLI_BAD_ARGS)
def test_cli_errors_are_one_line_exit_2(tmp_path, capsys, args):
    from swarm_mj.cli import main

    assert main(["grow", *_fix(tmp_path, args)]) == 2
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("swarm-mj grow: error: ") and cap.out == ""


@pytest.mark.parametrize("args", [CLI_BAD_ARGS[0], CLI_BAD_ARGS[1]])
def test_cli_errors_in_a_subprocess(tmp_path, args):
    res = run_cli(*_fix(tmp_path, args))
    assert res.returncode == 2, res
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert "Traceback" not in res.stderr and res.stdout == ""
    assert lines[0].startswith("swarm-mj grow: error: ")
    assert ("zN" in lines[0]) or ("--param" in lines[0])


EXPR_GENOME = """\
[genome]
ports = ["X", "Y"]
capacity = 2
[parameters]
a = 3
b = -2
[[rule]]
when = "x_g in {0, 2, a} or not (y_g >= b and X_in != busy)"
do = ["y_g := (x_g * a - b) // (y_g + 2) % 5", "X_out := closed if y_g % 2 == 0 else open"]
[[rule]]
when = "-x_g < a + 1 and Y_out not in {busy, closed}"
do = ["Y_in := X_out", "x_g := x_g + 1 if x_g < 4 else -1"]
[[rule]]
when = "true"
do = ["Y_out := open if X_in == open and (y_g // 0 == 0) else Y_out"]
"""


def _expr_genome(tmp_path_factory):
    path = tmp_path_factory.mktemp("g") / "expr.toml"
    path.write_text(EXPR_GENOME)
    return load_genome(path)


def test_rules_on_agents_worked_by_hand(tmp_path_factory):
    """EXPR_GENOME (a = 3, b = -2) on four agents, each rule worked by hand in order:
    floor division by a negative, division by zero, busy ports left as they are."""
    g = _expr_genome(tmp_path_factory)
    o, b, c = OPEN, BUSY, CLOSED
    #          x_g, y_g  X_in, Y_in  X_out, Y_out
    rows = [((0, 1), (o, o), (c, o)),   # rules 1, 2, 3: y_g 2 // 3 % 5 = 0, x_g + 1
            ((5, -3), (b, b), (o, c)),  # rule 1 only: y_g 17 // -1 % 5 = 3 -> X_out open
            ((2, -2), (o, o), (b, b)),  # rule 1: y_g 8 // 0 % 5 = 0; busy outs stay busy
            ((-1, 0), (c, o), (c, o))]  # rule 2 only: Y_in := X_out (closed), x_g -1 -> 0
    want = [((1, 0), (o, c), (c, o)),
            ((5, 3), (b, b), (o, c)),
            ((2, 0), (o, o), (b, b)),
            ((0, 0), (c, c), (c, o))]
    arrays = [np.array([r[k] for r in rows], dtype=dt)
              for k, dt in enumerate((np.int32, np.int8, np.int8))]
    g.apply_all(*arrays)
    got = [tuple(tuple(a[i].tolist()) for a in arrays) for i in range(len(rows))]
    assert got == want


def test_gradients_wrap_to_int32(tmp_path):
    path = write(tmp_path, GOOD.replace('do = ["X_out := open if x_g < xN - 1 else closed"]',
                                        'do = ["x_g := x_g + 1", "y_g := y_g * 65536"]'))
    g = load_genome(path)
    grad = np.array([[2**31 - 1, 2**16], [0, -(2**15)]], dtype=np.int32)
    z = np.zeros((2, 2), dtype=np.int8)
    g.apply_all(grad, z, z.copy())
    assert grad.tolist() == [[-(2**31), 0], [1, -(2**31)]]


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 30), seed=st.integers(0, 2**32 - 1),
       which=st.sampled_from(["chain", "creature", "expr"]))
def test_each_agent_reads_only_its_own_row(tmp_path_factory, n, seed, which):
    """Locality: all agents at once = each agent alone, as a one-row slice (the phenotype
    applies the genome so); busy ports never change."""
    genome = _expr_genome(tmp_path_factory) if which == "expr" else load_genome(which)
    rng = np.random.default_rng(seed)
    p = genome.n_ports
    grad = rng.integers(-1, 7, size=(n, p)).astype(np.int32)
    ins = rng.choice([OPEN, BUSY, CLOSED], size=(n, p)).astype(np.int8)
    outs = rng.choice([OPEN, BUSY, CLOSED], size=(n, p)).astype(np.int8)
    vec = (grad.copy(), ins.copy(), outs.copy())
    genome.apply_all(*vec)
    one = (grad.copy(), ins.copy(), outs.copy())
    for i in range(n):
        genome.apply_all(one[0][i][None], one[1][i][None], one[2][i][None])
    for a, b in zip(vec, one, strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(vec[1][ins == BUSY], ins[ins == BUSY])
    assert np.array_equal(vec[2][outs == BUSY], outs[outs == BUSY])

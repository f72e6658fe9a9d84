"""Bad input, a corpus: each malformed input -> the exact one line the user reads and the
exit code. One table; a new case is one row (files to write, the command line, the line,
the exit code). Plus a fuzz of every loader: whatever the bytes, a loader returns or raises
UserError, never anything else."""

import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarm_mj.cli import main
from swarm_mj.config import load_experiment, validate
from swarm_mj.errors import UserError
from swarm_mj.growth import load_genome

ROOT = Path(__file__).parents[1]

#: A valid experiment; cases replace its lines (``EXP.replace(a, b)``) or add sections.
EXP = """\
[genome]
preset = "creature"
params = { xN = 5, yN = 3 }

[world]
n_robots = 20
arena_size = [1.7, 1.8]

[medium]
cutoff = 0.432

[motion]
k_att = 0.6
"""
#: A valid genome file (a chain), for the genome cases (``GEN.replace(a, b)``).
GEN = (ROOT / "experiments" / "genomes" / "chain.toml").read_text()
EXP_G = EXP.replace('preset = "creature"\nparams = { xN = 5, yN = 3 }', 'path = "g.toml"')


def exp(a="", b="", extra=""):
    return {"exp.toml": EXP.replace(a, b) + extra}


def gen(a="", b=""):
    return {"exp.toml": EXP_G, "g.toml": GEN.replace(a, b)}


#: A valid sweep file over the experiment above.
SWEEP_FILE = """\
[sweep]
base = "exp.toml"
seeds = "0-1"
[sweep.grid]
"medium.loss" = [0.0, 0.2]
"""


def sweep(a="", b="", extra=""):
    return {"exp.toml": EXP, "s.toml": SWEEP_FILE.replace(a, b) + extra}


RUN = ["run", "exp.toml", "--quiet"]
SWEEP = ["sweep", "s.toml", "--quiet", "--workers", "1"]
S = "swarm-mj sweep: error: s.toml: "
E = "swarm-mj run: error: exp.toml: "
G = "swarm-mj run: error: {tmp}/g.toml: "  # genome paths are resolved: {tmp} = the folder

#: (id, files, argv, the exact line on stderr, exit code)
CASES = [
    # ---- experiment files
    ("unknown-section", exp(extra="[wrold]\n"), RUN,
     E + "wrold: found an unknown section, expected one of experiment, genome, world, medium, "
     "motion, recruit, faults, repair, noise, tracking, objects, locomotion, stop "
     "(did you mean 'world'?)", 2),
    ("misspelt-key", exp("n_robots = 20", "n_robot = 20"), RUN,
     E + "world.n_robot: found an unknown key, expected one of n_robots, fidelity, arena_size, "
     "walls, placement_size, obstacles, ir_range, control_period (did you mean 'n_robots'?)", 2),
    ("unknown-profile", exp(), RUN + ["--set", "experiment.profile=fast"],
     E + 'experiment.profile: found \'fast\', expected one of "" (none), settling, '
     "settling-large", 2),
    ("string-for-int", exp("n_robots = 20", 'n_robots = "20"'), RUN,
     E + "world.n_robots: found '20' (str), expected an integer", 2),
    ("zero-robots", exp("n_robots = 20", "n_robots = 0"), RUN,
     E + "world.n_robots: found 0, expected a number in [1, 100000]", 2),
    ("bad-choice", exp("n_robots = 20", 'n_robots = 20\nfidelity = "toy"'), RUN,
     E + "world.fidelity: found 'toy', expected one of planar, wheeled", 2),
    ("negative-stiffness", exp("k_att = 0.6", "k_att = -1"), RUN,
     E + "motion.k_att: found -1, expected a number >= 0.0", 2),
    ("short-pair", exp("arena_size = [1.7, 1.8]", "arena_size = [1.7]"), RUN,
     E + "world.arena_size: found [1.7] (list), expected a pair [width, height] in m", 2),
    ("float-param", exp("xN = 5", "xN = 5.5"), RUN,
     E + "genome.params.xN: found 5.5 (float), expected an integer", 2),
    ("no-genome", exp('preset = "creature"\nparams = { xN = 5, yN = 3 }', ""), RUN,
     E + "genome: found preset='', path='', expected exactly one of genome.preset and "
     "genome.path", 2),
    ("bad-obstacle", exp("n_robots = 20", 'n_robots = 20\nobstacles = [{kind = "cone"}]'), RUN,
     E + "world.obstacles[0].kind: found 'cone', expected 'box' or 'cylinder'", 2),
    ("toml-syntax", exp("[world]", "[world"), RUN,
     E.rstrip(": ") + ": found invalid TOML (Expected ']' at the end of a table declaration "
     "(at line 5, column 7)), expected a valid TOML file", 2),
    ("missing-required", exp("n_robots = 20\n", ""), RUN,
     E + "world.n_robots: found nothing, expected a value (this key is required)", 2),
    ("missing-file", {}, RUN,
     "swarm-mj run: error: exp.toml: found no such file, expected an experiment TOML file", 2),
    ("loss-above-range", exp(extra="loss = 1.5\n"), RUN,
     E + "motion.loss: found an unknown key, expected one of springs, search, k_att, L_att, "
     "k_rep, L_rep, gain, speed_max, deadband, turn_gain, search_speed, follow_distance, "
     "wait_time, follow_timeout, closing_pull, closing_make_way, cutoff_band, "
     "structure_ignores_free, structure_repulsion_only, unfold, unfold_straighten, k_bend, "
     "spring_range, contact_stop, contact_stop_drift, home", 2),
    ("removed-key", exp(extra='branch_side = "alternate"\n'), RUN,
     E + "motion.branch_side: found a key that was removed (measured no better: "
     "docs/settling.md), expected none of it", 2),
    ("set-removed-key", exp(), RUN + ["--set", "motion.recruit_cone=30"],
     E + "motion.recruit_cone: found a key that was removed (measured no better: "
     "docs/settling.md), expected none of it", 2),
    ("removed-choice", exp(extra='home = "body"\n'), RUN,
     E + "motion.home: found 'body', expected one of flock, structure, recruiters ('body' was "
     "removed, measured worse: docs/settling.md)", 2),
    ("loss-out-of-range", exp("cutoff = 0.432", "cutoff = 0.432\nloss = 1.5"), RUN,
     E + "medium.loss: found 1.5, expected a number in [0.0, 0.99]", 2),
    ("kill-from-choice", exp(extra='[faults]\nkill_from = "everyone"\n'), RUN,
     E + "faults.kill_from: found 'everyone', expected one of structure, free, any, seed", 2),
    ("kill-count-negative", exp(extra="[faults]\nkill_count = -1\n"), RUN,
     E + "faults.kill_count: found -1, expected a number in [0, 100000]", 2),
    ("repair-timeout-string", exp(extra='[repair]\ntimeout = "3s"\n'), RUN,
     E + "repair.timeout: found '3s' (str), expected a number", 2),
    ("misspelt-repair-key", exp(extra="[repair]\ntimout = 3\n"), RUN,
     E + "repair.timout: found an unknown key, expected one of timeout (did you mean "
     "'timeout'?)", 2),
    ("tracking-rate-negative", exp(extra="[tracking]\nrate = -5\n"), RUN,
     E + "tracking.rate: found -5, expected a number in [0.0, 1000.0]", 2),
    ("dropout-above-one", exp(extra="[noise]\nir_dropout = 2\n"), RUN,
     E + "noise.ir_dropout: found 2, expected a number in [0.0, 1.0]", 2),
    ("section-not-table", {"exp.toml": "stop = 3\n" + EXP}, RUN,
     E + "stop: found 3 (int), expected a table", 2),
    ("unknown-preset", exp('preset = "creature"', 'preset = "snake"'), RUN,
     E + "genome.preset: found 'snake', expected a preset (binary_tree, chain, comb, creature, "
     "footed_creature, ladder, moving_creature, pushing_creature, ring, star) or a .toml path", 2),
    ("unknown-param", exp("xN = 5, yN = 3", "xN = 5, zN = 3"), RUN,
     E + "genome.params.zN: found an unknown parameter of {root}/experiments/genomes/"
     "creature.toml, expected one of ['xN', 'yN']", 2),
    ("misspelt-param", exp("xN = 5, yN = 3", "xN = 5, yn = 3"), RUN,
     E + "genome.params.yn: found an unknown parameter of {root}/experiments/genomes/"
     "creature.toml, expected one of ['xN', 'yN'] (did you mean 'yN'?)", 2),
    # ---- configurations that cannot work
    ("cutoff-below-diameter", exp("cutoff = 0.432", "cutoff = 0.05"), RUN,
     E + "medium.cutoff: found 0.05 m, less than a robot's diameter (no two robots could "
     "ever be connected), expected a cutoff >= 0.108 m", 2),
    ("spring-below-diameter", exp("k_att = 0.6", "k_att = 0.6\nL_rep = 0.01"), RUN,
     E + "motion.L_rep: found 0.01 m, less than a robot's diameter, expected a spring rest "
     "length >= 0.108 m", 2),
    ("target-larger-than-flock", exp("xN = 5", "xN = 40"), RUN,
     E + "world.n_robots: found 20 robots for a target structure of 80, expected at least 80 "
     "robots", 2),
    # ---- genome files
    ("genome-file-missing", {"exp.toml": EXP_G}, RUN,
     "swarm-mj run: error: {tmp}/g.toml: found no such file, expected a genome .toml file", 2),
    ("genome-toml-syntax", gen("[parameters]", "[parameters"), RUN,
     G + "line 10: found a TOML syntax error (Expected ']' at the end of a table declaration), "
     "expected valid TOML", 2),
    ("genome-no-table", gen("[genome]", "[genom]"), RUN,
     G + "genom: found an unknown key, expected one of ['genome', 'initial', 'parameters', "
     "'role', 'rule'] (did you mean 'genome'?)", 2),
    ("genome-empty-ports", gen('ports = ["X"]', "ports = []"), RUN,
     G + 'genome.ports: found [] (list), expected a non-empty list like ["X", "Y"]', 2),
    ("genome-bad-condition", gen('when = "x_g >= 0"', 'when = "x_g >=> 0"'), RUN,
     G + "rule[0].when: found '>' at column 7 in 'x_g >=> 0', expected a value (integer, name "
     "or '(')", 2),
    ("genome-misspelt-port", gen('X_in = "closed"', 'X_inn = "closed"'), RUN,
     G + "initial.seed.X_inn: found an unknown key, expected a port or gradient of ports "
     "['X'], e.g. X_in or x_g (did you mean 'X_in'?)", 2),
    ("genome-bad-state", gen('X_out = "open"', 'X_out = "ajar"'), RUN,
     G + "initial.seed.X_out: found 'ajar' (str), expected \"open\" or \"closed\"", 2),
    # ---- --set
    ("set-no-equals", exp(), RUN + ["--set", "motion.k_att"],
     "swarm-mj run: error: --set: found 'motion.k_att', expected key=value, e.g. "
     "motion.k_att=0.5", 2),
    ("set-no-section", exp(), RUN + ["--set", "k_att=1"],
     "swarm-mj run: error: --set: found 'k_att', expected a dotted key section.key, e.g. "
     "world.n_robots", 2),
    ("set-misspelt", exp(), RUN + ["--set", "motion.katt=1"],
     E + "motion.katt: found an unknown key, expected one of springs, search, k_att, L_att, "
     "k_rep, L_rep, gain, speed_max, deadband, turn_gain, search_speed, follow_distance, "
     "wait_time, follow_timeout, closing_pull, closing_make_way, cutoff_band, "
     "structure_ignores_free, structure_repulsion_only, unfold, unfold_straighten, k_bend, "
     "spring_range, contact_stop, contact_stop_drift, home "
     "(did you mean 'k_att'?)", 2),
    ("straighten-without-unfold", exp(), RUN + ["--set", "motion.unfold_straighten=150"],
     E + "motion.unfold_straighten: found 150 with motion.unfold = false and motion.k_bend = "
     "0, expected motion.unfold = true and motion.k_bend > 0 (or unfold_straighten = 0)", 2),
    ("moved-key", exp(extra='recruit_order = "outward"\n'), RUN,
     E + "motion.recruit_order: found a key that moved, expected recruit.order (swarm-mj "
     "migrate FILE.toml rewrites the file)", 2),
    ("set-moved-key", exp(), RUN + ["--set", "motion.call_drift=0.1"],
     E + "motion.call_drift: found a key that moved, expected recruit.call_drift (swarm-mj "
     "migrate FILE.toml rewrites the file)", 2),
    # ---- keys set where they do nothing (each key's needs, swarm_mj/config/sections)
    ("drift-stop-without-contact-stop", exp(), RUN + ["--set", "motion.contact_stop_drift=false"],
     E + "motion.contact_stop_drift: found false with motion.contact_stop = 0, expected "
     "motion.contact_stop > 0 (or contact_stop_drift = true)", 2),
    ("wait-in-beta", exp(), RUN + ["--set", "motion.wait_time=5"],
     E + "motion.wait_time: found 5 with motion.search = \"beta\", expected motion.search = "
     "\"alpha\" (or wait_time = 3)", 2),
    ("make-way-without-loops", exp(), RUN + ["--set", "motion.closing_make_way=0.3"],
     E + "motion.closing_make_way: found 0.3 with the genome 'creature', which closes no "
     "loop, expected a genome with closing ports (closing = {{...}}), or closing_make_way = "
     "0.0", 2),
    ("travel-without-goal", exp(), RUN + ["--set", "locomotion.speed=0.1"],
     E + "locomotion.speed: found 0.1 with locomotion.goal = [], expected locomotion.goal set "
     "(or speed = 0.05)", 2),
    ("carry-steering-the-goal", exp(), RUN + ["--set", "locomotion.goal=[1.0, 0.0]",
                                              "--set", "locomotion.carry=0.2"],
     E + "locomotion.carry: found 0.2 with locomotion.goal = [1, 0] and locomotion.steer = "
     "\"goal\", expected locomotion.goal set and locomotion.steer = \"object\" (or carry = "
     "0)", 2),
    ("set-bad-value", exp(), RUN + ["--set", "world.n_robots=many"],
     E + "world.n_robots: found 'many' (str), expected an integer", 2),
    ("set-through-value", exp(), RUN + ["--set", "world.n_robots.x=3"],
     "swarm-mj run: error: --set: world.n_robots.x: found a path through a non-table, "
     "expected a key", 2),
    # ---- command-line arguments
    ("negative-seed", exp(), RUN + ["--seed", "-1"],
     "swarm-mj run: error: --seed: found -1, expected a non-negative integer", 2),
    ("seed-not-int", exp(), RUN + ["--seed", "one"],
     "swarm-mj run: error: argument --seed: invalid int value: 'one' (see 'swarm-mj run "
     "--help')", 2),
    ("bad-fidelity", exp(), RUN + ["--fidelity", "toy"],
     "swarm-mj run: error: argument --fidelity: invalid choice: 'toy' (choose from 'planar', "
     "'wheeled') (see 'swarm-mj run --help')", 2),
    ("unknown-command", {}, ["fly"],
     "swarm-mj: error: argument command: invalid choice: 'fly' (choose from 'grow', 'model', "
     "'run', 'sweep', 'report', 'bench', 'fingerprint', 'view', 'migrate', 'tune') (see "
     "'swarm-mj --help')", 2),
    # ---- sweep files and sweep arguments
    ("sweep-misspelt-key", sweep('seeds = "0-1"', 'seedz = "0-1"'), SWEEP,
     S + "sweep.seedz: found an unknown key, expected one of name, description, base, seeds, "
     "grid, zip, zip_labels, set (did you mean 'seeds'?)", 2),
    ("sweep-removed-key", sweep('"medium.loss" = [0.0, 0.2]',
                                '"motion.branch_side" = ["away", "alternate"]'), SWEEP,
     S + "sweep.grid: found the key 'motion.branch_side', which was removed (measured no "
     "better: docs/settling.md), expected none of it", 2),
    ("sweep-moved-key", sweep('"medium.loss" = [0.0, 0.2]', '"motion.call_drift" = [0.0, 0.1]'),
     SWEEP, S + "sweep.grid: found the key 'motion.call_drift', which moved, expected "
     "recruit.call_drift (swarm-mj migrate FILE.toml rewrites the file)", 2),
    ("sweep-no-base", sweep('base = "exp.toml"', ""), SWEEP,
     S + "sweep.base: found nothing, expected an experiment file (or a list of them)", 2),
    ("sweep-missing-base", sweep('"exp.toml"', '"nope.toml"'), SWEEP,
     S + "sweep.base: found 'nope.toml' (no such file), expected an experiment file, relative "
     "to the sweep file", 2),
    ("sweep-misspelt-grid-key", sweep('"medium.loss"', '"medium.los"'), SWEEP,
     S + "sweep.grid: found the key 'medium.los', expected a dotted experiment key like "
     "medium.loss or genome.params.xN (did you mean 'medium.loss'?)", 2),
    ("sweep-value-out-of-range", sweep("[0.0, 0.2]", "[0.0, 7]"), SWEEP,
     S + "point 1 (medium.loss=7): medium.loss: found 7, expected a number in [0.0, 0.99]", 2),
    ("sweep-empty-list", sweep("[0.0, 0.2]", "[]"), SWEEP,
     S + "sweep.grid.'medium.loss': found [], expected a non-empty list of values", 2),
    ("sweep-key-in-wrong-section", sweep(extra='[sweep.zip]\n"world.cutoff" = [0.4]\n'),
     SWEEP, S + "sweep.zip: found the key 'world.cutoff', expected a dotted experiment key "
     "like medium.loss or genome.params.xN (did you mean 'medium.cutoff'?)", 2),
    ("sweep-zip-lengths", sweep(extra='[sweep.zip]\n"world.n_robots" = [12, 20]\n'
                                      '"medium.cutoff" = [0.4]\n'), SWEEP,
     S + "sweep.zip: found lists of lengths world.n_robots: 2, medium.cutoff: 1, expected "
     "lists of one length", 2),
    ("sweep-set-grid-key", sweep(), SWEEP + ["--set", "medium.loss=0.3"],
     "swarm-mj sweep: error: --set: found 'medium.loss=0.3', expected a key that s.toml does "
     "not vary", 2),
    ("sweep-bad-seeds", sweep(), SWEEP + ["--seeds", "9-3"],
     "swarm-mj sweep: error: --seeds: found '9-3', expected seeds like 0-19 or 0,4,7-9", 2),
    ("sweep-zero-workers", sweep(), SWEEP + ["--workers", "0"],
     "swarm-mj sweep: error: --workers: found 0, expected an integer >= 1", 2),
    ("report-no-results", {}, ["report", "."],
     "swarm-mj report: error: .: found no sweep.json, expected a sweep output folder (made by "
     "swarm-mj sweep)", 2),
]


@pytest.mark.parametrize("files, argv, line, code", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_each_bad_input_gets_its_one_line_and_exit_code(files, argv, line, code, tmp_path,
                                                         monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    try:
        rc = main(list(argv))
    except SystemExit as stop:  # argparse
        rc = stop.code
    err = capsys.readouterr().err
    assert err.strip().splitlines() == [line.format(tmp=tmp_path.resolve(), root=ROOT.resolve())]
    assert rc == code


def test_the_corpus_is_big_enough_and_ids_are_unique():
    assert len(CASES) >= 30
    assert len({c[0] for c in CASES}) == len(CASES)


def test_every_shipped_experiment_is_accepted():
    for path in sorted((ROOT / "experiments").rglob("*.toml")):
        if {"genomes", "sweeps", "studies"} & set(path.parts):
            continue
        load_experiment(path)


# ---------------------------------------------------------------------- fuzz of the loaders

FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True)
    | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                  max_size=4),
    max_leaves=12,
)
_known = st.sampled_from(["experiment", "genome", "world", "medium", "motion", "faults",
                          "repair", "noise", "tracking", "stop"])


@FUZZ
@given(data=st.dictionaries(_known | st.text(max_size=8),
                            st.dictionaries(st.text(max_size=10), _values, max_size=4)
                            | _values, max_size=5))
def test_fuzz_experiment_validation_never_crashes(data):
    try:
        validate(data, "fuzz.toml")
    except UserError as err:
        assert "\n" not in str(err)


@FUZZ
@given(text=st.text(max_size=300))
def test_fuzz_experiment_files_never_crash(text, tmp_path):
    path = tmp_path / "fuzz.toml"
    path.write_text(EXP[: len(EXP) // 2] + text, encoding="utf-8")
    try:
        load_experiment(path)
    except UserError as err:
        assert "\n" not in str(err)


def _mutations():
    lines = GEN.splitlines()
    return st.tuples(st.integers(0, len(lines) - 1), st.text(max_size=40)).map(
        lambda iv: "\n".join(lines[: iv[0]] + [iv[1]] + lines[iv[0] + 1:]))


@FUZZ
@given(text=_mutations() | st.text(max_size=200))
def test_fuzz_genome_files_never_crash(text, tmp_path):
    path = tmp_path / "g.toml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        load_genome(str(path))
    except UserError as err:
        assert "\n" not in str(err)


@FUZZ
@given(params=st.dictionaries(st.sampled_from(["xN", "yN", "zN", "x"]), _values, max_size=3))
def test_fuzz_genome_parameters_never_crash(params):
    try:
        load_genome("creature", params)
    except UserError as err:
        assert "\n" not in str(err)


def test_toml_is_what_the_fuzz_feeds():  # the fuzz's base text is valid on its own
    assert tomllib.loads(EXP)["world"]["n_robots"] == 20


def test_a_key_with_a_line_break_still_gives_one_line():
    """A key (or value) holding control characters is shown escaped: the message stays one
    line (found by the fuzz above: an unknown section named 'wo<newline>rld')."""
    with pytest.raises(UserError) as err:
        validate({"wo\nrld": {}}, "f.toml")
    assert str(err.value).startswith("f.toml: wo\\nrld: found an unknown section")
    assert "\n" not in str(err.value)

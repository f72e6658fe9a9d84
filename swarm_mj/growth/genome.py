"""Genomes: loading and validating genome TOML files.

A genome (format in ``docs/genome.md``) names P port types, integer parameters, the initial
state of the seed and of every other agent, and an ordered list of ``when -> do`` rules.
:func:`load_genome` reads a preset or a file and :func:`compile_genome` validates it into a
:class:`~swarm_mj.growth.compiled_genome.Genome`; applying the rules to agents (its two
evaluators) is in :mod:`.compiled_genome`.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from pathlib import Path

from swarm_mj.errors import UserError, did_you_mean
from swarm_mj.growth.closing import parse_closing
from swarm_mj.growth.compiled_genome import AgentInit, Genome, Rule
from swarm_mj.growth.expr import KEYWORDS, ExprError, parse_action, parse_condition
from swarm_mj.growth.expr_nodes import INT, STATE
from swarm_mj.growth.ports import (
    CLOSED,
    OPEN,
    STATE_CODES,
    STATE_NAMES,
    UNDEFINED,
    gradient_name,
    port_names,
)
from swarm_mj.growth.roles import parse_roles

#: Where the preset genomes live (``experiments/genomes/NAME.toml``).
PRESET_DIR = Path(__file__).resolve().parents[2] / "experiments" / "genomes"
_PORT_RE = re.compile(r"^[A-Za-z][A-Za-z0-9]*$")
_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
_TOP_KEYS = {"genome", "parameters", "initial", "rule", "role"}
_GENOME_KEYS = {"name", "ports", "capacity", "description", "closing"}
_RULE_KEYS = {"when", "do", "note"}


# ---------------------------------------------------------------------- loading

def resolve_genome_path(name_or_path: str | Path) -> Path:
    """A preset name (``chain``, ``creature``) or a path -> the genome file's path."""
    text = str(name_or_path)
    if _NAME_RE.match(text) and not text.endswith(".toml"):
        path = PRESET_DIR / f"{text}.toml"
        if path.is_file():
            return path
        presets = sorted(p.stem for p in PRESET_DIR.glob("*.toml"))
        raise UserError("--genome", "", repr(text),
                        f"a preset ({', '.join(presets) or 'none found'}) or a .toml path")
    path = Path(text)
    if not path.is_file():
        raise UserError(text, "", "no such file", "a genome .toml file")
    return path


def _type_name(v: object) -> str:
    return type(v).__name__


def _fmt(v: object) -> str:
    return f"{v!r} ({_type_name(v)})"


def _check_int(v: object, src: str, where: str, what: str = "an integer") -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise UserError(src, where, _fmt(v), what)
    return v


def _check_table(v: object, src: str, where: str) -> dict:
    if not isinstance(v, dict):
        raise UserError(src, where, _fmt(v), "a table")
    return v


def _check_keys(table: Mapping, allowed: set[str], src: str, where: str) -> None:
    for key in table:
        if key not in allowed:
            path = f"{where}.{key}" if where else key
            raise UserError(src, path, "an unknown key",
                            f"one of {sorted(allowed)}{did_you_mean(key, sorted(allowed))}")


def load_genome(name_or_path: str | Path, overrides: Mapping[str, object] | None = None
                ) -> Genome:
    """Read, validate and compile a genome.

    Args:
        name_or_path: a preset name (``experiments/genomes/NAME.toml``) or a file path.
        overrides: parameter values replacing the file's ``[parameters]`` (e.g. from
            ``--param xN=7``); every name must be a parameter of the genome, every value an int.

    Raises:
        UserError: naming the file (or ``--param``), the key or line, what was found and
            what was expected.
    """
    path = resolve_genome_path(name_or_path)
    src = str(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise UserError(src, "", "bytes that are not UTF-8", "a UTF-8 TOML file") from None
    except tomllib.TOMLDecodeError as err:
        msg = str(err)
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        where = f"line {m.group(1)}" if m else ""
        found = re.sub(r"\s*\(at line.*\)$", "", msg) or "invalid TOML"
        raise UserError(src, where, f"a TOML syntax error ({found})", "valid TOML") from None
    return compile_genome(data, src, overrides)


def compile_genome(data: Mapping, src: str, overrides: Mapping[str, object] | None = None
                   ) -> Genome:
    """Validate the parsed TOML ``data`` of file ``src`` into a :class:`Genome`."""
    _check_keys(data, _TOP_KEYS, src, "")
    if "genome" not in data:
        raise UserError(src, "genome", "no [genome] table", "a [genome] table with name, ports")
    gtab = _check_table(data["genome"], src, "genome")
    _check_keys(gtab, _GENOME_KEYS, src, "genome")
    name = gtab.get("name", Path(src).stem)
    if not isinstance(name, str) or not name:
        raise UserError(src, "genome.name", _fmt(name), "a non-empty string")
    if "description" in gtab and not isinstance(gtab["description"], str):
        raise UserError(src, "genome.description", _fmt(gtab["description"]), "a string")
    ports = gtab.get("ports")
    if not isinstance(ports, list) or not ports:
        raise UserError(src, "genome.ports", _fmt(ports), 'a non-empty list like ["X", "Y"]')
    seen: set[str] = set()
    for k, p in enumerate(ports):
        if not isinstance(p, str) or not _PORT_RE.match(p):
            raise UserError(src, f"genome.ports[{k}]", _fmt(p),
                            "a port type name made of letters and digits, e.g. \"X\"")
        if gradient_name(p) in seen or p in KEYWORDS or p.lower() in STATE_CODES:
            raise UserError(src, f"genome.ports[{k}]", repr(p),
                            "a port type name not used before (case-insensitively)")
        seen.add(gradient_name(p))
    ports = tuple(ports)
    pn = len(ports)

    # capacity: an int for all ports, or a table {X = 2, Y_out = 3}
    cap_in, cap_out = [1] * pn, [1] * pn
    cap = gtab.get("capacity", 1)
    if isinstance(cap, dict):
        for key, v in cap.items():
            where = f"genome.capacity.{key}"
            v = _check_int(v, src, where, "an integer >= 1")
            if v < 1:
                raise UserError(src, where, _fmt(v), "an integer >= 1")
            hit = False
            for k, t in enumerate(ports):
                pin, pout = port_names(t)
                if key in (t, pin):
                    cap_in[k] = v
                    hit = True
                if key in (t, pout):
                    cap_out[k] = v
                    hit = True
            if not hit:
                raise UserError(src, where, "an unknown port",
                                f"a port type or port of {list(ports)}")
    else:
        v = _check_int(cap, src, "genome.capacity", "an integer >= 1 or a table")
        if v < 1:
            raise UserError(src, "genome.capacity", _fmt(v), "an integer >= 1")
        cap_in, cap_out = [v] * pn, [v] * pn

    # names
    types: dict[str, str] = {}
    targets: dict[str, str] = {}
    for t in ports:
        types[gradient_name(t)] = INT
        targets[gradient_name(t)] = "gradient"
        for pname in port_names(t):
            types[pname] = STATE
            targets[pname] = "port"

    # parameters
    ptab = _check_table(data.get("parameters", {}), src, "parameters")
    params: dict[str, int] = {}
    for key, v in ptab.items():
        where = f"parameters.{key}"
        if not _NAME_RE.match(key) or key in KEYWORDS or key in STATE_CODES or key in types:
            raise UserError(src, where, repr(key), "a parameter name that is not a keyword, "
                            "state, port or gradient name")
        params[key] = _check_int(v, src, where)
    for key, v in (overrides or {}).items():
        if key not in params:
            raise UserError("--param", key, f"an unknown parameter of {src}",
                            f"one of {sorted(params)}{did_you_mean(key, sorted(params))}"
                            if params else "no --param (the genome has no parameters)")
        params[key] = _check_int(v, "--param", key)
    for key in params:
        types[key] = INT
    closing = parse_closing(gtab.get("closing"), ports, types, src, params)

    # initial states
    itab = _check_table(data.get("initial", {}), src, "initial")
    _check_keys(itab, {"seed", "other"}, src, "initial")
    other_defaults = {"grad": [UNDEFINED] * pn, "in": [OPEN] * pn, "out": [CLOSED] * pn}
    other = _initial(itab.get("other", {}), other_defaults, ports, src, "initial.other")
    # unspecified keys of the seed take the (resolved) values of the other agents
    seed_defaults = {"grad": list(other.grad), "in": list(other.in_state),
                     "out": list(other.out_state)}
    seed = _initial(itab.get("seed", {}), seed_defaults, ports, src, "initial.seed")

    # rules
    rules_data = data.get("rule", [])
    if not isinstance(rules_data, list):
        raise UserError(src, "rule", _fmt(rules_data), "an array of tables [[rule]]")
    rules = []
    for r, rd in enumerate(rules_data):
        where = f"rule[{r}]"
        rd = _check_table(rd, src, where)
        _check_keys(rd, _RULE_KEYS, src, where)
        when = rd.get("when", "true")
        cond = parse_condition(when, types, src, f"{where}.when")
        do = rd.get("do")
        if isinstance(do, str):
            do = [do]
        if not isinstance(do, list) or not do:
            raise UserError(src, f"{where}.do", _fmt(do),
                            'a list of actions like ["X_out := open"]')
        actions = []
        for a, text in enumerate(do):
            awhere = f"{where}.do[{a}]"
            if not isinstance(text, str):
                raise UserError(src, awhere, _fmt(text), "an action string 'TARGET := value'")
            try:
                actions.append(parse_action(text, types, targets))
            except ExprError as err:
                raise UserError(src, awhere, f"{err.found} in {text!r}", err.expected) from None
        if "note" in rd and not isinstance(rd["note"], str):
            raise UserError(src, f"{where}.note", _fmt(rd["note"]), "a string")
        rules.append(Rule(cond, tuple(actions), when, where))
    roles, role_names = parse_roles(data.get("role"), types, src)
    return Genome(name=name, source=src, port_names=ports, params=params,
                  capacity_in=tuple(cap_in), capacity_out=tuple(cap_out),
                  seed_init=seed, other_init=other, rules=tuple(rules), closing=closing,
                  roles=roles, role_names=role_names)


def _initial(tab: object, defaults: dict, ports: tuple[str, ...], src: str, where: str
             ) -> AgentInit:
    tab = _check_table(tab, src, where)
    grad, ins, outs = list(defaults["grad"]), list(defaults["in"]), list(defaults["out"])
    index = {}
    for k, t in enumerate(ports):
        pin, pout = port_names(t)
        index[gradient_name(t)] = (grad, k)
        index[pin] = (ins, k)
        index[pout] = (outs, k)
    for key, v in tab.items():
        kw = f"{where}.{key}"
        if key not in index:
            raise UserError(src, kw, "an unknown key",
                            f"a port or gradient of ports {list(ports)}, e.g. "
                            f"{port_names(ports[0])[0]} or {gradient_name(ports[0])}"
                            f"{did_you_mean(key, sorted(index))}")
        lst, k = index[key]
        if lst is grad:
            grad[k] = _check_int(v, src, kw)
        else:
            if v not in ("open", "closed"):
                raise UserError(src, kw, _fmt(v), '"open" or "closed"')
            lst[k] = STATE_CODES[v]
    return AgentInit(tuple(grad), tuple(ins), tuple(outs))


__all__ = ["Genome", "AgentInit", "Rule", "load_genome", "compile_genome", "PRESET_DIR",
           "STATE_NAMES"]

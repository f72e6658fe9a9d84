"""Errors a user can fix: bad configs, genomes and arguments.

Every such error is reported by the CLI as one line and exit code 2, never a traceback:

    swarm-mj: error: experiments/x.toml: key 'motion.k_att': found -1 (str), expected a number >= 0
"""

from __future__ import annotations


class UserError(Exception):
    """An input the user can fix. ``str(err)`` is the one line the CLI prints.

    Args:
        source: the file (or argument name, e.g. ``--param``) the problem is in.
        where: the key path (``motion.k_att``) or ``line 12`` inside ``source``; may be "".
        found: what was found, already formatted for the message.
        expected: what was expected instead.
    """

    def __init__(self, source: str, where: str, found: str, expected: str):
        self.source = source
        self.where = where
        self.found = found
        self.expected = expected
        loc = f"{source}: {where}" if where else source
        text = f"{loc}: found {found}, expected {expected}"
        # one line, whatever the input held: control characters are shown escaped
        super().__init__("".join(c if c.isprintable() else repr(c)[1:-1] for c in text))


class RunError(Exception):
    """A run that went wrong at run time (physics blow-up, killed worker).

    The CLI prints it as one line with exit code 1; results written so far are kept.
    """


def did_you_mean(word: str, choices) -> str:
    """``" (did you mean 'k_att'?)"`` for the closest of ``choices`` to a misspelt ``word``,
    or ``""`` when none is close (difflib's ratio >= 0.6, ignoring case)."""
    import difflib

    by_lower = {str(c).lower(): str(c) for c in choices}  # case does not count
    close = difflib.get_close_matches(str(word).lower(), list(by_lower), n=1)
    return f" (did you mean {by_lower[close[0]]!r}?)" if close else ""


def check_known_keys(source: str, key: str, table: dict, allowed, expected: str = "") -> None:
    """Refuse a key of ``table`` (the table at ``key``) that is not in ``allowed``: the
    first unknown key in sorted order is named, and ``expected`` is said (default: "one of"
    the allowed keys, sorted)."""
    extra = set(table) - set(allowed)
    if extra:
        raise UserError(source, f"{key}.{sorted(extra)[0]}", "an unknown key",
                        expected or "one of " + ", ".join(sorted(allowed)))

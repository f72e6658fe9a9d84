"""``swarm-mj fingerprint`` compares each case with the golden and fails on a difference."""

import argparse
import json

import swarm_mj.commands.fingerprint as fingerprint

CASE = "fig5h_chain9-planar-seed0"


def _run(capsys, golden_path=None, monkeypatch=None):
    if golden_path is not None:
        monkeypatch.setattr(fingerprint, "GOLDEN", golden_path)
    rc = fingerprint.main(argparse.Namespace(workers=1, only=CASE))
    return rc, capsys.readouterr().out.splitlines()


def test_the_shipped_golden_says_same(capsys):
    rc, lines = _run(capsys)
    assert rc == 0
    assert lines[0].startswith(CASE) and lines[0].endswith("  same")
    assert lines[-1].endswith("1 of 1 the same as the golden")


def test_a_changed_hash_says_differs_and_fails(capsys, tmp_path, monkeypatch):
    golden = json.loads(fingerprint.GOLDEN.read_text())
    golden["cases"] = [[n, t, p, "0" * 64 if n == CASE else h] for n, t, p, h in golden["cases"]]
    path = tmp_path / "fingerprint.json"
    path.write_text(json.dumps(golden))
    rc, lines = _run(capsys, path, monkeypatch)
    assert rc == 1 and lines[0].endswith("  DIFFERS")
    assert lines[-1].endswith("0 of 1 the same as the golden")


def test_without_a_golden_it_only_prints(capsys, tmp_path, monkeypatch):
    rc, lines = _run(capsys, tmp_path / "none.json", monkeypatch)
    assert rc == 0 and lines[0].endswith("  -")
    assert lines[-1].endswith("no tests/golden/fingerprint.json to compare with")

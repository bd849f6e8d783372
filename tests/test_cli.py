"""The command line as a whole: every complaint is one line with exit status 2."""

from __future__ import annotations

import pytest

from aquarium.cli import main


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["nope"], "invalid choice: 'nope'"),
        (["render"], "required: --out"),
        (["render", "--out", "x.png", "--bogus"], "unrecognized arguments: --bogus"),
        (["segment"], "required: POSES.csv, --out"),
        (["swim", "--fps", "5", "--out", "x.csv"], "--fps: must be between 10 and 240, got 5"),
    ],
)
def test_mistakes_are_one_line_with_exit_2(argv, expected, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as info:
        code = main(argv)
        raise SystemExit(code)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert expected in err
    assert err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for name in ("render", "model", "swim", "segment", "synth"):
        assert name in out

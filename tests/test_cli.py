"""The `saltpipe` command's frame (saltpipe.cli): its commands are importable modules with
the interface the frame calls, and the entry point is declared."""
import importlib
import tomllib
from pathlib import Path

import pytest

from saltpipe import __version__, cli

ROOT = Path(__file__).resolve().parents[1]


def test_entry_point_is_declared():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts["saltpipe"] == "saltpipe.cli:main"


@pytest.mark.parametrize("name", sorted(cli.COMMANDS))
def test_every_command_has_its_module(name):
    module = importlib.import_module(cli.COMMANDS[name][0], "saltpipe")
    assert callable(module.add_arguments) and callable(module.run)


def test_version_and_no_command(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"saltpipe {__version__}"
    assert cli.main([]) == 2


def test_unknown_command_is_refused(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["no-such-command"])
    assert stop.value.code == 2
    assert "invalid choice" in capsys.readouterr().err

"""A corpus of broken scenario files: each names, in its first line, the dotted path(s) at fault.

``# expect: sensor.pcc`` (or several, comma-separated) must appear among the paths of the
problems the API reports, and the command must exit 2 naming it, with no traceback.
"""

from __future__ import annotations

import pytest

import swarmsearch as ss
from conftest import BAD_SCENARIOS, cli
from swarmsearch.cli import main

CASES = sorted(BAD_SCENARIOS.glob("*.toml"))


def expected_paths(path) -> list[str]:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# expect:"), f"{path.name}: first line must be '# expect: <dotted.path>'"
    return [p.strip() for p in first.removeprefix("# expect:").split(",") if p.strip()]


def test_the_corpus_is_there():
    assert len(CASES) >= 8


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_api_reports_the_expected_paths(path):
    with pytest.raises(ss.ScenarioError) as err:
        ss.scenarios.load(path).validate()
    reported = err.value.paths()
    for wanted in expected_paths(path):
        assert any(wanted in p for p in reported), f"{wanted} not among {reported}"
        assert wanted in str(err.value)


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_run_refuses_before_running(path):
    with pytest.raises(ss.ScenarioError):
        ss.run(path, replications=1)


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_command_exits_2_without_traceback(path):
    done = cli("run", str(path), "-n", "1", "--json")
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stdout == ""
    for wanted in expected_paths(path):
        assert wanted in done.stderr


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_validate_lists_the_problems(path, capsys):
    assert main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    for wanted in expected_paths(path):
        assert wanted in captured.err


def test_two_problems_are_both_listed():
    path = BAD_SCENARIOS / "two_problems.toml"
    with pytest.raises(ss.ScenarioError) as err:
        ss.scenarios.load(path).validate()
    assert len(err.value.problems) >= 2
    lines = str(err.value).splitlines()
    assert any("sensor.pcc" in line for line in lines)
    assert any("lane.zones" in line for line in lines)
    assert not any("sensor.pcc" in line and "lane.zones" in line for line in lines)

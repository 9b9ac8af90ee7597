"""One root for user errors (issue 12): every class a user can trigger derives from UserError,
and the CLI reports any of them, from any command, as one line with exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from asildrive.cli import app
from asildrive.control.registry import UnknownStrategyError
from asildrive.control.rl_strategies import PolicyPathError
from asildrive.errors import UserError
from asildrive.knowledge.expr import ConditionError
from asildrive.knowledge.rules import RuleBaseError
from asildrive.perception.factory import PerceptionModeError
from asildrive.perception.sensor.detector import DetectorError
from asildrive.refinement.errors import AnswerError, ProviderError, RefineError
from asildrive.refinement.summary import SummaryError
from asildrive.replay.run import ReplayError
from asildrive.rl.rewards.version import RewardVersionError
from asildrive.rl.train import TrainError
from asildrive.serialization import DataError
from asildrive.world.base import WorldError
from asildrive.world.scenario import ScenarioError
from asildrive.world.sumo.netbuild import SumoMissingError
from asildrive.world.weather import UnknownPresetError
from asildrive.world.xosc import XoscMissingError
from asildrive.world.xosc.read import XoscError

RUNNER = CliRunner()
USER_ERRORS = (
    AnswerError,
    ConditionError,
    DataError,
    DetectorError,
    PerceptionModeError,
    PolicyPathError,
    ProviderError,
    RefineError,
    ReplayError,
    RewardVersionError,
    RuleBaseError,
    ScenarioError,
    SumoMissingError,
    SummaryError,
    TrainError,
    UnknownPresetError,
    UnknownStrategyError,
    WorldError,
    XoscError,
    XoscMissingError,
)


@pytest.mark.parametrize("cls", USER_ERRORS, ids=lambda c: c.__name__)
def test_every_user_error_derives_from_user_error(cls: type[Exception]) -> None:
    assert issubclass(cls, UserError)
    assert issubclass(cls, ValueError)  # library code's 'except ValueError' still catches it


def test_the_existing_hierarchy_is_kept() -> None:
    assert issubclass(ScenarioError, WorldError) and issubclass(ReplayError, WorldError)
    assert issubclass(SumoMissingError, RuntimeError)
    assert issubclass(DetectorError, PerceptionModeError)
    assert issubclass(AnswerError, RefineError) and issubclass(ProviderError, RefineError)


def _one_line(args: list[str]) -> str:
    result = RUNNER.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


def test_a_user_error_from_any_command_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    class LaterError(UserError):
        """A user error a later module defines; the CLI needs no change to report it."""

    def fail(*_args: object, **_kwargs: object) -> list[str]:
        raise LaterError("the scenario folder is gone")

    monkeypatch.setattr("asildrive.world.scenario.scenario_names", fail)
    assert _one_line(["scenarios"]) == "error: the scenario folder is gone"


def test_a_file_that_is_not_text_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*_args: object, **_kwargs: object) -> list[str]:
        raise UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte")

    monkeypatch.setattr("asildrive.world.scenario.scenario_names", fail)
    assert _one_line(["scenarios"]) == "error: not a text file (byte 0 is not UTF-8)"


def test_other_errors_are_not_hidden(monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*_args: object, **_kwargs: object) -> list[str]:
        raise RuntimeError("a bug, not an input mistake")

    monkeypatch.setattr("asildrive.world.scenario.scenario_names", fail)
    result = RUNNER.invoke(app, ["scenarios"])
    assert isinstance(result.exception, RuntimeError)


def test_a_binary_episodes_csv_is_named(tmp_path: Path) -> None:
    (tmp_path / "episodes.csv").write_bytes(b"\xff\xfe\x00bad")
    line = _one_line(["refine", "summarize", str(tmp_path)])
    assert line == f"error: {tmp_path / 'episodes.csv'}: not a text file (byte 0 is not UTF-8)"

"""Model, tool and glove files share their top-level keys: the guess tells them apart."""

from __future__ import annotations

import pytest
from conftest import CONFIGS

from handarm_cli.inputs.kinds import guess_kind
from handarm_cli.inputs.yamlio import read_yaml


def test_bundled_files_are_guessed_as_what_they_are():
    for folder, kind in (("models", "model"), ("tools", "tool"), ("gloves", "glove"),
                         ("couple", "couple"), ("design", "design")):  # fmt: skip
        for p in sorted((CONFIGS / folder).glob("*.yaml")):
            assert guess_kind(read_yaml(p).data) == kind, p.name


def test_a_broken_model_is_still_read_as_a_model():
    data = {"id": "m", "units": {"mass": "kg"}, "axes": {"xh": {"structure": "chain"}}}
    assert guess_kind(data) == "model"
    # invalid as every kind of the shared shape: the kind that knows the keys of its axes
    tool_like = {"id": "t", "units": {"mass": "kg"}, "axes": {"zh": {"masses": {"a": 1}}}}
    assert guess_kind(tool_like) == "tool"
    assert guess_kind({"id": "t", "axes": {}}) == "model"  # nothing to tell by: the default


def _broken(folder: str, name: str, edit) -> dict:
    data = read_yaml(CONFIGS / folder / name).data
    edit(data)
    return data


def _set(data: dict, path: tuple, value: object) -> None:
    for key in path[:-1]:
        data = data[key]
    data[path[-1]] = value


@pytest.mark.parametrize("prefer", [None, "model", "tool", "glove"])
def test_a_broken_file_reads_as_its_own_kind_whatever_the_command(prefer):
    """The faults the one-off ``couple`` form once hid behind 'give at least a tool file'
    (a tool with a negative mass read as a model without 'structure'): each broken file is
    guessed as the kind it is, so that kind's validation names the fault."""
    cases = {
        "tool": _broken("tools", "demo-grinder.yaml",
                        lambda d: _set(d, ("axes", "zh", "masses", "tool"), -2.2)),
        "glove": _broken("gloves", "demo-gel-glove.yaml",
                         lambda d: _set(d, ("units", "damping"), "abcN*s/m")),
        "model": _broken("models", "gurram-4dof.yaml",
                         lambda d: _set(d, ("axes", "xh", "mass"), [-1, 1, 1, 1])),
    }  # fmt: skip
    glove_neg = _broken("gloves", "demo-gel-glove.yaml", lambda d: None)
    for axis in glove_neg["axes"].values():
        axis["stiffness"] = -1
    cases_list = [*cases.items(), ("glove", glove_neg)]
    for kind, data in cases_list:
        assert guess_kind(data, prefer) == kind, (kind, prefer)


def test_models_folder_skips_tools_and_names_them():
    from click.testing import CliRunner

    from handarm_cli.cli import main

    res = CliRunner().invoke(main, ["models", str(CONFIGS / "tools")])
    assert res.exit_code == 0, res.output
    assert "skipped 3 files that are not a model" in res.stderr and "a tool" in res.stderr


def test_a_model_without_structure_is_still_a_model():
    data = read_yaml(CONFIGS / "models" / "gurram-4dof.yaml").data
    for axis in data["axes"].values():
        axis.pop("structure")
    assert [guess_kind(data, p) for p in (None, "model", "tool", "glove")] == ["model"] * 4

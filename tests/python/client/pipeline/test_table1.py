"""barn_gym.pipeline.table1: rows combined over seeds, and the markdown."""

import numpy as np
import pytest

from barn_gym.pipeline.config import EvalSettings, RunSettings
from barn_gym.pipeline.table1 import combine, markdown, oracle_row


def seed_rows(success, fixed=True):
    rows = {"TEB+FC": {"success": success, "time": 20.0, "score": 0.2}, "PT+FC": {"success": success + 0.1}}
    if fixed:
        rows["Fixed+FC"] = {"success": 0.9, "time": 8.0}
    return rows


def test_every_cell_is_the_mean_and_std_over_seeds():
    table = combine([seed_rows(0.7), seed_rows(0.8)], RunSettings(), EvalSettings(world_set="barn:val", runs=3),
                    [0, 1])
    assert table["world_set"] == "barn:val" and table["runs"] == 3 and table["seeds"] == [0, 1]
    assert [r["method"] for r in table["rows"]] == ["TEB+FC", "Fixed+FC", "PT+FC"]  # the table's order
    teb = table["rows"][0]
    assert teb["measured"]["success"]["mean"] == pytest.approx(0.75)
    assert teb["measured"]["success"]["std"] == pytest.approx(0.05)  # population std
    assert teb["measured"]["success"]["per_seed"] == [0.7, 0.8]
    assert teb["paper"] == {"success": 70.0, "time": 26.7}
    assert table["rows"][1]["paper"] is None  # not one of the paper's rows


def test_a_row_some_seed_lacks_is_left_out():
    table = combine([seed_rows(0.7), seed_rows(0.8, fixed=False)], RunSettings(), EvalSettings(), [0, 1])
    assert "Fixed+FC" not in [r["method"] for r in table["rows"]]


def test_the_markdown_gives_a_spread_only_over_several_seeds():
    one = markdown(combine([seed_rows(0.7)], RunSettings(), EvalSettings(), [4]))
    assert "| TEB+FC | 70.0 |" in one and "±" not in one and "(not in the paper)" in one
    two = markdown(combine([seed_rows(0.7), seed_rows(0.8)], RunSettings(), EvalSettings(), [0, 1]))
    assert "| TEB+FC | 75.0 ± 5.0 |" in two


def test_the_oracle_takes_each_worlds_best_setting_on_its_own_runs():
    nan = float("nan")
    # Two settings, three worlds, two runs: the first wins world 0, the second worlds 1 and 2.
    first = {"success": np.array([[1, 1], [0, 0], [1, 0]], float), "collision": np.zeros((3, 2)),
             "timeout": np.array([[0, 0], [1, 1], [0, 1]], float),
             "score": np.array([[0.4, 0.4], [0, 0], [0.3, 0]]), "time": np.array([[10, 12], [nan, nan], [9, nan]])}
    second = {"success": np.array([[1, 0], [1, 1], [1, 1]], float), "collision": np.zeros((3, 2)),
              "timeout": np.array([[0, 1], [0, 0], [0, 0]], float),
              "score": np.array([[0.2, 0], [0.25, 0.25], [0.2, 0.2]]), "time": np.array([[20, nan], [8, 8], [9, 9]])}
    row = oracle_row([first, second])
    assert row["success"] == pytest.approx(1.0)
    assert row["score"] == pytest.approx((0.4 + 0.25 + 0.2) / 3)
    assert row["time"] == pytest.approx((11 + 8 + 9) / 3)
    assert np.isnan(row["tracking_error"])


def write_report(path, scores):
    """A barn-eval report whose runs have these scores (world x run); success where > 0."""
    import json

    worlds = [{"world": f"w{i}", "runs": [{"success": s > 0, "collision": False, "timeout": s == 0, "score": s,
                                           "time": 20.0} for s in runs]} for i, runs in enumerate(scores)]
    path.write_text(json.dumps({"worlds": worlds}))


def test_rows_carry_their_paired_difference_to_the_fixed_row(tmp_path):
    from barn_gym.pipeline.table1 import paired_to_fixed

    write_report(tmp_path / "Fixed_FC.json", [[0.4, 0.0], [0.5, 0.5]])
    write_report(tmp_path / "PT_FC.json", [[0.5, 0.0], [0.5, 0.3]])
    paired = paired_to_fixed(tmp_path, ["Fixed+FC", "Oracle+FC", "PT+FC", "PT+RC"])
    assert set(paired) == {"Fixed+FC", "PT+FC"}  # no report of its own, or none at all: left out
    differences = np.array([0.1, 0.0, 0.0, -0.2])
    assert paired["PT+FC"]["score_vs_fixed"] == pytest.approx(differences.mean())
    assert paired["PT+FC"]["score_vs_fixed_se"] == pytest.approx(differences.std(ddof=1) / 2)
    assert paired["PT+FC"]["success_vs_fixed"] == 0.0
    assert paired["Fixed+FC"]["score_vs_fixed"] == 0.0
    write_report(tmp_path / "PT_RC.json", [[0.5, 0.0]])
    with pytest.raises(ValueError, match="same worlds and runs"):
        paired_to_fixed(tmp_path, ["PT+RC"])
    rows = {"Fixed+FC": {"success": 0.75, **paired["Fixed+FC"]}, "PT+FC": {"success": 0.75, **paired["PT+FC"]}}
    text = markdown(combine([rows], RunSettings(), EvalSettings(), [0]))
    assert "| -0.025 (SE 0.063) |" in text
    # Over seeds: the mean ± its spread over the seeds, and the mean's standard error pooled
    # from each seed's (sqrt(0.03^2 + 0.04^2) / 2 = 0.025).
    second = {method: {**values} for method, values in rows.items()}
    second["PT+FC"].update(score_vs_fixed=0.035, score_vs_fixed_se=0.04)
    first = {method: {**values} for method, values in rows.items()}
    first["PT+FC"].update(score_vs_fixed=-0.025, score_vs_fixed_se=0.03)
    text = markdown(combine([first, second], RunSettings(), EvalSettings(), [0, 1]))
    assert "| +0.005 ± 0.030 (SE 0.025) |" in text

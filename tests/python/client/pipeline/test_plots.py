"""barn_gym.pipeline.plots: Table I's chart shows every outcome, spreads only over several
seeds, and keeps its legends clear of the bars."""

import matplotlib

matplotlib.use("Agg")

import pytest
from matplotlib.container import BarContainer, ErrorbarContainer

from barn_gym.pipeline import plots


def table(seeds):
    def cell(mean, std):
        return {"mean": mean, "std": std if seeds > 1 else 0.0}
    rows = []
    for method, success, collision, paper in (("TEB+FC", 0.76, 0.0, {"success": 70, "time": 26.7}),
                                              ("Fixed+FC", 0.8, 0.01, None),
                                              ("PT+RC", 0.3, 0.06, {"success": 90, "time": 12.9})):
        rows.append({"method": method, "paper": paper, "measured": {
            "success": cell(success, 0.03), "collision": cell(collision, 0.01),
            "timeout": cell(1 - success - collision, 0.03), "time": cell(15.0, 2.0)}})
    return {"world_set": "barn:test", "profile": "gazebo", "seeds_count": seeds, "rows": rows}


@pytest.mark.parametrize("seeds", [1, 3])
def test_the_chart_shows_every_outcome_and_its_legends_clear_the_bars(seeds):
    fig = plots.table_figure(table(seeds))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    outcomes, times = fig.axes
    labels = [c.get_label() for c in outcomes.containers if isinstance(c, BarContainer)]
    assert labels == ["success (measured)", "collision (measured)", "timeout (measured)"]
    errorbars = [c for ax in fig.axes for c in ax.containers if isinstance(c, ErrorbarContainer)]
    assert (len(errorbars) > 0) == (seeds > 1)
    assert ("no spread" in fig._suptitle.get_text()) == (seeds == 1)
    for ax in (outcomes, times):
        legend = ax.get_legend().get_window_extent(renderer)
        assert not legend.overlaps(ax.get_window_extent(renderer))
    matplotlib.pyplot.close(fig)

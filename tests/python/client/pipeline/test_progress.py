"""barn_gym.pipeline.progress: bars on stderr, and the stage's TensorBoard scalars."""

from barn_gym.pipeline import progress


def test_a_bar_and_a_log_line_go_to_stderr(capsys):
    bar = progress.bar(4, "pt: training", "step")
    bar.update(4)
    bar.close()
    progress.log_line("pt: done")
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "pt: done" in captured.err


def test_scalars_are_written_under_the_stages_folder(tmp_path):
    board = progress.TensorBoard(tmp_path / "tb")
    board.scalar("pt/episode_return", 1.5, 3)
    board.close()
    assert any(path.name.startswith("events.out.tfevents") for path in (tmp_path / "tb").iterdir())

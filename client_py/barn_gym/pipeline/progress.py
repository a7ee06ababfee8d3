"""Progress bars (tqdm, on stderr) and the stage's TensorBoard writer."""

from __future__ import annotations

import pathlib
import sys
from typing import Any

from tqdm import tqdm


def bar(total: int, description: str, unit: str) -> tqdm:
    # A live bar on a terminal; into a log (CI, a pipe) an update every 10 s at most.
    live = sys.stderr.isatty()
    return tqdm(total=total, desc=description, unit=unit, dynamic_ncols=True, file=sys.stderr,
                mininterval=0.5 if live else 10.0, leave=live)


def log_line(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


class TensorBoard:
    """Scalars of one stage under DIR/<stage>/tb (torch's SummaryWriter)."""

    def __init__(self, folder: pathlib.Path) -> None:
        from torch.utils.tensorboard import SummaryWriter

        self.writer = SummaryWriter(log_dir=str(folder))

    def scalar(self, tag: str, value: Any, step: int) -> None:
        self.writer.add_scalar(tag, float(value), step)

    def close(self) -> None:
        self.writer.close()

"""What every stage shares: the done marker, an earlier stage's artefact, the VAE's encoder."""

from __future__ import annotations

import json
import pathlib
from typing import Any

DONE = "stage.json"


class StageInputMissing(RuntimeError):
    """A stage needs an earlier stage's artefacts that are not there."""


def stage_done(folder: pathlib.Path) -> bool:
    return (folder / DONE).is_file()


def finish(folder: pathlib.Path, record: dict[str, Any]) -> dict[str, Any]:
    (folder / DONE).write_text(json.dumps(record, indent=2) + "\n")
    return record


def need(root: pathlib.Path, stage: str, file: str) -> pathlib.Path:
    path = root / stage / file
    if not stage_done(root / stage) or not path.is_file():
        raise StageInputMissing(f"this stage needs the {stage} stage's {file}; run the {stage} stage first "
                                f"(--stages {stage},...)")
    return path


# The beams of a vae.pt written before it recorded them: the faces' 720 then.
EARLIER_VAE_BEAMS = 720


def load_encoder(root: pathlib.Path) -> tuple[Any, float, int]:
    """The vae stage's encoder (mean path, eval mode), the laser clip it was trained at (m)
    and the beams of the scans it encodes."""
    import torch

    from barn_gym.pipeline.vae import ScanVAE

    saved: dict[str, Any] = torch.load(need(root, "vae", "vae.pt"), weights_only=True)
    beams = int(saved.get("beams", EARLIER_VAE_BEAMS))
    model = ScanVAE(int(saved["latent"]), [int(h) for h in saved["hidden"]], beams)
    model.load_state_dict(saved["state_dict"])
    return model.mean_encoder().eval(), float(saved["laser_clip"]), beams

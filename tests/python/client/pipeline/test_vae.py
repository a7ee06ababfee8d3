"""barn_gym.pipeline.vae: the scan VAE learns the scans' structure, its mean encoder is the
path the policies use, and the reconstruction error is in metres."""

import numpy as np
import pytest
import torch

from barn_gym.pipeline.vae import ScanVAE, reconstruction_rmse, train_vae


def scans(n, beams, seed):
    """Scans in [0, 1] of a few structured shapes (a wall at a random distance and side)."""
    rng = np.random.default_rng(seed)
    angle = np.linspace(-1, 1, beams)
    rows = [np.clip(rng.uniform(0.2, 0.9) + rng.uniform(-0.3, 0.3) * angle, 0, 1) for _ in range(n)]
    return np.asarray(rows, np.float32)


def test_training_lowers_the_held_out_error_below_the_mean_scans():
    train, held = scans(600, 48, 0), scans(100, 48, 1)
    model, history = train_vae(train, held, 4, [32], 30, 64, 3e-3, 0.1, seed=2, laser_clip=2.0)
    assert len(history) == 30 and history[-1]["loss"] < history[0]["loss"]
    mean_scan = float(np.sqrt(((held - train.mean(axis=0)) ** 2).mean()) * 2.0)
    assert history[-1]["held_out_rmse_m"] < 0.5 * mean_scan
    assert reconstruction_rmse(model, held, 2.0) == pytest.approx(history[-1]["held_out_rmse_m"])


def test_the_mean_encoder_shares_the_vaes_weights():
    model = ScanVAE(3, [8], 20)
    encoder = model.mean_encoder()
    x = torch.rand(5, 20)
    _, mu, _ = model(x)
    assert torch.allclose(encoder(x), mu)
    assert encoder[-1] is model.mu

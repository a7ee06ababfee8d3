"""The scan VAE (Kingma & Welling): the paper embeds each 720-beam laser scan as a "local
scene vector", the mean of a VAE's posterior. Scans enter scaled to [0, 1] (range /
laser_clip); the decoder ends in a sigmoid; the loss is the summed squared error plus beta
times the KL divergence to N(0, I).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch
from torch import nn


class ScanVAE(nn.Module):
    def __init__(self, latent: int, hidden: list[int], beams: int) -> None:
        super().__init__()
        widths = [beams, *hidden]
        body: list[nn.Module] = []
        for a, b in zip(widths, widths[1:], strict=False):
            body += [nn.Linear(a, b), nn.ELU()]
        self.body = nn.Sequential(*body)
        self.mu = nn.Linear(widths[-1], latent)
        self.log_var = nn.Linear(widths[-1], latent)
        back = [latent, *reversed(hidden)]
        decoder: list[nn.Module] = []
        for a, b in zip(back, back[1:], strict=False):
            decoder += [nn.Linear(a, b), nn.ELU()]
        decoder += [nn.Linear(back[-1], beams), nn.Sigmoid()]
        self.decoder = nn.Sequential(*decoder)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        h = self.body(x)
        mu, log_var = self.mu(h), self.log_var(h)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * log_var)
        return self.decoder(z), mu, log_var

    def mean_encoder(self) -> nn.Sequential:
        """The deterministic encoder the policies use: the posterior mean (shares weights)."""
        return nn.Sequential(*self.body, self.mu)

    @torch.no_grad()
    def reconstruct(self, x: torch.Tensor) -> torch.Tensor:
        return self.decoder(self.mu(self.body(x)))


def vae_loss(model: ScanVAE, x: torch.Tensor, beta: float) -> torch.Tensor:
    recon, mu, log_var = model(x)
    squared = ((recon - x) ** 2).sum(dim=1)
    kl = -0.5 * (1 + log_var - mu ** 2 - log_var.exp()).sum(dim=1)
    return (squared + beta * kl).mean()


def reconstruction_rmse(model: ScanVAE, scans: np.ndarray, laser_clip: float) -> float:
    """Root mean squared range error of the mean-path reconstruction, in metres."""
    model.eval()
    errors = []
    for chunk in np.array_split(scans, max(1, len(scans) // 4096)):
        x = torch.from_numpy(chunk)
        errors.append(((model.reconstruct(x) - x) ** 2).mean(dim=1).numpy())
    return float(np.sqrt(np.concatenate(errors).mean()) * laser_clip)


def train_vae(scans: np.ndarray, held_out: np.ndarray, latent: int, hidden: list[int], epochs: int,
              batch_size: int, learning_rate: float, beta: float, seed: int, laser_clip: float,
              on_epoch: Callable[[int, float, float], None] | None = None) -> tuple[ScanVAE, list[dict[str, float]]]:
    """Trains on `scans` (N x beams in [0, 1]); per epoch the mean training loss and the
    held-out reconstruction RMSE (m). Returns the model and that history."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    model = ScanVAE(latent, hidden, scans.shape[1])
    optimiser = torch.optim.Adam(model.parameters(), lr=learning_rate)
    data = torch.from_numpy(scans)
    history = []
    for epoch in range(epochs):
        model.train()
        order = torch.from_numpy(rng.permutation(len(scans)))
        total, batches = 0.0, 0
        for start in range(0, len(scans), batch_size):
            loss = vae_loss(model, data[order[start:start + batch_size]], beta)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item()
            batches += 1
        rmse = reconstruction_rmse(model, held_out, laser_clip)
        history.append({"epoch": epoch + 1, "loss": total / max(batches, 1), "held_out_rmse_m": rmse})
        if on_epoch:
            on_epoch(epoch + 1, total / max(batches, 1), rmse)
    return model, history

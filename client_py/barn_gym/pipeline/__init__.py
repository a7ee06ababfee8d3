"""barn-train: the seed paper's method end to end (VAE -> PT -> RC -> 2PT -> Table I).

    barn-train CONFIG.toml [--out DIR] [--stages vae,pt,rc,pt2,eval] [--seed S | --seeds 0,1,2]
               [--resume] [--force]

Modules: config (the settings, one frozen dataclass per TOML section), stages (the stage
table; a module per stage: vae, fixed, td3 for pt / rc / pt2, eval), envs (the faces' vector
envs), features (policy inputs), vae (the scan VAE), fixed (CMA-ES), learner and td3_stage
(SB3's TD3 as the stages run it), torchrl_td3, validation, barn_eval, export (POLICY.md
files), policy_check (PyTorch vs the engine), table1, plots, progress, tools, cli (the
command).
"""

"""barn-train: the seed paper's method end to end (VAE -> PT -> RC -> 2PT -> Table I).

    barn-train CONFIG.toml [--out DIR] [--stages vae,pt,rc,pt2,eval] [--seed S | --seeds 0,1,2]
               [--resume] [--force]

Modules: config (the TOML schema), features (policy inputs), vae, td3_stage (SB3),
torchrl_td3, export (POLICY.md files), policy_check (PyTorch vs the engine), table1,
plots, stages (the five stages), cli (the command).
"""

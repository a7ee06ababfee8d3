"""barn_gym: gymnasium envs served by barn-server (BARN navigation, TEB tuning at 1 Hz,
feedback compensation at 50 Hz). Importing it registers

  barn_gym/Tuning-v0        gymnasium.make / gymnasium.make_vec (server-side batch)
  barn_gym/Compensation-v0  gymnasium.make / gymnasium.make_vec (server-side batch)
"""

from gymnasium.envs.registration import register, registry

from barn_gym.errors import (BadConfig, BadPolicy, BadRequest, BarnGymError, InvalidAction,
                             ServerNotFound, ServerStartFailed, ServerTimeout, ServerUnavailable,
                             WorkerLost)

__version__ = "0.1.0"

ENV_IDS = ("barn_gym/Tuning-v0", "barn_gym/Compensation-v0")

for _id, _name in zip(ENV_IDS, ("Tuning", "Compensation")):
    if _id not in registry:
        register(id=_id, entry_point=f"barn_gym.env:{_name}Env",
                 vector_entry_point=f"barn_gym.vector_env:{_name}VectorEnv")

__all__ = ["ENV_IDS", "BarnGymError", "BadConfig", "BadPolicy", "BadRequest", "InvalidAction",
           "ServerNotFound", "ServerStartFailed", "ServerTimeout", "ServerUnavailable",
           "WorkerLost"]

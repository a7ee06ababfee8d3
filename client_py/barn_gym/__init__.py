"""barn_gym: gymnasium envs served by barn-server (BARN navigation, TEB tuning at 1 Hz,
feedback compensation at 50 Hz). Importing it registers

  barn_gym/Tuning-v0        gymnasium.make / gymnasium.make_vec (server-side batch)
  barn_gym/Compensation-v0  gymnasium.make / gymnasium.make_vec (server-side batch)
"""

from barn_gym.errors import (
    BadConfig,
    BadPolicy,
    BadRequest,
    BarnGymError,
    InvalidAction,
    ServerNotFound,
    ServerStartFailed,
    ServerTimeout,
    ServerUnavailable,
    WorkerLost,
)

__version__ = "0.1.0"

from barn_gym.faces import BUILT_IN_FACES, register_face, register_server_faces

ENV_IDS = tuple(BUILT_IN_FACES)

for _id, _face in BUILT_IN_FACES.items():
    register_face(_id, _face)

__all__ = ["ENV_IDS", "register_server_faces", "BarnGymError", "BadConfig", "BadPolicy", "BadRequest", "InvalidAction",
           "ServerNotFound", "ServerStartFailed", "ServerTimeout", "ServerUnavailable",
           "WorkerLost"]

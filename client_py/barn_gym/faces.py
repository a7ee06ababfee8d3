"""The gymnasium ids of the server's env faces.

The server's face registry (envs/faces/face_registry.cc) is the one table of faces:
`hello` lists each face with its gymnasium id, and its `spec` declares the rest (config,
spaces, the frozen-policy roles). `import barn_gym` registers the ids in BUILT_IN_FACES
without asking a server, because gymnasium needs them at import; a test
(tests/python/client/test_faces.py) holds them equal to what the server's hello says, and
`register_server_faces()` registers whatever faces a given server offers beyond them. Every
id is served by the same two classes, barn_gym.env.BarnEnv and
barn_gym.vector_env.BarnVectorEnv, told the face by the registration's kwargs.
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from barn_gym.connection import DEFAULT_TIMEOUT

# gymnasium id -> face name, as the server's hello reports them.
BUILT_IN_FACES: dict[str, str] = {
    "barn_gym/Tuning-v0": "tuning",
    "barn_gym/Compensation-v0": "compensation",
}

# Episode lengths of the built-in faces (their spec's max_episode_steps; the same test holds
# them equal), so that gymnasium's env.spec.max_episode_steps is known before any server.
BUILT_IN_EPISODE_STEPS: dict[str, int] = {"tuning": 200, "compensation": 5}


def register_face(env_id: str, face: str, max_episode_steps: int | None = None) -> None:
    """Registers `env_id` for `face` (single env and server-side vector env)."""
    if env_id in registry:
        return
    if max_episode_steps is None:
        max_episode_steps = BUILT_IN_EPISODE_STEPS.get(face)
    register(id=env_id, entry_point="barn_gym.env:BarnEnv",
             vector_entry_point="barn_gym.vector_env:BarnVectorEnv", kwargs={"face": face},
             max_episode_steps=max_episode_steps)


def server_faces(address: str | None = None, timeout: float = DEFAULT_TIMEOUT) -> dict[str, str]:
    """{gymnasium id: face name} from a server's hello (None: the auto-started local one)."""
    from barn_gym.connection import Connection
    from barn_gym.local_server import shared_local_server

    if address is None:
        server = shared_local_server(None, None)
        connection = Connection(server.endpoint, timeout, server=server)
    else:
        connection = Connection(address, timeout)
    try:
        env_ids: dict[str, str] = connection.hello.get("env_ids", {})
        return {env_id: face for face, env_id in env_ids.items()}
    finally:
        connection.close()


def register_server_faces(address: str | None = None,
                          timeout: float = DEFAULT_TIMEOUT) -> dict[str, str]:
    """Registers every face the server offers; returns {gymnasium id: face name}."""
    faces = server_faces(address, timeout)
    for env_id, face in faces.items():
        register_face(env_id, face)
    return faces


def env_id_of(face: str) -> str:
    """The gymnasium id of a built-in face ("tuning" -> "barn_gym/Tuning-v0")."""
    for env_id, name in BUILT_IN_FACES.items():
        if name == face:
            return env_id
    raise KeyError(f"no built-in face {face!r} (known: {', '.join(BUILT_IN_FACES.values())})")

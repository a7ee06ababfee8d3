"""The env ids come from the server's face registry: the ids barn_gym registers at import
are the ones the server's hello names, every id is served by the same generic classes, and
a face the server offers can be registered from its hello."""

import gymnasium as gym
import pytest
from client_helpers import SMALL_WORLDS

import barn_gym
from barn_gym.env import BarnEnv
from barn_gym.faces import BUILT_IN_FACES, server_faces
from barn_gym.vector_env import BarnVectorEnv


def test_registered_ids_are_the_servers_faces():
    assert server_faces() == BUILT_IN_FACES
    assert set(barn_gym.ENV_IDS) == set(BUILT_IN_FACES)


@pytest.mark.parametrize("env_id", sorted(BUILT_IN_FACES))
def test_every_id_is_served_by_the_generic_classes(env_id):
    spec = gym.spec(env_id)
    assert spec.entry_point == "barn_gym.env:BarnEnv"
    assert spec.vector_entry_point == "barn_gym.vector_env:BarnVectorEnv"
    assert spec.kwargs == {"face": BUILT_IN_FACES[env_id]}
    env = gym.make(env_id, world_set=SMALL_WORLDS)
    assert isinstance(env.unwrapped, BarnEnv)
    assert env.unwrapped.face == BUILT_IN_FACES[env_id]
    # The registered episode length is the face's own (it was None).
    assert spec.max_episode_steps == env.unwrapped.server_spec["max_episode_steps"] > 0
    assert env.spec.max_episode_steps == spec.max_episode_steps
    env.close()
    venv = gym.make_vec(env_id, num_envs=2, world_set=SMALL_WORLDS)
    assert isinstance(venv.unwrapped, BarnVectorEnv)
    venv.close()


def test_register_server_faces_registers_what_the_server_offers():
    faces = barn_gym.register_server_faces()
    assert faces == BUILT_IN_FACES
    assert all(env_id in gym.registry for env_id in faces)


def test_a_face_the_server_lacks_is_named():
    with pytest.raises(barn_gym.BadRequest, match="no face 'no_such_face'"):
        BarnEnv("no_such_face")


def test_policy_kwargs_come_from_the_faces_roles():
    # The tuning face declares a compensation role, so compensation_policy= is its kwarg and
    # tuning_policy= is not.
    with pytest.raises(barn_gym.BadConfig, match="compensation_policy"):
        gym.make("barn_gym/Tuning-v0", tuning_policy=b"x", world_set=SMALL_WORLDS)

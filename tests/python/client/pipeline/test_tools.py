"""barn_gym.pipeline.tools: the C++ tools found beside the server, then on PATH, else named."""

import os

import pytest

from barn_gym.errors import ServerNotFound
from barn_gym.pipeline import tools


def test_a_tool_is_found_beside_barn_server():
    found = tools.find_tool("barn-eval")
    assert found.name == "barn-eval" and os.access(found, os.X_OK)


def test_a_missing_tool_names_where_it_was_looked_for(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(ServerNotFound, match=r"cannot find barn-nothing; build it .*barn-nothing on PATH"):
        tools.find_tool("barn-nothing")

import json
import os
import pathlib

import pytest

VECTORS = pathlib.Path(os.environ.get("KERB_VECTORS_DIR", pathlib.Path(__file__).parents[2] / "tests/data/gymnasium-vectors"))
MUJOCO_VECTORS = pathlib.Path(os.environ.get("KERB_MUJOCO_VECTORS_DIR",
                                             pathlib.Path(__file__).parents[2] / "tests/data/mujoco-vectors"))


@pytest.fixture(scope="session")
def vectors():
    return lambda name: json.loads((VECTORS / name).read_text())


@pytest.fixture(scope="session")
def mujoco_vectors():
    def load(name):
        p = MUJOCO_VECTORS / name
        if name.endswith(".jsonl"):
            return [json.loads(line) for line in p.read_text().splitlines() if line.strip()]
        return json.loads(p.read_text())
    return load

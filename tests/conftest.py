import os
from pathlib import Path

import pytest

from flapopt.build_cache import CACHE_ENV
from flapopt.config import load_device
from flapopt.device import Device

ROOT = Path(__file__).resolve().parents[1]
DEVICES = ROOT / "configs" / "devices"


@pytest.fixture(scope="session", autouse=True)
def build_cache_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tests' own build cache, empty at the start of the session (the user's is left
    alone); the CLI runs they start inherit it."""
    folder = tmp_path_factory.mktemp("build-cache")
    os.environ[CACHE_ENV] = str(folder)
    return folder


@pytest.fixture(scope="session")
def lf1203() -> Device:
    return Device.from_config(load_device(DEVICES / "lf1203.yaml"))


@pytest.fixture(scope="session")
def lf07() -> Device:
    return Device.from_config(load_device(DEVICES / "lf07.yaml"))

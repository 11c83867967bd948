"""Shared fixtures: one app and one client for the HTTP tests."""

from __future__ import annotations

import warnings

import pytest

# Starlette's TestClient still works on httpx and says so on import.
warnings.filterwarnings("ignore", message=".*httpx.*starlette.testclient.*")

from fastapi.testclient import TestClient

from app.config import Settings
from app.main import create_app


@pytest.fixture(scope="session")
def app():
    return create_app(Settings())


@pytest.fixture(scope="session")
def client(app) -> TestClient:
    return TestClient(app)

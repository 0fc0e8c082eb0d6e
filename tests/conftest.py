"""Shared fixtures: specs over the feasible grid the invariant tests walk."""

from __future__ import annotations

import pytest

from rebo_fold.pattern.spec import ReboSpec


@pytest.fixture
def juggler_outer() -> ReboSpec:
    return ReboSpec(cone_angle=45, base_side=20, tuck=5)


@pytest.fixture
def juggler_inner() -> ReboSpec:
    return ReboSpec(cone_angle=25, base_side=19, tuck=0)

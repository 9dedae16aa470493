# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared fixtures: the sift program (for bit-for-bit comparisons) and seeded signals."""

import os
import shutil

import numpy as np
import pytest


@pytest.fixture
def cli():
    """The sift program of this build (ctest sets SIFT_CLI), else the one on PATH."""
    path = os.environ.get("SIFT_CLI") or shutil.which("sift")
    if not path:
        pytest.skip("no sift program: set SIFT_CLI")
    return path


@pytest.fixture
def rng():
    return np.random.default_rng(20261225)


def two_tones(n=4000, fs=1000.0):
    """A 50 Hz and a 7 Hz tone with a slow trend: three components EMD separates."""
    t = np.arange(n) / fs
    return t, np.sin(2 * np.pi * 50 * t) + 0.5 * np.sin(2 * np.pi * 7 * t) + 0.1 * t

"""Shared fixtures: the pbdvr CLI of the same build (every binding is checked against it on the
same input) and small inputs made by `pbdvr synth` with fixed seeds."""

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pbdvr

REPO = Path(__file__).resolve().parents[2]


def _binary():
    given = os.environ.get("PBDVR_BINARY")
    if given:
        return Path(given)
    # The module lives in BUILD/python/pbdvr/, the CLI in BUILD/bin/.
    return Path(pbdvr.__file__).resolve().parents[2] / "bin" / "pbdvr"


BINARY = _binary()


def run(*args, expect=0):
    """Runs the CLI (threads fixed, so no test depends on the core count)."""
    r = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                       cwd=REPO, timeout=600)
    assert r.returncode == expect, f"pbdvr {' '.join(map(str, args))}: {r.stderr}"
    return r


def read_csv(path):
    """Rows of a CSV as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name, kind=float):
    return np.array([kind(r[name]) for r in rows])


@pytest.fixture(scope="session")
def cli():
    assert BINARY.exists(), f"{BINARY} not built (or set PBDVR_BINARY)"
    return run


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("pbdvr")


@pytest.fixture(scope="session")
def ch4_exp4(cli, work):
    """Thesis experiment 4 demonstrations (12 demos, three routes), as CSV."""
    path = work / "ch4_exp4.csv"
    cli("synth", "ch4-exp4", "--seed", 1, "-o", path)
    return path


@pytest.fixture(scope="session")
def session_db(cli, work):
    """A synthetic VR demonstration session (glove, tracker, events, objects)."""
    path = work / "ch4_exp1.db"
    cli("synth", "ch4-exp1", "--seed", 1, "-o", path)
    return path

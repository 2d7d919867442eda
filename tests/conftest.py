import pytest

from hilp.cli import main


@pytest.fixture
def cli(capsys):
    """Run ``hilp ARGV...`` in-process: returns (exit code, stdout, stderr)."""

    def run(*argv):
        rc = main(list(argv))
        out, err = capsys.readouterr()
        return rc, out, err

    return run


class Parked:
    """A robot-navigation policy that stands still: every trial of it fails for its whole budget."""

    reads_input = False

    def begin(self, subgoal, x):
        return True

    def act(self, x, rng, explore, epsilon):
        import numpy as np

        return np.zeros(2, dtype=np.float32)


@pytest.fixture
def parked():
    return Parked()

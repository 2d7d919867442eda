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

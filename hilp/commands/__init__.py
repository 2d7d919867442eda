"""One module per ``hilp`` subcommand (see :mod:`hilp.cli`)."""

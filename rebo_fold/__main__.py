"""``python -m rebo_fold``: the ``rebo`` command line."""

from rebo_fold.cli import main

main()

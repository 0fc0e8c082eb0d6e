"""The ``rebo`` command line.  It only parses, calls and reports.

Each command module registers its commands on ``app.app`` and imports the heavy
computing modules inside the command functions, so ``rebo --help`` and
``rebo --version`` never load trimesh, manifold3d, scipy or matplotlib.
"""

from __future__ import annotations

import sys

# Command modules register themselves on import (each keeps its imports lazy).
from . import (  # noqa: F401
    build_cmds,
    calibrate_cmds,
    fold_cmds,
    juggler_cmds,
    pattern_cmds,
    robot_cmds,
    serve_cmds,
    stiffness_cmds,
    sweep_cmds,
)
from .app import UserError, app

__all__ = ["UserError", "app", "main"]


def main() -> None:
    app(prog_name="rebo")


if __name__ == "__main__":  # pragma: no cover
    main()
    sys.exit(0)

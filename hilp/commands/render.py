"""``hilp render``: draw a room map or a robot-navigation layout as a PNG."""

from __future__ import annotations

import importlib

from hilp.commands._common import add_env_source, env_source

NAME = "render"
HELP = "draw a map or layout as a PNG picture"
DESCRIPTION = """\
Draws the environment's map (rooms, corridors, coloured locks and keys, start, target) or layout
(arena, circles, robot) to a PNG file.

examples:
  hilp render --env room --map train -o map.png
  hilp render --env robot_nav --layout train --seed 0 -o nav.png
"""


def add_arguments(p) -> None:
    add_env_source(p)
    p.add_argument("--seed", type=int, default=0, help="seed for randomly placed objects (default 0)")
    p.add_argument("-o", "--output", required=True, help="the PNG file to write")


def run(args) -> int:
    source = env_source(args)
    renderer = importlib.import_module(f"hilp.envs.{args.env}.render")
    renderer.render_png(source, args.output, seed=args.seed)
    print(f"wrote {args.output}")
    return 0

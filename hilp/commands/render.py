"""``hilp render``: draw a domain's world (a room map, a robot-navigation layout, ...) as a PNG."""

from __future__ import annotations

from hilp.commands._common import add_env_source, env_source, seed, world_inputs

NAME = "render"
HELP = "draw a map or layout as a PNG picture"
DESCRIPTION = """\
Draws the domain's world to a PNG file: a room map (rooms, corridors, coloured locks and keys,
start, target), a robot-navigation layout (arena, circles, robot), or whatever the domain draws.

examples:
  hilp render --env room --world train -o map.png
  hilp render --env robot_nav --layout train --seed 0 -o nav.png
"""


def add_arguments(p) -> None:
    add_env_source(p)
    p.add_argument("--seed", type=seed, default=0, help="seed for randomly placed objects (default 0)")
    p.add_argument("-o", "--output", required=True, help="the PNG file to write")


def run(args) -> int:
    from hilp.logic.fileio import check_output

    cls, world = env_source(args)
    check_output(args.output, world_inputs(world))
    cls.render_png(world, args.output, seed=args.seed)
    print(f"wrote {args.output}")
    return 0

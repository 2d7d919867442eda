"""``hilp train``: train a hierarchical agent (the paper's method or a baseline) on an environment."""

from __future__ import annotations

from hilp.logic.errors import HilpError

NAME = "train"
HELP = "train a hierarchical agent (ilp, hdqn or sdrl) and write metrics, rules, curve and checkpoints"
DESCRIPTION = """\
Trains an agent for N real episodes and writes into DIR: metrics.csv (one row per episode, real or
model: cumulative environment steps, success, return, subtask success rate, ...), transitions.jsonl
(every real transition), rules.lp (the current learned rules; ilp only), rule-changes.txt (each
change of the rules, clause by clause; ilp only), curve.png (the learning curve), episodes.csv and
model_episodes.csv (real and model episodes apart, under SB3/CleanRL-style names: global_step,
charts/episodic_return, charts/success_rate, charts/SPS, ...), config.json (every setting, resolved;
--config FILE takes it back), TensorBoard events in DIR/tb with --tensorboard, and a checkpoint
after every episode. --resume continues a run that was stopped. With --rules FILE, rules.lp names
FILE and prints every clause still taken from it as FILE wrote it (its comments, lines and order).

agents:
  ilp   the paper's method (Algorithm 1): options, a rule model learned by ILP from real
        transitions, and episodes simulated in the learned .lp rules between real ones
  hdqn  hierarchical DQN (Kulkarni et al. 2016): the same hierarchy without a transition model
  sdrl  SDRL (Lyu et al. 2019) without transition knowledge: a clingo planner over the
        transitions experienced so far

examples:
  hilp train --env room --world train --agent ilp --episodes 100 --out runs/ilp
  hilp train --env room --world train --agent hdqn --episodes 300 --seed 1 --out runs/hdqn
  hilp train --env room --world test1 --agent ilp --rules runs/ilp/rules.lp --out runs/rules-only
  hilp train --env room --world test1 --agent ilp --from runs/ilp --out runs/transfer
  hilp train --env room --world train --agent ilp --episodes 300 --out runs/ilp --resume
  hilp train --config runs/ilp/config.json --seed 1 --out runs/ilp-1
  hilp train --env robot_nav --layout train --agent hdqn --pretrain 120000 --robot-nav-ppo-lr 1e-3 --out runs/nav
  hilp train --env minigrid --world MiniGrid-DoorKey-8x8-v0 --agent ilp --pretrain 75000 --episodes 60 --out runs/mg
  hilp train --env minigrid --world MiniGrid-DoorKey-8x8-v0 --agent ilp --option oracle --out runs/mg-oracle

--option oracle is an ablation, never the default: the domain's oracle low level (the one hilp
record runs) in place of the learned option, so that only the high level learns; the run's
config.json, checkpoint, rules.lp header, curve title and closing line say so.

Every setting of the hierarchy, the agents and each domain is a flag below; a domain's settings
(--room-..., --robot-nav-..., and those of any plug-in domain) apply when --env names it.
"""


def add_arguments(p) -> None:
    from hilp.agents import domain
    from hilp.agents.config import add_config_arguments
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.ilp_agent import ILPConfig
    from hilp.agents.sdrl import SDRLConfig
    from hilp.agents.train import AGENTS
    from hilp.commands._common import add_env_source, at_least, between

    add_env_source(p, default="room")
    p.add_argument("--agent", choices=AGENTS, default="ilp", help="agent (default ilp)")
    p.add_argument("--episodes", type=int, default=100, metavar="N", help="real episodes; model episodes come on top (default 100)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    from hilp.agents.oracle_option import DEFAULT, HELP, KINDS

    p.add_argument("--option", choices=KINDS, default=DEFAULT, help=HELP)
    p.add_argument("--out", "-o", required=True, metavar="DIR", help="output folder")
    p.add_argument("--rules", metavar="FILE", help="transfer of rules only: start the ilp agent from this rule file (a run's rules.lp, or rules edited by hand)")
    p.add_argument("--from", dest="from_run", metavar="RUN", help="transfer of rules, options and subtask statistics: start from the finished run in folder RUN (same --env; the ilp agent takes RUN/rules.lp)")
    p.add_argument("--resume", action="store_true", help="continue the run in DIR from its last checkpoint")
    p.add_argument("--max-env-steps", type=at_least(0), default=0, metavar="N", help="stop before the next real episode once the run has taken N env steps, pre-training included (a cap: such a run is a bound; default 0: none)")
    p.add_argument("--stop-at", type=between(0.0, 1.0), default=0.0, metavar="RATE", help="stop before --episodes once the success rate over the last 20 real episodes reaches RATE (0 to 1), after 20 of them: for benchmarks that need only the env steps to it (default 0: play every episode)")
    p.add_argument("--eval-every", type=at_least(0), default=0, metavar="N", help="every N real episodes, greedy evaluation episodes of the agent as checkpointed (as hilp eval plays them) into DIR/eval.csv: the paper's form of a learning curve; their steps are not counted and training goes on as without them (default 0: none)")
    p.add_argument("--eval-episodes", type=at_least(1), default=32, metavar="M", help="evaluation episodes at each --eval-every point, from the same seeded resets every time (default 32)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    from hilp.agents.runlog import config_action

    p.add_argument("--config", action=config_action(), metavar="FILE", help="take the settings of a configuration file (a run's config.json); flags on the command line win")
    p.add_argument("--tensorboard", action="store_true", help="also write TensorBoard event files into DIR/tb (needs pip install 'hilp[tensorboard]')")
    add_config_arguments(p, AgentConfig, "", "hierarchy")
    add_config_arguments(p, ILPConfig, "ilp", "ilp agent")
    add_config_arguments(p, SDRLConfig, "sdrl", "sdrl agent")
    for name in domain.names():
        try:
            cls = domain.domain_class(name)
        except HilpError:  # a broken plug-in must not break --help; choosing it says why
            continue
        add_config_arguments(p, cls.Settings, _prefix(name), f"{name} domain (with --env {name})")


def _prefix(name: str) -> str:
    return name.replace("_", "-")


def run(args) -> int:
    import sys
    import time

    from hilp.agents import domain
    from hilp.agents.config import config_from_arguments
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.ilp_agent import ILPConfig
    from hilp.agents.sdrl import SDRLConfig
    from hilp.agents.train import Run, TrainConfig, make_agent
    from hilp.logic.errors import InputError

    from hilp.commands._common import SEED_MAX

    if args.episodes < 1:
        raise InputError("--episodes", f"must be at least 1, got {args.episodes}")
    if not 0 <= args.seed <= SEED_MAX:
        raise InputError("--seed", f"a seed lies in [0, {SEED_MAX}], got {str(args.seed)[:40]}")
    from hilp.commands._common import world_inputs
    from hilp.logic.fileio import check_output_folder
    from hilp.logic.errors import OutputError
    from pathlib import Path

    cls = domain.domain_class(args.env)
    world = cls.default_world if args.world is None else args.world
    out = check_output_folder(args.out)
    for given in [args.rules, *world_inputs(world)]:
        if given is not None and Path(given).resolve().parent == out.resolve():
            name = Path(given).name
            if name in ("rules.lp", "rule-changes.txt", "transitions.jsonl", "metrics.csv", "checkpoint.json", "curve.png") or name.startswith("checkpoint-"):
                raise OutputError(f"{given}: is an input, and the run in {args.out} writes its {name}; choose another --out")
    cfg = TrainConfig(env=args.env, world=world, agent=args.agent, episodes=args.episodes, seed=args.seed, from_run=args.from_run, option=args.option, stop_at=args.stop_at, max_env_steps=args.max_env_steps,
                      eval_every=args.eval_every, eval_episodes=args.eval_episodes)
    agent_cfg = config_from_arguments(args, AgentConfig, "")
    ilp_cfg = config_from_arguments(args, ILPConfig, "ilp")
    sdrl_cfg = config_from_arguments(args, SDRLConfig, "sdrl")
    settings = config_from_arguments(args, cls.Settings, _prefix(args.env))
    from hilp.logic.errors import UnsafeInputError

    try:
        agent = make_agent(cfg, agent_cfg, ilp_cfg, args.rules, settings, sdrl_cfg)
    except UnsafeInputError as err:  # train has no --allow-scripts: it never runs a rule file's code
        raise UnsafeInputError(err.where, err.message.replace("(pass --allow-scripts to allow it)", "(hilp train never loads rule files that use it)")) from None
    from hilp.agents import runlog

    if args.tensorboard:
        runlog.check_tensorboard()
    run = Run(agent, cfg, args.out, tensorboard=args.tensorboard)
    fresh = not (args.resume and (Path(args.out) / "checkpoint.json").exists())
    run.start(args.resume)
    if fresh or not (Path(args.out) / "config.json").exists():
        local = lambda p: str(Path(p).resolve()) if p is not None and Path(p).exists() else p  # noqa: E731 (files: absolute, so the config works from anywhere)
        top = {"env": cfg.env, "world": local(cfg.world), "agent": cfg.agent, "episodes": cfg.episodes, "seed": cfg.seed, "rules": local(args.rules), "from": local(args.from_run), "option": cfg.option, "stop-at": cfg.stop_at, "max-env-steps": cfg.max_env_steps, "eval-every": cfg.eval_every, "eval-episodes": cfg.eval_episodes}
        runlog.write_config(args.out, runlog.resolved(top, [("", agent_cfg), ("ilp", ilp_cfg), ("sdrl", sdrl_cfg), (_prefix(args.env), settings)]))
    bar = None
    if not args.no_progress:
        from tqdm import tqdm

        bar = tqdm(total=cfg.episodes, initial=agent.real_episodes, unit="ep", file=sys.stderr, dynamic_ncols=True, disable=None)  # None: off when stderr is no terminal

    def progress(r: Run) -> None:
        if bar is not None:
            bar.update(1)
            bar.set_postfix(success=f"{r.success_rate:.2f}", env_steps=r.agent.env_steps, rules=r.agent.n_rules)

    last = [0.0]

    def steps(n: int) -> None:  # inside an episode, and while pre-training: the env steps move
        bar.set_postfix(success=f"{run.success_rate:.2f}", env_steps=n, rules=agent.n_rules, refresh=False)
        now = time.monotonic()
        if now - last[0] > 0.5:
            bar.refresh()
            last[0] = now

    if bar is not None:
        agent.progress = steps

    try:
        run.train(progress)
    finally:
        run.episode_log.close()
        if bar is not None:
            bar.close()
    from hilp.agents.oracle_option import label

    print(f"{cfg.agent} on {cfg.env}:{cfg.world}{label(cfg.option)}: {agent.real_episodes} real episodes, {agent.env_steps} env steps, "
          f"success over the last {len(run.recent)} real episodes {run.success_rate:.2f}; wrote {args.out}/metrics.csv")
    return 0


"""The flat baseline on MiniGrid: PPO from Stable-Baselines3, frames to 90 % success, resumable.

    pip install -e '.[bench]'        # Stable-Baselines3, a benchmark-only extra
    .venv/bin/python benchmarks/minigrid_ppo.py [--worlds ID ...] [--seeds 0 1 2] [--frames N | --full] [--out DIR]

PPO (``stable_baselines3.PPO``, ``CnnPolicy``) on MiniGrid's own observation image
(``minigrid.wrappers.ImgObsWrapper``: the 7×7×3 egocentric encoding, all seven actions), with the
CNN feature extractor of MiniGrid's training docs (:class:`MinigridFeaturesExtractor`: three 2×2
convolutions of 16, 32 and 64 channels, then a 128-unit layer) and the RL Zoo's MiniGrid PPO
settings (8 envs, 128 steps each a rollout, minibatch 64, 10 epochs, lr 2.5e-4, γ 0.99, λ 0.95,
clip 0.2, no entropy bonus). One torch thread per run.

A frame is one env step of one env. An episode succeeds when MiniGrid rewards it (reward > 0: the
task was done). Frames to 90 % (the issue's criterion, as ``hilp report`` reads it): the frames
spent when the first episode ends after which the last 20 episodes succeeded at 90 % or more;
training stops there. A run that spends its budget first is censored: its budget is a lower bound.
``--full`` takes the issue's budgets (1M frames on DoorKey-8x8, 500k elsewhere); without it a run
is a short measurement (``--frames``, 20,000 by default) that reports frames/s.

Each (world, seed) cell is a folder ``DIR/<world>/seed<k>``: ``episodes.csv`` (frames at the
episode's end, success, length, return), ``checkpoint-<frames>.zip`` with ``state.json`` naming it
(every ``--checkpoint-every`` frames, at a rollout's start; the zip first, the JSON last, each
atomically), and ``result.json`` when the cell is done. A cell with ``result.json`` is skipped
(unless it was censored at a smaller budget than asked now: it goes on), one with a checkpoint
resumes from it (the episodes logged after it are dropped; the envs start new
episodes, seeded from the seed and the resume count, so a resumed run continues rather than
replays). Without Stable-Baselines3 the script says how to install it and exits 2.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import sys
import time
from pathlib import Path

HINT = "the flat PPO baseline needs Stable-Baselines3, a benchmark-only extra: pip install -e '.[bench]' (or pip install 'stable-baselines3==2.9.*')"
TASKS = ("MiniGrid-DoorKey-8x8-v0", "MiniGrid-KeyCorridorS3R3-v0", "MiniGrid-UnlockPickup-v0",
         "MiniGrid-BlockedUnlockPickup-v0", "MiniGrid-MultiRoom-N4-S5-v1")
RATE, WINDOW = 0.9, 20  # the criterion: 90 % of the last 20 episodes


def budget(world: str) -> int:
    """The issue's frame budget: 1M on DoorKey-8x8, 500k elsewhere."""
    return 1_000_000 if world == "MiniGrid-DoorKey-8x8-v0" else 500_000


# PPO settings: the RL Zoo's for MiniGrid (hyperparams/ppo.yml), the CNN of MiniGrid's training docs.
PPO_SETTINGS = dict(n_steps=128, batch_size=64, n_epochs=10, learning_rate=2.5e-4, gamma=0.99, gae_lambda=0.95, clip_range=0.2, ent_coef=0.0)
N_ENVS = 8
FEATURES = 128


def criterion(success: list) -> int | None:
    """The 0-based index of the first episode after which the last WINDOW episodes reach RATE, or None."""
    for i in range(WINDOW - 1, len(success)):
        if sum(success[i - WINDOW + 1:i + 1]) >= RATE * WINDOW - 1e-9:
            return i
    return None


def have_sb3() -> bool:
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        return False
    return True


def make_parts():
    """The SB3 pieces (imported here: the module loads without SB3)."""
    import gymnasium as gym
    import minigrid  # noqa: F401  (registers the ids)
    import torch
    from minigrid.wrappers import ImgObsWrapper
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
    from stable_baselines3.common.vec_env import DummyVecEnv
    from torch import nn

    class MinigridFeaturesExtractor(BaseFeaturesExtractor):
        """MiniGrid's training docs' CNN over the 7×7×3 image: 2×2 convolutions of 16, 32, 64 channels, then a linear layer."""

        def __init__(self, observation_space, features_dim: int = FEATURES):
            super().__init__(observation_space, features_dim)
            self.cnn = nn.Sequential(
                nn.Conv2d(observation_space.shape[0], 16, (2, 2)), nn.ReLU(),
                nn.Conv2d(16, 32, (2, 2)), nn.ReLU(),
                nn.Conv2d(32, 64, (2, 2)), nn.ReLU(),
                nn.Flatten(),
            )
            with torch.no_grad():
                n = self.cnn(torch.as_tensor(observation_space.sample()[None]).float()).shape[1]
            self.linear = nn.Sequential(nn.Linear(n, features_dim), nn.ReLU())

        def forward(self, observations):
            return self.linear(self.cnn(observations))

    def vec_env(world: str, seed: int):
        envs = DummyVecEnv([lambda: Monitor(ImgObsWrapper(gym.make(world))) for _ in range(N_ENVS)])
        envs.seed(seed)
        return envs

    class Logger(BaseCallback):
        """Logs each finished episode; checkpoints at a rollout's start; stops at the criterion."""

        def __init__(self, cell: "Cell"):
            super().__init__()
            self.cell = cell

        def _on_rollout_start(self) -> None:
            self.cell.maybe_checkpoint(self.model)

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                ep = info.get("episode")
                if ep is not None:
                    self.cell.episode(self.num_timesteps, float(ep["r"]), int(ep["l"]))
            return self.cell.reached is None and self.num_timesteps < self.cell.frames

    return MinigridFeaturesExtractor, vec_env, Logger


class Cell:
    """One (world, seed) run in ``folder`` (the module docstring)."""

    def __init__(self, folder: Path, world: str, seed: int, frames: int, every: int):
        self.folder, self.world, self.seed, self.frames, self.every = folder, world, seed, frames, every
        self.rows: list = []  # (frames, success, length, return) per finished episode
        self.reached = None
        self.last_checkpoint = 0
        self.resumes = 0

    @property
    def result_path(self) -> Path:
        return self.folder / "result.json"

    def episode(self, frames: int, ret: float, length: int) -> None:
        self.rows.append((frames, int(ret > 0), length, round(ret, 4)))
        # Episodes come one at a time, so only the window ending at this one can be the first to
        # reach the criterion (checking the whole list each time was quadratic in episodes).
        if self.reached is None and len(self.rows) >= WINDOW:
            if criterion([r[1] for r in self.rows[-WINDOW:]]) is not None:
                self.reached = (frames, len(self.rows))

    def _write(self, name: str, text: str) -> None:
        tmp = self.folder / f".{name}.tmp"
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, self.folder / name)

    def _episodes_csv(self) -> str:
        h = io.StringIO()
        w = csv.writer(h, lineterminator="\n")
        w.writerow(["frames", "success", "length", "return"])
        w.writerows(self.rows)
        return h.getvalue()

    def maybe_checkpoint(self, model, force: bool = False) -> None:
        n = int(model.num_timesteps)
        if n == 0 or (not force and n - self.last_checkpoint < self.every):
            return
        name = f"checkpoint-{n}.zip"
        tmp = self.folder / f".{name}.tmp.zip"
        model.save(str(tmp))
        os.replace(tmp, self.folder / name)
        self._write("episodes.csv", self._episodes_csv())
        self._write("state.json", json.dumps({"checkpoint": name, "frames": n, "episodes": len(self.rows), "resumes": self.resumes}) + "\n")
        for old in self.folder.glob("checkpoint-*.zip"):
            if old.name != name:
                old.unlink(missing_ok=True)
        self.last_checkpoint = n

    def load(self):
        """(checkpoint path or None): the state a killed run left, its episodes read back."""
        state_path = self.folder / "state.json"
        if not state_path.is_file():
            return None
        state = json.loads(state_path.read_text(encoding="utf-8"))
        with open(self.folder / "episodes.csv", newline="", encoding="utf-8") as h:
            rows = list(csv.reader(h))[1:1 + int(state["episodes"])]
        for f, s, length, ret in rows:
            self.episode(int(f), float(ret), int(length))
        self.last_checkpoint = int(state["frames"])
        self.resumes = int(state["resumes"]) + 1
        return self.folder / state["checkpoint"]


def run_cell(folder: Path, world: str, seed: int, frames: int, every: int) -> dict:
    """Train (or resume, or read back) one cell; its result."""
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO

    cell = Cell(folder, world, seed, frames, every)
    if cell.result_path.is_file():
        done = json.loads(cell.result_path.read_text(encoding="utf-8"))
        if done["reached"] or done["budget"] >= frames:
            return done | {"skipped": True}
        cell.result_path.unlink()  # censored at a smaller budget: go on from its last checkpoint
    folder.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    Extractor, vec_env, Logger = make_parts()
    checkpoint = cell.load()
    envs = vec_env(world, seed * 1000 + cell.resumes)
    if checkpoint is None:
        model = PPO("CnnPolicy", envs, seed=seed, device="cpu", verbose=0,
                    policy_kwargs=dict(features_extractor_class=Extractor, features_extractor_kwargs=dict(features_dim=FEATURES)), **PPO_SETTINGS)
    else:
        model = PPO.load(str(checkpoint), env=envs, device="cpu", custom_objects={"policy_kwargs": dict(features_extractor_class=Extractor, features_extractor_kwargs=dict(features_dim=FEATURES))})
        model.set_random_seed(seed * 1000 + cell.resumes)
    start = int(model.num_timesteps)
    t0 = time.perf_counter()
    if cell.reached is None and start < frames:
        model.learn(total_timesteps=frames - start, callback=Logger(cell), reset_num_timesteps=False, progress_bar=False)
    seconds = time.perf_counter() - t0
    done = int(model.num_timesteps)
    cell.maybe_checkpoint(model, force=True)
    result = {
        "world": world, "seed": seed, "budget": frames, "frames": done, "episodes": len(cell.rows),
        "reached": cell.reached is not None,
        "frames_to_90": cell.reached[0] if cell.reached else None, "episodes_to_90": cell.reached[1] if cell.reached else None,
        "frames_per_s_this_process": round((done - start) / seconds, 1) if seconds > 0 else None,
        "resumes": cell.resumes, "sb3": stable_baselines3.__version__, "torch": torch.__version__, "torch_threads": torch.get_num_threads(),
        "success_last_20": round(sum(r[1] for r in cell.rows[-WINDOW:]) / max(1, len(cell.rows[-WINDOW:])), 3),
    }
    if cell.reached is not None or done >= frames:
        cell._write("result.json", json.dumps(result, indent=1) + "\n")
    return result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", nargs="+", default=[TASKS[0]], metavar="ID", help=f"MiniGrid env ids (default {TASKS[0]}; 'all': the five tasks)")
    ap.add_argument("--seeds", nargs="+", type=int, default=[0], metavar="S", help="seeds, one run each (default 0)")
    ap.add_argument("--frames", type=int, default=20_000, metavar="N", help="frames per run: a short measurement (default 20000)")
    ap.add_argument("--full", action="store_true", help="the issue's budgets instead of --frames: 1M frames on DoorKey-8x8, 500k elsewhere")
    ap.add_argument("--checkpoint-every", type=int, default=50_000, metavar="N", help="frames between checkpoints (default 50000)")
    ap.add_argument("--out", default="runs/minigrid-ppo", metavar="DIR", help="the folder of the cells (default runs/minigrid-ppo)")
    args = ap.parse_args(argv)
    if not have_sb3():
        print(f"benchmarks/minigrid_ppo.py: {HINT}", file=sys.stderr)
        return 2
    worlds = list(TASKS) if args.worlds == ["all"] else args.worlds
    import gymnasium as gym
    import minigrid  # noqa: F401

    for w in worlds:
        if not w.startswith("MiniGrid-") or w not in gym.registry:
            print(f"benchmarks/minigrid_ppo.py: --worlds: {w!r} is not a registered MiniGrid env id", file=sys.stderr)
            return 2
    if args.frames < 1 or args.checkpoint_every < 1:
        print("benchmarks/minigrid_ppo.py: --frames and --checkpoint-every must be at least 1", file=sys.stderr)
        return 2
    print("| task | seed | frames to 90 % | episodes | frames run | frames/s (this process) | note |")
    print("|---|---|---|---|---|---|---|")
    for w in worlds:
        for s in args.seeds:
            frames = budget(w) if args.full else args.frames
            r = run_cell(Path(args.out) / w / f"seed{s}", w, s, frames, args.checkpoint_every)
            to90 = f"{r['frames_to_90']:,}" if r["reached"] else f"≥ {r['frames']:,}"
            note = "skipped (done)" if r.get("skipped") else (f"resumed {r['resumes']}×" if r["resumes"] else "")
            fps = r["frames_per_s_this_process"]
            print(f"| {w} | {s} | {to90} | {r['episodes']} | {r['frames']:,} | {'' if fps is None else f'{fps:,.0f}'} | {note} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""barn-train's configuration: a TOML file of sections [run], [vae], [fixed], [pt], [rc],
[pt2], [validate] and [eval], each a frozen dataclass whose fields carry their default, help
text and range, checked once before any work starts.

A key that is not known, a value of the wrong type or out of its range raises ConfigError
naming `section.key`, what it got and what it takes. The defaults are the paper-scale run's
choices; `configs/paper.toml` and `configs/demo.toml` set what differs.
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys
from typing import Any, TypeVar

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # type: ignore[import-not-found, unused-ignore]


class ConfigError(ValueError):
    """A bad barn-train config: names the key and what is wrong with it."""


@dataclasses.dataclass(frozen=True)
class Key:
    """What a setting takes: its default, what it means, its bounds or its choices."""

    default: Any
    help: str
    low: float | None = None  # numbers: inclusive bounds
    high: float | None = None
    choices: tuple[str, ...] | None = None


def setting(default: Any, help: str, *, low: float | None = None, high: float | None = None,
            choices: tuple[str, ...] | None = None) -> Any:
    """A dataclass field holding its Key as metadata (a list default is copied per instance)."""
    key = Key(default, help, low, high, choices)
    if isinstance(default, list):
        return dataclasses.field(default_factory=lambda: list(default), metadata={"key": key})
    return dataclasses.field(default=default, metadata={"key": key})


@dataclasses.dataclass(frozen=True)
class RunSettings:
    """[run]: what every stage shares."""

    profile: str = setting("gazebo", "simulator profile (gazebo: BARN-in-Gazebo fidelity; ideal)",
                           choices=("gazebo", "ideal"))
    planner: str = setting("teb", "the local planner tuned: teb (the seed paper's) or dwa (BARN's baseline, the one "
                           "APPLR tunes; the tuned set follows it)", choices=("teb", "dwa"))
    world_set: str = setting("barn:fit", "worlds the policies train on (see barn-worlds)")
    data_dir: str = setting("", "the BARN dataset (default $BARN_DATA_DIR)")
    workers: int = setting(2, "barn-server worker processes", low=1, high=256)
    torch_threads: int = setting(1, "torch intra-op threads of the learner", low=1, high=256)
    laser_noise: bool = setting(True, "Gaussian laser noise in training and evaluation")
    overlap: bool = setting(True, "env collection overlapped with learning (a round of gradient steps runs "
                            "while the envs step)")
    checkpoint_minutes: float = setting(5.0, "minutes between a TD3 stage's checkpoints (what --resume goes on "
                                        "from)", low=0.0, high=1e6)


@dataclasses.dataclass(frozen=True)
class VaeSettings:
    """[vae]: the scan VAE and the scans it learns from."""

    scans: int = setting(20000, "laser scans to collect (the default stack driving; at least 2: one held out)",
                         low=2)
    world_sets: list[str] = setting(["barn:fit", "gen:10000:200"], "world sets the scans come from (an equal "
                                    "share each)")
    envs: int = setting(16, "envs collecting at once", low=1, high=256)
    latent: int = setting(32, "size of the local scene vector (the VAE latent)", low=1, high=720)
    hidden: list[int] = setting([256], "hidden layer widths of the encoder (the decoder mirrors them)")
    epochs: int = setting(30, "passes over the training scans", low=1)
    batch_size: int = setting(256, "minibatch size", low=1, high=65536)
    learning_rate: float = setting(1e-3, "Adam learning rate", low=1e-7, high=1.0)
    beta: float = setting(1.0, "weight of the KL term (1: the VAE of Kingma & Welling)", low=0.0, high=100.0)
    held_out: float = setting(0.1, "share of the scans kept out of training for the reconstruction error",
                              low=0.01, high=0.5)


@dataclasses.dataclass(frozen=True)
class FixedSettings:
    """[fixed]: the search for the best constant setting."""

    world_set: str = setting("barn:fit", "training worlds the constant setting is searched on")
    runs: int = setting(1, "runs per world for each candidate", low=1, high=100)
    population: int = setting(8, "CMA-ES candidates per generation", low=2, high=256)
    generations: int = setting(6, "CMA-ES generations", low=1, high=1000)
    sigma: float = setting(0.5, "CMA-ES initial step size, in action units ([-1, 1])", low=0.01, high=2.0)
    finalists: int = setting(3, "best candidates of the search re-run on [validate]'s worlds, the best of "
                             "which is the fixed setting", low=1, high=64)
    jobs: int = setting(2, "barn-eval worker processes", low=1, high=256)


@dataclasses.dataclass(frozen=True)
class HeadroomSettings:
    """[headroom]: what a scene-aware setting could gain over the best constant one."""

    candidates: int = setting(8, "the fixed stage's best distinct settings (by their search score) run as "
                              "candidates, with the untuned one", low=1, high=256)
    grid: list[str] = setting([], "instead, a grid of settings: one 'parameter=v1,v2,...' per tuned parameter "
                              "to vary (the others at the untuned values); [] takes the fixed stage's")
    runs: int = setting(4, "runs per world on [validate]'s worlds (half choose, half score)", low=2, high=100)
    shrinkage: float = setting(0.25, "weight of a world's own runs in its shrunk choice (the rest on the "
                               "candidate's mean over every world): a stated choice, 1 = none", low=0.0,
                               high=1.0)
    eval_oracle: bool = setting(True, "run every candidate on [eval]'s worlds too, for Table I's per-world best "
                                "constant (an oracle)")
    jobs: int = setting(2, "barn-eval worker processes", low=1, high=256)


@dataclasses.dataclass(frozen=True)
class Td3Settings:
    """The TD3 settings of the three learning stages. Defaults are TD3's own (Fujimoto et al.
    2018 and its reference implementation: lr 3e-4, batch 256, tau 0.005, policy delay 2,
    target noise 0.2 clipped at 0.5, 256 x 256 networks, gamma 0.99) or, where TD3 leaves it
    open, the APPLR tuners' (Daffan/ros_jackal configs: n-step 4, exploration noise 0.2
    decayed to 0.05, a buffer of 2e5, one gradient step per env step); configs/paper.toml
    says which it keeps."""

    algo: str = setting("sb3", "the TD3 implementation: sb3 (stable-baselines3) or torchrl",
                        choices=("sb3", "torchrl"))
    steps: int = setting(20000, "env steps of the stage (all envs together)", low=1)
    envs: int = setting(8, "server-side envs stepped as one batch", low=1, high=256)
    learning_starts: int = setting(1000, "env steps before learning (acted by `warmup`)", low=0)
    warmup: str = setting("random", "what acts before learning starts: random (uniform actions) or policy (the "
                          "initial weights with the exploration noise)", choices=("random", "policy"))
    gradient_steps_ratio: float = setting(1.0, "gradient steps per env step (the learner's share of the time)",
                                          low=1e-3, high=16.0)
    batch_size: int = setting(256, "minibatch size", low=1, high=65536)
    buffer_size: int = setting(200000, "replay buffer capacity (transitions)", low=1)
    net: list[int] = setting([256, 256], "hidden layer widths of actor and critics")
    learning_rate: float = setting(3e-4, "Adam learning rate of actor and critics", low=1e-7, high=1.0)
    gamma: float = setting(0.99, "discount factor", low=0.0, high=1.0)
    n_steps: int = setting(1, "n-step returns (1: TD3's one-step targets)", low=1, high=100)
    tau: float = setting(0.005, "target network soft-update rate", low=0.0, high=1.0)
    action_noise: float = setting(0.1, "std of the Gaussian exploration noise at the stage's start, in action "
                                  "units ([-1, 1])", low=0.0, high=2.0)
    action_noise_final: float = setting(-1.0, "its std at the stage's end, reached linearly (negative: constant "
                                        "action_noise)", low=-1.0, high=2.0)
    noise_hold: int = setting(1, "env steps one exploration draw is held for, per env, and drawn afresh when the "
                              "env's episode ends (1: TD3's fresh draw every step)", low=1, high=1000)
    policy_delay: int = setting(2, "critic updates per actor update (TD3)", low=1, high=100)
    actor_starts: int = setting(0, "gradient steps that train the critics alone before the actor learns (0: "
                                "both from the first)", low=0)
    target_noise: float = setting(0.2, "std of the target policy smoothing noise", low=0.0, high=2.0)
    target_noise_clip: float = setting(0.5, "clip of the target policy smoothing noise", low=0.0, high=2.0)
    validate_every: int = setting(0, "env steps between validations of the whole stack on [validate] (0: "
                                  "none)", low=0)
    select: str = setting("best", "the policy the stage exports: best (the best validation score; the last "
                          "weights without validation) or last", choices=("best", "last"))


@dataclasses.dataclass(frozen=True)
class TuningStageSettings(Td3Settings):
    """[pt] and [pt2]: TD3 on the tuning face, with the face's options the stage sets."""

    observe: list[str] = setting([], "extra observation keys besides the scan latent (tuning face: goal, "
                                 "velocity, params, stuck_for, time)")
    critic_observe: list[str] = setting([], "observation keys only the critics see, after the actor's state (the "
                                        "same keys as observe; sb3 only): the exported actor reads the scan latent "
                                        "and observe alone")
    stuck_seconds: float = setting(0.0, "the tuning face's stuck ending: every plan infeasible this long with "
                                   "the robot at rest ends the episode (terminated, with the step penalties left "
                                   "until the time limit); 0: off", low=0.0, high=100.0)
    timeout_terminates: bool = setting(True, "the 100 s limit ends an episode as terminated (a failure, as BARN "
                                       "scores it); false: truncated and bootstrapped")
    init: str = setting("random", "the actor's start: random (TD3's initialisation) or fixed (its output layer "
                        "set to give the fixed stage's setting in every state, and to vary little with the state "
                        "at first)", choices=("random", "fixed"))
    action: str = setting("absolute", "what the actor outputs: absolute (the face's action, the paper's) or "
                          "residual (an offset from the fixed stage's setting, of at most residual_scale either "
                          "way; the exported policy adds the setting back)", choices=("absolute", "residual"))
    residual_scale: float = setting(0.25, "with action = residual: the largest offset, in action units (the action "
                                    "box is [-1, 1]): a stated choice", low=0.01, high=2.0)
    r_arrival: float = setting(20.0, "the tuning face's reward on reaching the goal (the paper's 20)",
                               low=-10000.0, high=10000.0)
    r_collision: float = setting(-20.0, "its reward on a collision (the paper's -20)", low=-10000.0, high=10000.0)
    w_progress: float = setting(1.0, "its weight of the progress toward the goal, per m (the paper's 1)",
                                low=-1000.0, high=1000.0)
    step_penalty: float = setting(-1.0, "its reward added every 1 s step, so a timeout costs 100 of them (the "
                                  "paper's -1)", low=-1000.0, high=1000.0)


@dataclasses.dataclass(frozen=True)
class CompensationStageSettings(Td3Settings):
    """[rc]: TD3 on the compensation face, with the face's options the stage sets."""

    w_effort: float = setting(0.0, "the compensation face's effort weight on |a|^2 (negative; 0: the paper's "
                              "reward)", low=-100.0, high=0.0)
    reward_pose: str = setting("estimate", "the poses the compensation face's tracking reward measures: estimate "
                               "(the stack's localisation, the paper's) or true (the simulator's; training only)",
                               choices=("estimate", "true"))
    init: str = setting("random", "the actor's start: random (TD3's initialisation) or zero (its output layer set "
                        "to give no feedback in every state, and to vary little with the state at first: the "
                        "residual starts as the feedforward alone)", choices=("random", "zero"))
    w_progress: float = setting(0.0, "the compensation face's weight of the step's progress toward the goal, per m "
                                "(0: the paper's reward)", low=0.0, high=1000.0)
    feedback_without_band: bool = setting(False, "the feedback also acts while the planner has no valid "
                                          "trajectory (the stack then commands a stop; the feedback alone moves "
                                          "the robot, with no tracking term): in training and, recorded in the "
                                          "policy, wherever it runs; false: the paper's stack")


@dataclasses.dataclass(frozen=True)
class ValidateSettings:
    """[validate]: the held-out worlds the stages are validated on."""

    world_set: str = setting("barn:val", "held-out training worlds of the validation runs (never the test set)")
    runs: int = setting(10, "runs per world (the same seeds every validation: the runs pair up)", low=1,
                        high=100)
    jobs: int = setting(2, "barn-eval worker processes", low=1, high=256)


@dataclasses.dataclass(frozen=True)
class EvalSettings:
    """[eval]: Table I's worlds."""

    world_set: str = setting("barn:test", "worlds of Table I")
    runs: int = setting(10, "runs per world (the BARN challenge runs 10)", low=1, high=1000)
    jobs: int = setting(2, "barn-eval worker processes", low=1, high=256)


@dataclasses.dataclass(frozen=True)
class Config:
    """A whole barn-train config: one settings object per section."""

    run: RunSettings = dataclasses.field(default_factory=RunSettings)
    vae: VaeSettings = dataclasses.field(default_factory=VaeSettings)
    fixed: FixedSettings = dataclasses.field(default_factory=FixedSettings)
    headroom: HeadroomSettings = dataclasses.field(default_factory=HeadroomSettings)
    pt: TuningStageSettings = dataclasses.field(default_factory=TuningStageSettings)
    rc: CompensationStageSettings = dataclasses.field(default_factory=CompensationStageSettings)
    pt2: TuningStageSettings = dataclasses.field(default_factory=TuningStageSettings)
    validate: ValidateSettings = dataclasses.field(default_factory=ValidateSettings)
    eval: EvalSettings = dataclasses.field(default_factory=EvalSettings)

    def section(self, name: str) -> Any:
        """The settings of section `name`."""
        return getattr(self, name)

    def td3(self, stage: str) -> Td3Settings:
        """A TD3 stage's settings (pt, rc or pt2)."""
        settings = self.section(stage)
        assert isinstance(settings, Td3Settings)
        return settings


SECTIONS: dict[str, type] = {"run": RunSettings, "vae": VaeSettings, "fixed": FixedSettings,
                             "headroom": HeadroomSettings, "pt": TuningStageSettings, "rc": CompensationStageSettings,
                             "pt2": TuningStageSettings, "validate": ValidateSettings, "eval": EvalSettings}
TD3_STAGES = ("pt", "rc", "pt2")
OBSERVE_KEYS = ("goal", "velocity", "params", "stuck_for", "time")


def keys(section_type: type) -> dict[str, Key]:
    """A section's keys in order, each with what it takes."""
    return {f.name: f.metadata["key"] for f in dataclasses.fields(section_type)}


SCHEMA: dict[str, dict[str, Key]] = {name: keys(kind) for name, kind in SECTIONS.items()}
TD3_KEYS = keys(Td3Settings)


def as_dict(settings: Any) -> dict[str, Any]:
    """A section's values by key, in order (lists copied)."""
    return {f.name: (list(v) if isinstance(v := getattr(settings, f.name), list) else v)
            for f in dataclasses.fields(settings)}


def replaced(config: Config, section: str, **values: Any) -> Config:
    """The config with some of a section's values changed (unchecked: from_dict checks what
    a file holds, to_toml of the result reads back through it)."""
    return dataclasses.replace(config, **{section: dataclasses.replace(config.section(section), **values)})


def _check_value(where: str, key: Key, value: Any) -> Any:
    default = key.default
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {value!r}")
        return value
    if isinstance(default, (int, float)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        if isinstance(default, int) and not isinstance(value, int):
            raise ConfigError(f"{where}: expected a whole number, got {value!r}")
        if (key.low is not None and value < key.low) or (key.high is not None and value > key.high):
            raise ConfigError(f"{where}: {value!r} is outside [{key.low}, {key.high}]")
        return type(default)(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
        if key.choices and value not in key.choices:
            raise ConfigError(f"{where}: {value!r} is not one of {', '.join(key.choices)}")
        return value
    if isinstance(default, list):
        if not isinstance(value, list):
            raise ConfigError(f"{where}: expected a list, got {value!r}")
        if default and isinstance(default[0], int):  # layer widths (net, hidden)
            if not value or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 or v > 65536 for v in value):
                raise ConfigError(f"{where}: expected a non-empty list of layer widths (1..65536), got {value!r}")
        elif any(not isinstance(v, str) for v in value):
            raise ConfigError(f"{where}: expected a list of strings, got {value!r}")
        return list(value)
    raise AssertionError(f"no check for {where}")  # pragma: no cover


Section = TypeVar("Section")


def _section(kind: type[Section], name: str, given: Any, source: str) -> Section:
    if not isinstance(given, dict):
        raise ConfigError(f"{source}: [{name}] must be a table, got {given!r}")
    schema = keys(kind)
    bad = sorted(set(given) - set(schema))
    if bad:
        raise ConfigError(f"{source}: unknown key {name}.{bad[0]} (known: {', '.join(sorted(schema))})")
    values = {key: _check_value(f"{source}: {name}.{key}", spec, given.get(key, spec.default))
              for key, spec in schema.items()}
    return kind(**values)


def from_dict(raw: dict[str, Any], source: str = "config") -> Config:
    """The checked config with every default filled in; raises ConfigError."""
    unknown = sorted(set(raw) - set(SECTIONS))
    if unknown:
        raise ConfigError(f"{source}: unknown section [{unknown[0]}] (known: {', '.join(SECTIONS)})")
    config = Config(**{name: _section(kind, name, raw.get(name, {}), source) for name, kind in SECTIONS.items()})
    for stage in ("pt", "pt2"):
        settings = config.section(stage)
        for key in ("observe", "critic_observe"):
            names = getattr(settings, key)
            for name in names:
                if name not in OBSERVE_KEYS:
                    raise ConfigError(f"{source}: {stage}.{key}: unknown key {name!r} (known: "
                                      f"{', '.join(OBSERVE_KEYS)})")
            if len(set(names)) != len(names):
                raise ConfigError(f"{source}: {stage}.{key}: a key is named twice in {names!r}")
        both = sorted(set(settings.observe) & set(settings.critic_observe))
        if both:
            raise ConfigError(f"{source}: {stage}.critic_observe: {both[0]!r} is in observe already (the actor's "
                              "inputs reach the critics anyway)")
        if settings.critic_observe and settings.algo == "torchrl":
            raise ConfigError(f"{source}: {stage}.critic_observe: an asymmetric critic trains with sb3 only")
    for stage in TD3_STAGES:
        settings = config.td3(stage)
        if settings.algo == "torchrl" and stage != "pt":
            raise ConfigError(f"{source}: {stage}.algo: torchrl trains the pt stage only; use sb3")
        if settings.algo == "torchrl" and (settings.validate_every or settings.n_steps != 1):
            raise ConfigError(f"{source}: {stage}.algo: torchrl runs plain TD3 (no validate_every, n_steps 1); "
                              "use sb3")
    for stage in ("pt", "pt2"):
        settings = config.section(stage)
        if settings.action == "residual" and settings.algo == "torchrl":
            raise ConfigError(f"{source}: {stage}.action: residual actions train with sb3 only")
    for key in ("action", "residual_scale"):
        if getattr(config.pt2, key) != getattr(config.pt, key):
            raise ConfigError(f"{source}: pt2.{key} must equal pt.{key} (pt2 starts from the pt weights)")
    if config.pt2.init != "random":
        raise ConfigError(f"{source}: pt2.init: pt2 starts from pt's weights (init applies to pt)")
    for key in ("observe", "critic_observe"):
        if getattr(config.pt2, key) != getattr(config.pt, key):
            raise ConfigError(f"{source}: pt2.{key} must equal pt.{key} (pt2 starts from the pt weights)")
    if config.pt2.net != config.pt.net:
        raise ConfigError(f"{source}: pt2.net must equal pt.net (pt2 starts from the pt weights)")
    if not config.vae.world_sets:
        raise ConfigError(f"{source}: vae.world_sets must name at least one world set")
    for entry in config.headroom.grid:
        name, _, values = entry.partition("=")
        try:
            parsed = [float(v) for v in values.split(",")] if values else []
        except ValueError:
            parsed = []
        if not name.strip() or not parsed:
            raise ConfigError(f"{source}: headroom.grid: expected 'parameter=v1,v2,...', got {entry!r}")
    return config


def check_world_sets(config: Config, source: str, keys_to_check: list[tuple[str, str]]) -> None:
    """Every world set named by the given (section, key)s, checked by barn-worlds (the grammar
    the server and barn-eval read, and the dataset a barn: set needs) before any work; raises
    ConfigError naming `section.key`."""
    import os
    import subprocess

    from barn_gym.pipeline.tools import find_tool

    tool = str(find_tool("barn-worlds"))
    data_dir = config.run.data_dir or os.environ.get("BARN_DATA_DIR", "")
    checked: dict[str, str] = {}
    for section, key in keys_to_check:
        value = getattr(config.section(section), key)
        for name in value if isinstance(value, list) else [value]:
            if name not in checked:
                command = [tool, "--worlds", name, "check"] + (["--data", data_dir] if data_dir else [])
                result = subprocess.run(command, capture_output=True, text=True)
                checked[name] = "" if result.returncode == 0 else (result.stderr.strip() or result.stdout.strip())
            if checked[name]:
                message = checked[name].removeprefix("barn-worlds: ")
                raise ConfigError(f"{source}: {section}.{key}: {message}")


def load(path: str | pathlib.Path) -> Config:
    path = pathlib.Path(path)
    try:
        raw = tomllib.loads(path.read_text())
    except OSError as error:
        raise ConfigError(f"{path}: cannot read ({error.strerror})") from error
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: not valid TOML ({error})") from error
    return from_dict(raw, str(path))


def to_toml(config: Config) -> str:
    """The full config (defaults included) as TOML, saved beside a run's artefacts."""
    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)
    lines = []
    for section in SECTIONS:
        lines.append(f"[{section}]")
        lines += [f"{k} = {value(v)}" for k, v in as_dict(config.section(section)).items()]
        lines.append("")
    return "\n".join(lines)


BUILTIN_CONFIGS = ("demo", "paper", "dyna", "applr")


def builtin(name: str) -> pathlib.Path:
    """A config shipped with the package (configs/paper.toml, configs/demo.toml)."""
    return pathlib.Path(__file__).resolve().parents[1] / "configs" / f"{name}.toml"

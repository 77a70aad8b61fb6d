"""The sweep file: a base scenario, axes over dotted scenario paths, Monte Carlo members.

    name: paper-ensemble
    base: ../paper.yaml                 # relative to the sweep file
    seed: 2025                          # the sweep seed: every random draw below
    set: {duration_s: 40.0}             # changes to every member
    plants: [analytic, jsbsim]          # axes of the build options (default: the scenario's)
    triggers: [fixed, relative]
    controllers: [ptetc]
    axes:                               # a grid (values, range) or random (uniform, normal, choice)
      - {path: triggers.thrust_N.a_rel, values: [0.3, 0.6]}
      - {path: triggers.thrust_N.a_abs, range: {start: 0.5, stop: 2.0, num: 4}}
      - {path: uavs.0.V_mps, uniform: [19.5, 20.5]}
    samples: 4                          # joint draws of the random axes
    members:                            # per point: Monte Carlo members
      count: 100
      perturb: {"uavs.*.V_mps": {normal: 1.0e-6}}   # added to the value; '*' every list item
      nominal: true                     # member 0: the base scenario unperturbed
    logs: {every: 100}                  # a decimated log per member (Parquet)

Points are the product plants x controllers x triggers x grid axes x samples; each
point has ``members.count`` members. Member j has the same seed (written to
``members.seed_path``) and the same perturbations at every point (common random
numbers), so members compare in pairs across triggers and plants. All draws come from
``world.randomness.stream(seed, purpose, index)``.
"""

from __future__ import annotations

import copy
import itertools
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ptetc_fdm.control.laws import BUILTIN, LawError, resolve
from ptetc_fdm.data import is_name, named_file
from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.scenario import schema
from ptetc_fdm.scenario.schema import Count, Flag, Scenario
from ptetc_fdm.world.randomness import stream
from ptetc_fdm.yamlfile import bad_numbers, read_mapping

PLANTS = ("analytic", "jsbsim")
TRIGGERS = ("periodic", "fixed", "relative")
RANDOM_KINDS = ("uniform", "normal", "choice")
#: Scenario paths that the build options override: given by these keys of the sweep file.
BUILD_PATHS = {"plant": "plants", "triggers.kind": "triggers", "controller.law": "controllers"}


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Range(_Strict):
    """Evenly spaced values from ``start`` to ``stop`` (both included): ``num`` of them, or
    every ``step``."""
    start: float = Field(description="first value")
    stop: float = Field(description="last value (included)")
    num: Count | None = Field(default=None, ge=2, le=10_000, description="how many values")
    step: float | None = Field(default=None, gt=0.0, description="spacing (stop included when it falls on it)")

    @model_validator(mode="after")
    def _one(self):
        if (self.num is None) == (self.step is None):
            raise ValueError("give exactly one of num and step")
        return self

    def values(self) -> list[float]:
        if self.num is not None:
            return [float(v) for v in np.linspace(self.start, self.stop, self.num)]
        n = int(np.floor(abs(self.stop - self.start) / self.step * (1 + 1e-12))) + 1
        if n > 10_000:
            raise ValueError(f"{n} values: at most 10000")
        sign = 1.0 if self.stop >= self.start else -1.0
        return [float(self.start + sign * i * self.step) for i in range(n)]


class Normal(_Strict):
    mean: float = Field(description="mean")
    sd: float = Field(gt=0.0, description="standard deviation")


class Axis(_Strict):
    """One axis over a dotted scenario path: a grid (``values`` or ``range``) or a random
    draw (``uniform: [low, high]``, ``normal: {mean, sd}``, ``choice: [...]``)."""
    path: str = Field(min_length=1, description="dotted scenario path (docs/api.md), e.g. triggers.thrust_N.a_rel")
    values: list[Any] | None = Field(default=None, min_length=1, description="the values, in order")
    range: Range | None = Field(default=None, description="evenly spaced values")
    uniform: tuple[float, float] | None = Field(default=None, description="random: [low, high)")
    normal: Normal | None = Field(default=None, description="random: normal")
    choice: list[Any] | None = Field(default=None, min_length=1, description="random: one of these, equally likely")

    @model_validator(mode="after")
    def _one(self):
        given = [k for k in ("values", "range", *RANDOM_KINDS) if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of values, range, uniform, normal, choice"
                             + (f" (got {', '.join(given)})" if given else ""))
        if self.uniform is not None and not self.uniform[0] < self.uniform[1]:
            raise ValueError(f"uniform: low < high needed (got {list(self.uniform)})")
        return self

    @property
    def random(self) -> bool:
        return any(getattr(self, k) is not None for k in RANDOM_KINDS)

    def grid(self) -> list:
        return list(self.values) if self.values is not None else self.range.values()

    def draw(self, seed: int, sample: int):
        rng = stream(seed, "sweep-axis " + self.path, sample)
        if self.uniform is not None:
            return float(rng.uniform(*self.uniform))
        if self.normal is not None:
            return float(rng.normal(self.normal.mean, self.normal.sd))
        return self.choice[int(rng.integers(len(self.choice)))]


class Perturbation(_Strict):
    """Added to a member's value: normal with standard deviation ``normal``, or uniform
    within +- ``uniform``."""
    normal: float | None = Field(default=None, gt=0.0, description="standard deviation, in the path's unit")
    uniform: float | None = Field(default=None, gt=0.0, description="half width, in the path's unit")

    @model_validator(mode="after")
    def _one(self):
        if (self.normal is None) == (self.uniform is None):
            raise ValueError("give exactly one of normal and uniform")
        return self

    def draw(self, rng: np.random.Generator) -> float:
        if self.normal is not None:
            return float(rng.normal(0.0, self.normal))
        return float(rng.uniform(-self.uniform, self.uniform))


class Members(_Strict):
    """Monte Carlo members per point."""
    count: Count = Field(default=1, ge=1, le=100_000, description="members per point")
    seed_path: str = Field(default="seed", description="scenario path given each member's seed "
                           "(noise, turbulence: every random effect of the scenario)")
    perturb: dict[str, Perturbation] = Field(default_factory=dict, description="dotted path ('*': every "
                                             "list item) -> perturbation added to its value")
    nominal: Flag = Field(default=False, description="member 0 is the base scenario itself: its seed, "
                          "no perturbation (the single run beside the ensemble)")


class Logs(_Strict):
    """A decimated log per member, in DIR/logs/<key>.parquet."""
    every: Count = Field(ge=1, description="keep every k-th logged step")


class SweepFile(_Strict):
    """A sweep file (docs/sweeps.md)."""
    name: str = Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}$", description="name of the sweep")
    description: str = Field(default="", description="free text")
    base: str = Field(description="the base scenario file, relative to the sweep file, or a shipped "
                      "scenario's name ('paper')")
    seed: Count = Field(default=0, ge=0, description="the sweep seed: random axes, member seeds, perturbations")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted path -> value, for every member")
    plants: list[Literal["analytic", "jsbsim"]] | None = Field(default=None, min_length=1,
                                                               description="default: the scenario's plant")
    triggers: list[Literal["periodic", "fixed", "relative"]] | None = Field(
        default=None, min_length=1, description="default: the scenario's triggers.kind")
    controllers: list[str] | None = Field(
        default=None, min_length=1, description="laws by name, as controller.law (docs/controllers.md); "
        "default: the scenario's controller.law")
    axes: list[Axis] = Field(default_factory=list, description="axes over scenario paths")
    samples: Count | None = Field(default=None, ge=1, le=100_000, description="joint draws of the random axes")
    members: Members = Field(default_factory=Members, description="Monte Carlo members per point")
    logs: Logs | None = Field(default=None, description="a decimated log per member")

    @model_validator(mode="after")
    def _samples(self):
        has_random = any(a.random for a in self.axes)
        if has_random and self.samples is None:
            raise ValueError("samples: required with a random axis (uniform, normal, choice)")
        if self.samples is not None and not has_random:
            raise ValueError("samples: only with a random axis")
        paths = [a.path for a in self.axes]
        for path, key in BUILD_PATHS.items():
            if path in paths or path in self.set:
                raise ValueError(f"{'axes' if path in paths else 'set'}: {path} is given by '{key}:' "
                                 f"(the build option), not as a path")
        twice = sorted({p for p in paths if paths.count(p) > 1})
        if twice:
            raise ValueError(f"axes: path given twice: {', '.join(twice)}")
        both = sorted(set(paths) & set(self.set))
        if both:        # the axis would replace the set: value at every point, silently
            raise ValueError(f"set: {', '.join(both)} is also an axis (give it in one place)")
        return self


class Member(NamedTuple):
    """One member: its place, the scenario it flies and how, and the values that make it."""
    index: int
    point: int
    member: int
    plant: str
    trigger: str
    controller: str
    scenario: Scenario
    values: dict        # column -> value: every axis, the seed, every perturbation


class Sweep(NamedTuple):
    spec: SweepFile
    source: str
    base: Scenario


def load(path: str | Path, changes: dict | None = None) -> Sweep:
    """Read and check a sweep file and its base scenario.

    Parameters
    ----------
    path : str or Path
        The sweep file (YAML), or a shipped sweep's name ('paper-ensemble').
    changes : dict, optional
        Given on the command line, applied to the file before it is checked:
        'set' (merged into the file's ``set:``), 'plants' and 'controllers' (lists) and
        'members.count'.

    Returns
    -------
    Sweep
        The checked file, its path and the base scenario (with ``set`` applied).

    Raises
    ------
    ConfigError
        One line per problem, naming the file and the field.
    """
    path = named_file(path, "scenarios/sweeps")         # or a shipped sweep by name
    raw = read_mapping(path, "sweep file")
    src = str(path)
    changes = changes or {}
    if "set" in changes:
        raw["set"] = {**(raw.get("set") if isinstance(raw.get("set"), dict) else {}), **changes["set"]}
    for key in ("plants", "controllers"):
        if key in changes:
            raw[key] = list(changes[key])
    if "members.count" in changes:
        raw["members"] = {**(raw.get("members") if isinstance(raw.get("members"), dict) else {}),
                          "count": changes["members.count"]}
    numbers = bad_numbers(raw)
    if numbers:
        raise_all(ConfigError(src, schema._field_path(loc) if loc else "", why) for loc, why in numbers)
    try:
        spec = SweepFile.model_validate(raw)
    except ValidationError as exc:
        problems = {}
        for err in exc.errors():
            field, reason = schema._field_path(err["loc"]), schema._reason(err)
            if field == "(top level)" and ": " in reason:       # a check of the whole file names its field
                field, reason = reason.split(": ", 1)
            problems.setdefault(field, reason)
        raise_all(ConfigError(src, f, r) for f, r in problems.items())
    base_path = Path(path).parent / spec.base
    if not base_path.is_file() and is_name(spec.base):       # a shipped scenario by name ('paper')
        base_path = named_file(spec.base)
    if not base_path.is_file():
        raise ConfigError(src, "base", f"scenario file not found: {Path(path).parent / spec.base}"
                          + (", nor a shipped scenario" if is_name(spec.base) else ""))
    if _is_sweep_file(base_path):
        raise ConfigError(src, "base", f"{spec.base} is a sweep file, not a scenario (base: names the "
                          "scenario file the sweep changes)")
    base = _changed(schema.load(base_path), spec.set, src, "set")
    if base.controller is None:
        raise ConfigError(src, "base", "the base scenario has no controller section (a sweep flies closed loops)")
    for i, law in enumerate(spec.controllers or ()):
        if law not in BUILTIN:
            try:
                resolve(law, base_path.parent)
            except LawError as err:
                raise ConfigError(src, f"controllers[{i}]", err.reason) from None
    sweep = Sweep(spec, src, base)
    dump = base.model_dump()
    for path in spec.members.perturb:           # each perturbed path: numbers in the base scenario
        try:
            values = [_get(dump, p.split(".")) for p in expand(path, dump)]
        except (KeyError, IndexError, TypeError, ValueError):
            raise ConfigError(src, f"members.perturb.{path}", "no such path in the base scenario") from None
        if not values or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            raise ConfigError(src, f"members.perturb.{path}", "perturbs numbers only (the base scenario "
                              f"has {values[0]!r} there)" if values else "matches nothing in the base scenario")
    from ptetc_fdm.studies.sweep import budget

    budget.check_count(sweep)                   # the product before its values (budget.py)
    for i, axis in enumerate(spec.axes):       # every axis path and grid value checked before any run
        try:
            values = axis.grid() if not axis.random else [axis.draw(spec.seed, 0)]
        except ValueError as exc:
            raise ConfigError(src, f"axes[{i}].range", str(exc)) from None
        for v in values:
            changed = _changed(base, {axis.path: v}, src, f"axes[{i}] ({axis.path})")
            if axis.path == "aircraft":         # each airframe's envelope, before any member flies
                _envelope(changed, src, f"axes[{i}] ({axis.path} = {v})")
    if "aircraft" in spec.set:
        _envelope(base, src, "set: aircraft")
    return sweep


def _envelope(scen: Scenario, src: str, where: str) -> None:
    """runner.build's envelope check (scenario.envelope) of one member's aircraft."""
    from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion
    from ptetc_fdm.scenario.envelope import check_envelope

    path = coefficient_file(scen.aircraft)
    try:
        check_envelope(scen, load_params(path, scen.rate_convention), load_propulsion(path),
                       np.arange(scen.n_steps) * scen.dt_s)
    except ConfigError as exc:
        raise_all(ConfigError(src, f"{where}: {e.field}", e.reason) for e in exc.errors)


def _is_sweep_file(path: Path) -> bool:
    """A YAML mapping with a sweep file's base: and none of a scenario's required keys:
    a sweep file given where a scenario is expected."""
    try:
        raw = read_mapping(path, "scenario file")
    except ConfigError:
        return False                    # schema.load names what is wrong with it
    return "base" in raw and not {"uavs", "dt_s", "duration_s"} & set(raw)


def _changed(scen: Scenario, changes: dict, src: str, where: str) -> Scenario:
    """scen.with_changes, its errors naming the sweep file and the sweep field."""
    if not changes:
        return scen
    try:
        return scen.with_changes(changes)
    except ConfigError as exc:
        raise_all(ConfigError(src, f"{where}: {e.field}", e.reason) for e in exc.errors)


def _get(data, keys: list[str]):
    for k in keys:
        data = data[int(k)] if isinstance(data, (list, tuple)) else data[int(k) if k.isdigit() and int(k) in data else k]
    return data


def expand(path: str, data: dict) -> list[str]:
    """The paths a '*' path stands for in ``data`` (a scenario's model_dump): one per item."""
    keys = path.replace("[", ".").replace("]", "").split(".")
    if "*" not in keys:
        return [".".join(keys)]
    i = keys.index("*")
    node = _get(data, keys[:i])
    items = range(len(node)) if isinstance(node, (list, tuple)) else list(node)
    return [p for j in items for p in expand(".".join(keys[:i] + [str(j)] + keys[i + 1:]), data)]


def member_draws(spec: SweepFile, data: dict, member: int) -> dict:
    """Member ``member``'s seed and perturbations (the same at every point)."""
    nominal = spec.members.nominal and member == 0
    if nominal:
        draws = {spec.members.seed_path: _get(data, spec.members.seed_path.split("."))}
        draws.update({f"perturb.{p}": 0.0 for path in spec.members.perturb for p in expand(path, data)})
        return draws
    draws = {spec.members.seed_path: int(stream(spec.seed, "sweep-member-seed", member).integers(2 ** 31 - 1))}
    for path, pert in spec.members.perturb.items():
        for p in expand(path, data):
            draws[f"perturb.{p}"] = pert.draw(stream(spec.seed, "sweep-perturb " + p, member))
    return draws


def points(sweep: Sweep) -> list[dict]:
    """Every point: {'plant', 'trigger', 'controller', <axis path>: value, ...}."""
    spec, base = sweep.spec, sweep.base
    builds = itertools.product(spec.plants or [base.plant], spec.controllers or [base.controller.law],
                               spec.triggers or [base.triggers.kind])
    grid = [a for a in spec.axes if not a.random]
    rand = [a for a in spec.axes if a.random]
    samples = [{a.path: a.draw(spec.seed, s) for a in rand} for s in range(spec.samples or 1)]
    out = []
    for (plant, law, trig), values, sample in itertools.product(
            builds, itertools.product(*(a.grid() for a in grid)), samples):
        out.append({"plant": plant, "trigger": trig, "controller": law,
                    **dict(zip((a.path for a in grid), values)), **sample})
    return out


def members(sweep: Sweep) -> list[Member]:
    """Every member of the sweep, resolved (each scenario validated), in sweep order.

    Raises
    ------
    ConfigError
        A value that makes an invalid scenario (naming the sweep file and the path).
    """
    spec, base = sweep.spec, sweep.base
    dump = base.model_dump()
    draws = [member_draws(spec, dump, j) for j in range(spec.members.count)]
    out = []
    for p, point in enumerate(points(sweep)):
        axis_changes = {k: v for k, v in point.items() if k not in ("plant", "trigger", "controller")}
        data = copy.deepcopy(dump)
        for path, value in axis_changes.items():
            schema._set_path(data, path, value, sweep.source)
        for j, d in enumerate(draws):
            changes = dict(axis_changes)
            for col, v in d.items():
                if col.startswith("perturb."):
                    path = col[len("perturb."):]
                    changes[path] = _get(data, path.split(".")) + v
                else:
                    changes[col] = v
            scen = _changed(base, changes, sweep.source, f"member {j}")
            out.append(Member(len(out), p, j, point["plant"], point["trigger"], point["controller"],
                              scen, {**point, **d}))
    return out


#: At most this many points have their first member built by check_builds.
MAX_BUILT_POINTS = 200


def check_builds(sweep: Sweep, members: list[Member]) -> None:
    """runner.build (every check of ``ptetc validate``) of the base scenario (with ``set:``)
    for each build option (plant, trigger, law) of the members; where it fails, of the first
    member of each point of that option (up to MAX_BUILT_POINTS). When none of them builds,
    no member could fly (a wind pole in ``set:``, a sensor delay longer than the run): the
    sweep is refused before anything is written, naming the sweep file and the base's
    problem. A member that fails alone (an axis value) stays a failed record."""
    from ptetc_fdm.sim import runner

    def problem(scen, plant, trigger, law):
        try:
            runner.build(scen, plant=plant, trigger=trigger, law=law)
        except ConfigError as err:
            return err
        return None

    options: dict = {}
    for m in members:
        options.setdefault((m.plant, m.trigger, m.controller), {}).setdefault(m.point, m)
    for (plant, trigger, law), firsts in options.items():
        err = problem(sweep.base, plant, trigger, law)
        if err is None:
            continue
        tried = list(firsts.values())[:MAX_BUILT_POINTS]
        if all(problem(m.scenario, plant, trigger, law) is not None for m in tried):
            where = f"set ({plant}, {trigger}, {law}): " + (f"{err.field}: " if err.field else "")
            raise ConfigError(sweep.source, "", f"no member can be flown: {where}{err.reason}")

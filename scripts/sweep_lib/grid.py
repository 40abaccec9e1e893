"""Sweep grids: YAML -> validated grid -> a plan of runs (one dict per run).

A grid (config/sweeps/*.yaml, docs/sweep.md):
    scenarios: [transport, leash]          # launch/sim_<name>.launch
    seeds: [1, 2, 3]  or  {first: 1, count: 20}
    axes:                                  # each optional; a given axis may not be empty
      mismatch: [0.0, 0.1]                 # launch arg mismatch
      payload_mass: [0.5]                  # launch arg payload_mass
      wire_length: [1.0]                   # launch arg wire_length
      estimate_source: [vi, mocap]         # launch arg estimator
      approach_speed: [0.8, 1.2]           # launch arg approach_speed
    launch_args: {real_time_factor: 0}     # fixed args for every run
    timeout: 900                           # s of wall time per run
    jobs: 2                                # runs at once on this machine
    success: {transport: {completed: {at_least: 1}}}   # per scenario metric bounds
    metrics: [payload_goal_error_m]        # metrics in the table and plot (default: all)
    command: [prog, "{out_dir}", "{seed}", "{args}"]   # instead of roslaunch (tests)
    cases:                                 # named bundles of launch args, one more axis "case"
      none: {}
      dropout_1s: {fault: odometry_dropout, fault_duration: 1.0,
                   fault_start: {hover: 7.0, transport: 14.0}}   # a value per scenario
      wire_break: {only: [transport], fault: wire_break}         # runs on these scenarios only
"""
import hashlib
import itertools
import json
import os
import re
import xml.etree.ElementTree as ET

import yaml

# grid axis -> scenario launch argument
AXES = {
    "mismatch": "mismatch",
    "payload_mass": "payload_mass",
    "wire_length": "wire_length",
    "estimate_source": "estimator",
    "approach_speed": "approach_speed",
}
TOP_KEYS = {"scenarios", "seeds", "axes", "launch_args", "timeout", "jobs", "success", "metrics",
            "command", "cases"}
RESERVED_ARGS = {"out_dir", "seed", "lcm_url", "rviz"}  # the sweep sets these itself
PLACEHOLDERS = {"scenario", "seed", "out_dir", "run_dir", "args", "lcm_url"}


class GridError(ValueError):
    """A grid the sweep refuses; the message names the key and the file."""


def _fail(source, key, why):
    raise GridError("%s: '%s' %s" % (source, key, why))


def _scalar_list(value, source, key):
    if not isinstance(value, list):
        _fail(source, key, "must be a list")
    if not value:
        _fail(source, key, "is empty: an axis needs at least one value (or leave it out)")
    for i, v in enumerate(value):
        if isinstance(v, (dict, list)) or v is None:
            _fail(source, "%s[%d]" % (key, i), "must be a number or a word")
    if len(set(map(str, value))) != len(value):
        _fail(source, key, "lists a value twice")
    return value


def launch_args_of(launch_file):
    """Names of the top-level <arg> of a roslaunch file."""
    root = ET.parse(launch_file).getroot()
    return {a.get("name") for a in root.findall("arg")}


def load_grid(path, package_root):
    try:
        with open(path) as f:
            raw = yaml.safe_load(f)
    except OSError as e:
        raise GridError("%s: cannot read (%s)" % (path, e.strerror))
    except yaml.YAMLError as e:
        raise GridError("%s: not YAML (%s)" % (path, e))
    return validate_grid(raw, path, package_root)


def validate_grid(raw, source, package_root):
    if not isinstance(raw, dict):
        raise GridError("%s: a grid is a mapping (scenarios, seeds, axes, ...)" % source)
    unknown = sorted(set(raw) - TOP_KEYS)
    if unknown:
        _fail(source, unknown[0], "is not a grid key (known: %s)" % ", ".join(sorted(TOP_KEYS)))
    if "scenarios" not in raw:
        _fail(source, "scenarios", "missing")
    scenarios = _scalar_list(raw["scenarios"], source, "scenarios")
    seeds_raw = raw.get("seeds", [1])
    if isinstance(seeds_raw, dict):
        bad = sorted(set(seeds_raw) - {"first", "count"})
        if bad:
            _fail(source, "seeds." + bad[0], "is not a seeds key (first, count)")
        first, count = seeds_raw.get("first", 1), seeds_raw.get("count")
        if not isinstance(first, int) or not isinstance(count, int) or count < 1:
            _fail(source, "seeds", "needs integer first and count >= 1")
        seeds = list(range(first, first + count))
    else:
        seeds = _scalar_list(seeds_raw, source, "seeds")
        if not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
            _fail(source, "seeds", "must be integers")
    axes_raw = raw.get("axes", {}) or {}
    if not isinstance(axes_raw, dict):
        _fail(source, "axes", "must be a mapping of axis -> list of values")
    axes = {}
    for name, values in axes_raw.items():
        if name not in AXES:
            _fail(source, "axes." + str(name), "is not an axis (known: %s)" % ", ".join(sorted(AXES)))
        axes[name] = _scalar_list(values, source, "axes." + name)
    launch_args = raw.get("launch_args", {}) or {}
    if not isinstance(launch_args, dict):
        _fail(source, "launch_args", "must be a mapping of launch arg -> value")
    for k, v in launch_args.items():
        if k in RESERVED_ARGS or k in AXES.values():
            _fail(source, "launch_args." + k, "is set by the sweep (or an axis), not here")
        if isinstance(v, (dict, list)) or v is None:
            _fail(source, "launch_args." + k, "must be a number or a word")
    timeout = raw.get("timeout", 1800)
    if not isinstance(timeout, (int, float)) or isinstance(timeout, bool) or timeout <= 0:
        _fail(source, "timeout", "must be a positive number of seconds")
    jobs = raw.get("jobs", max(1, (os.cpu_count() or 2) // 2))
    if not isinstance(jobs, int) or isinstance(jobs, bool) or jobs < 1:
        _fail(source, "jobs", "must be an integer >= 1")
    success = raw.get("success", {}) or {}
    if not isinstance(success, dict):
        _fail(source, "success", "must map scenario -> {metric: {at_least|at_most: value}}")
    for scen, bounds in success.items():
        if scen not in scenarios:
            _fail(source, "success." + str(scen), "is not one of the grid's scenarios")
        if not isinstance(bounds, dict) or not bounds:
            _fail(source, "success." + scen, "must map metric -> {at_least|at_most: value}")
        for metric, b in bounds.items():
            key = "success.%s.%s" % (scen, metric)
            if not isinstance(b, dict) or not b or set(b) - {"at_least", "at_most"}:
                _fail(source, key, "must be {at_least: v} and/or {at_most: v}")
            for v in b.values():
                if not isinstance(v, (int, float)) or isinstance(v, bool):
                    _fail(source, key, "bounds must be numbers")
    cases = _cases(raw.get("cases"), source, scenarios, axes, launch_args)
    metrics = raw.get("metrics")
    if metrics is not None:
        metrics = _scalar_list(metrics, source, "metrics")
    command = raw.get("command")
    if command is not None:
        if not isinstance(command, list) or not command or not all(isinstance(c, str) for c in command):
            _fail(source, "command", "must be a non-empty list of strings")
        for c in command:
            for ph in re.findall(r"{(\w+)}", c):
                if ph not in PLACEHOLDERS:
                    _fail(source, "command", "has unknown placeholder {%s} (known: %s)"
                          % (ph, ", ".join(sorted(PLACEHOLDERS))))
    else:
        # roslaunch: every axis and fixed arg must be an arg of every scenario's launch file,
        # or the sweep would silently vary nothing (roslaunch ignores unknown command-line args).
        for scen in scenarios:
            launch = os.path.join(package_root, "launch", "sim_%s.launch" % scen)
            if not os.path.isfile(launch):
                _fail(source, "scenarios", "names '%s' but %s does not exist" % (scen, launch))
            have = launch_args_of(launch)
            for name in list(axes) + list(launch_args):
                arg = AXES.get(name, name)
                if arg not in have:
                    _fail(source, ("axes." if name in axes else "launch_args.") + name,
                          "maps to launch arg '%s', which launch/sim_%s.launch does not declare"
                          % (arg, scen))
            for case, args in (cases or {}).items():
                for arg, v in args.items():
                    applies = scen in v if isinstance(v, dict) else scen in case_scenarios(
                        {"cases": cases, "scenarios": scenarios}, case)
                    if arg != "only" and applies and arg not in have:
                        _fail(source, "cases.%s.%s" % (case, arg),
                              "is not a launch arg of launch/sim_%s.launch" % scen)
    return {
        "source": os.path.abspath(source) if os.path.exists(str(source)) else str(source),
        "scenarios": [str(s) for s in scenarios],
        "seeds": seeds,
        "axes": axes,
        "launch_args": {k: v for k, v in launch_args.items()},
        "timeout": float(timeout),
        "jobs": jobs,
        "success": success,
        "metrics": metrics,
        "command": command,
        "cases": cases,
    }


def _cases(raw, source, scenarios, axes, launch_args):
    """cases: name -> {launch arg: value, or {scenario: value}}; None without the key."""
    if raw is None:
        return None
    if not isinstance(raw, dict) or not raw:
        _fail(source, "cases", "must map a case name -> {launch arg: value}")
    taken = set(RESERVED_ARGS) | {AXES[a] for a in axes} | set(launch_args)
    cases = {}
    for name, args in raw.items():
        key = "cases.%s" % name
        if not re.match(r"^[A-Za-z0-9_.]+$", str(name)):
            _fail(source, key, "a case name is a word ([A-Za-z0-9_.])")
        args = args or {}
        if not isinstance(args, dict):
            _fail(source, key, "must map launch arg -> value")
        only = args.get("only")
        if only is not None:
            if not isinstance(only, list) or not only or any(x not in scenarios for x in only):
                _fail(source, key + ".only", "must list some of the grid's scenarios")
        for arg, v in args.items():
            if arg == "only":
                continue
            if arg in taken:
                _fail(source, "%s.%s" % (key, arg), "is set by the sweep, an axis or launch_args")
            values = v if isinstance(v, dict) else {s: v for s in scenarios}
            for scen, x in values.items():
                if scen not in scenarios:
                    _fail(source, "%s.%s.%s" % (key, arg, scen), "is not one of the grid's scenarios")
                if isinstance(x, (dict, list)) or x is None:
                    _fail(source, "%s.%s" % (key, arg), "must be a number or a word")
        cases[str(name)] = args
    return cases


def case_scenarios(grid, case):
    """The scenarios a case runs on (its `only` list, else all of the grid's)."""
    return list((grid.get("cases") or {}).get(case, {}).get("only") or grid["scenarios"])


PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def case_arguments(grid, case, scenario):
    """The launch args of `case` for `scenario` (a per-scenario value picked; absent: unset;
    "{package}" in a value is the package's folder)."""
    out = {}
    for arg, v in (grid.get("cases") or {}).get(case, {}).items():
        if arg == "only":
            continue
        if isinstance(v, dict):
            if scenario not in v:
                continue
            v = v[scenario]
        out[arg] = v.replace("{package}", PACKAGE_ROOT) if isinstance(v, str) else v
    return out


def _slug(v):
    """A value in a run id: a minus sign becomes "m" (-0.05 -> m0.05, not the 0.05 of +0.05)."""
    text = str(v)
    if text.startswith("-"):
        text = "m" + text[1:]
    return re.sub(r"[^A-Za-z0-9.]+", "-", text).strip("-")


def plan_runs(grid):
    """Every combination scenario x axes x seed, in a stable order, each with a unique id."""
    names = sorted(grid["axes"])
    case_names = list(grid.get("cases") or {}) or [None]
    runs = []
    for scen in grid["scenarios"]:
        for case, combo in itertools.product(case_names,
                                             itertools.product(*(grid["axes"][n] for n in names))):
            params = dict(zip(names, combo))
            if case is not None and scen not in case_scenarios(grid, case):
                continue
            for seed in grid["seeds"]:
                idx = len(runs)
                parts = [scen, "s%s" % seed] + ["%s-%s" % (n, _slug(params[n])) for n in names]
                group = "%s %s" % (scen, " ".join("%s=%s" % (n, params[n]) for n in names))
                if case is not None:
                    parts.append("case-%s" % _slug(case))
                    group = "%s case=%s" % (group.rstrip(), case)
                runs.append({
                    "index": idx,
                    "id": "%04d_%s" % (idx, "_".join(parts)),
                    "scenario": scen,
                    "seed": seed,
                    "params": params,
                    "case": case,
                    "group": group,
                })
    return runs


def grid_digest(grid):
    keep = {k: grid[k] for k in ("scenarios", "seeds", "axes", "launch_args", "command")}
    if grid.get("cases"):
        keep["cases"] = grid["cases"]  # grids without cases keep their digest
    return hashlib.sha256(json.dumps(keep, sort_keys=True).encode()).hexdigest()[:16]

"""Aggregation of a sweep's runs/*/result.json: results.csv, summary.md (success rates and metric
percentiles per group = scenario and axis values, seeds pooled) and sweep.png."""
import csv
import glob
import json
import math
import os


def percentile(values, q):
    """Linear interpolation between the closest ranks (numpy's default), q in [0, 100]."""
    xs = sorted(values)
    if not xs:
        return float("nan")
    pos = (len(xs) - 1) * q / 100.0
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def load_results(out):
    results = []
    for path in sorted(glob.glob(os.path.join(out, "runs", "*", "result.json"))):
        with open(path) as f:
            results.append(json.load(f))
    return sorted(results, key=lambda r: r["index"])


def _numeric(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _fmt(v):
    return "%.4g" % v if _numeric(v) else ("" if v is None else str(v))


def metric_names(results, wanted):
    if wanted:
        return list(wanted)
    names = set()
    for r in results:
        names.update(k for k, v in r["metrics"].items() if _numeric(v))
    return sorted(names)


def write_csv(results, axes, path):
    metrics = metric_names(results, None)
    cols = ["id", "scenario", "seed"] + axes + ["status", "success", "returncode", "wall_s", "note"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols + metrics)
        for r in results:
            row = [r["id"], r["scenario"], r["seed"]] + [
                r.get("case") if a == "case" else r["params"].get(a, "") for a in axes]
            row += [r["status"], int(bool(r["success"])), r["returncode"], r["wall_s"], r["note"]]
            row += [r["metrics"].get(m, "") for m in metrics]
            w.writerow(row)


def groups_of(results):
    out = {}
    for r in results:
        out.setdefault(r["group"], []).append(r)
    return out


def summary_markdown(results, planned, wanted_metrics):
    lines = ["# Sweep summary", "",
             "%d of %d planned runs reported; success = the run ended, wrote metrics.json and met "
             "the grid's success bounds." % (len(results), planned), "",
             "| group | runs | completed | timeouts | success rate |", "|---|---:|---:|---:|---:|"]
    groups = groups_of(results)
    for name, rs in groups.items():
        ok = sum(r["status"] == "ok" for r in rs)
        to = sum(r["status"] == "timeout" for r in rs)
        good = sum(bool(r["success"]) for r in rs)
        lines.append("| %s | %d | %d | %d | %.0f %% |" % (name.strip(), len(rs), ok, to, 100.0 * good / len(rs)))
    lines += ["", "Metric percentiles over the completed runs of each group (seeds pooled):", "",
              "| group | metric | n | p10 | p50 | p90 |", "|---|---|---:|---:|---:|---:|"]
    for name, rs in groups.items():
        done = [r for r in rs if r["status"] == "ok"]
        for m in metric_names(done, wanted_metrics):
            vals = [r["metrics"][m] for r in done if _numeric(r["metrics"].get(m))]
            if not vals:
                continue
            lines.append("| %s | %s | %d | %s | %s | %s |" % (
                name.strip(), m, len(vals), _fmt(percentile(vals, 10)), _fmt(percentile(vals, 50)),
                _fmt(percentile(vals, 90))))
    return "\n".join(lines) + "\n"


def plot(results, wanted_metrics, path, max_metrics=4):
    """One box plot per metric (first max_metrics), one box per group; False without matplotlib."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    done = [r for r in results if r["status"] == "ok"]
    metrics = metric_names(done, wanted_metrics)[:max_metrics]
    groups = groups_of(done)
    fig, axes = plt.subplots(max(1, len(metrics)) + 1, 1,
                             figsize=(max(6, 1.2 * len(groups) + 3), 2.6 * (len(metrics) + 1)),
                             squeeze=False)
    names = list(groups_of(results))
    rates = [100.0 * sum(bool(r["success"]) for r in groups_of(results)[n]) / len(groups_of(results)[n])
             for n in names]
    ax = axes[0][0]
    ax.bar(range(len(names)), rates, color="tab:green")
    ax.set_ylabel("success %")
    ax.set_ylim(0, 105)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels([n.strip() for n in names], rotation=20, ha="right", fontsize=7)
    for i, m in enumerate(metrics):
        ax = axes[i + 1][0]
        data = [[r["metrics"][m] for r in groups.get(n, []) if _numeric(r["metrics"].get(m))]
                for n in names]
        ax.boxplot([d if d else [float("nan")] for d in data])
        ax.set_ylabel(m, fontsize=8)
        ax.set_xticks(range(1, len(names) + 1))
        ax.set_xticklabels([n.strip() for n in names], rotation=20, ha="right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def gridlib_case_scenarios(grid, case):
    from sweep_lib.grid import case_scenarios
    return case_scenarios(grid, case)


OUTCOME_METRICS = ("recovered", "vehicle_crashed", "payload_dropped", "max_deviation_m",
                   "recovery_time_s")


def fault_matrix_markdown(results, plan):
    """The fault matrix of a grid with `cases` (docs/faults.md): one row per case and scenario
    (seeds listed apart), the outcome metrics of each run; a run that did not end is named."""
    grid = plan["grid"]
    lines = ["| case | scenario | seed | recovered | crashed | payload dropped | max deviation [m] "
             "| recovery [s] | largest log gap [ms]: truth / odometry outside the fault | note |",
             "|---|---|---:|---|---|---|---:|---:|---:|---|"]
    by_key = {(r.get("case"), r["scenario"], r["seed"]): r for r in results}
    for case in grid.get("cases") or {}:
        for scen in gridlib_case_scenarios(grid, case):
            for seed in grid["seeds"]:
                r = by_key.get((case, scen, seed))
                if r is None:
                    lines.append("| %s | %s | %s | | | | | | | not run |" % (case, scen, seed))
                    continue
                m = r["metrics"]

                def yes(name):
                    v = m.get(name)
                    return "" if not _numeric(v) else ("yes" if v >= 0.5 else "no")

                def num(name):
                    v = m.get(name)
                    return "%.3f" % v if _numeric(v) else ""
                def ms(name):
                    v = m.get(name)
                    return "%.0f" % (1000.0 * v) if _numeric(v) else "?"
                gaps = ("" if not _numeric(m.get("recovered")) else
                        "%s / %s" % (ms("log_truth_max_gap_s"),
                                     ms("log_odometry_max_gap_outside_fault_s")))
                note = "" if r["status"] == "ok" else "%s: %s" % (r["status"], r["note"])
                if r["status"] == "ok" and not _numeric(m.get("recovered")):
                    note = "no fault: no outcome"
                lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    case, scen, seed, yes("recovered"), yes("vehicle_crashed"),
                    yes("payload_dropped") if scen != "hover" else "n/a", num("max_deviation_m"),
                    num("recovery_time_s"), gaps, note))
    return "\n".join(lines) + "\n"


def aggregate(out, plan):
    results = load_results(out)
    if plan["grid"].get("cases"):
        with open(os.path.join(out, "fault_matrix.md"), "w") as f:
            f.write(fault_matrix_markdown(results, plan))
    axes = sorted(plan["grid"]["axes"]) + (["case"] if plan["grid"].get("cases") else [])
    write_csv(results, axes, os.path.join(out, "results.csv"))
    md = summary_markdown(results, len(plan["runs"]), plan["grid"]["metrics"])
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(md)
    plotted = plot(results, plan["grid"]["metrics"], os.path.join(out, "sweep.png"))
    return results, md, plotted

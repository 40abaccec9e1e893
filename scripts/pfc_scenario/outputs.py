"""Writes a scenario's outputs: metrics.json (flat name -> number), CSV time series, PNG plots."""
import csv
import json
import math
import os

import numpy as np
import rospy


def clear_stale_metrics(out_dir):
    """Creates out_dir and removes an earlier run's metrics.json from it: a run that fails
    never leaves someone else's metrics next to its own outputs."""
    os.makedirs(out_dir, exist_ok=True)
    stale = os.path.join(out_dir, "metrics.json")
    if os.path.exists(stale):
        os.remove(stale)


def drop_non_finite(metrics, tag):
    """Removes (with a warning) the metrics that are not finite numbers (missing data)."""
    for key in [k for k, v in metrics.items() if not math.isfinite(v)]:
        rospy.logwarn("%s: metric %s is not finite (missing data): left out", tag, key)
        metrics.pop(key)
    return metrics


def write_metrics(out_dir, metrics):
    """Writes metrics.json; every value must be a finite number (bool counts as 0/1)."""
    flat = {}
    for key, value in metrics.items():
        value = float(value)
        if not math.isfinite(value):
            raise ValueError("metric %s is not finite: %r" % (key, value))
        flat[key] = value
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "metrics.json")
    write_json(path, flat)
    return path


def write_json(path, data):
    """Writes `data` as sorted, indented JSON atomically (a reader never sees half a file)."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def write_and_log_metrics(tag, out_dir, metrics):
    """write_metrics(), then logs the path and every metric on one line; returns the path."""
    path = write_metrics(out_dir, metrics)
    rospy.loginfo("%s: metrics written to %s: %s", tag, path,
                  ", ".join("%s=%.4g" % kv for kv in sorted(metrics.items())))
    return path


def write_csv(path, columns):
    """columns: ordered dict name -> 1-D array, all the same length."""
    names = list(columns.keys())
    data = [np.asarray(columns[n], dtype=float) for n in names]
    n = len(data[0]) if data else 0
    if any(len(d) != n for d in data):
        raise ValueError("CSV columns of %s have different lengths" % path)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for i in range(n):
            w.writerow(["%.6g" % d[i] for d in data])
    return path


def figure():
    """A matplotlib figure module with the headless backend selected."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

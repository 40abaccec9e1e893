"""Force estimates judged against a force sensor the way the paper's Table I was measured
(VI-B): each estimate is compared with the sensor's reading at the time the estimate was
*published* (so the state estimate's latency counts), in the world axes, over the whole run.
Pure numpy: the scenario driver feeds it the flight logs, the unit tests synthetic data."""
import numpy as np


def quaternion_matrices(q_xyzw):
    """Rotation matrices (n, 3, 3), body -> world, of unit quaternions given as (x, y, z, w)."""
    q = np.asarray(q_xyzw, dtype=float)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r = np.empty((len(q), 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - z * w)
    r[:, 0, 2] = 2 * (x * z + y * w)
    r[:, 1, 0] = 2 * (x * y + z * w)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - x * w)
    r[:, 2, 0] = 2 * (x * z - y * w)
    r[:, 2, 1] = 2 * (y * z + x * w)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def latest_at(t_src, t_dst):
    """Index of the latest source sample at or before each t_dst (-1 where there is none)."""
    return np.searchsorted(np.asarray(t_src, dtype=float), t_dst, side="right") - 1


def sensor_in_world(t_sensor, f_body, t_attitude, q_attitude):
    """The sensor's body-axis readings in the world axes, each with the true attitude of the
    latest attitude sample at or before its stamp (NaN before the first)."""
    f_body = np.asarray(f_body, dtype=float)
    idx = latest_at(t_attitude, t_sensor)
    out = np.full_like(f_body, np.nan)
    ok = idx >= 0
    rot = quaternion_matrices(np.asarray(q_attitude)[idx[ok]])
    out[ok] = np.einsum("nij,nj->ni", rot, f_body[ok])
    return out


def publish_times(t_estimate, receipt_stamp, receipt_time):
    """When each estimate (stamped with its odometry's stamp) was published: the receipt time of
    that odometry (the bridge's odometry_receipt: stamp -> world time of arrival). NaN for an
    estimate whose odometry has no receipt."""
    receipt_stamp = np.asarray(receipt_stamp, dtype=float)
    order = np.argsort(receipt_stamp)
    receipt_stamp, receipt_time = receipt_stamp[order], np.asarray(receipt_time, float)[order]
    idx = np.clip(np.searchsorted(receipt_stamp, t_estimate), 0, max(len(receipt_stamp) - 1, 0))
    out = np.full(len(t_estimate), np.nan)
    if len(receipt_stamp):
        hit = np.abs(receipt_stamp[idx] - t_estimate) < 1e-6
        out[hit] = receipt_time[idx[hit]]
    return out


def compare(t_publish, f_estimate, t_sensor, f_sensor_world, window):
    """Per-axis errors of the estimates published in `window` (t0, t1) against the latest sensor
    sample at or before each publish time. Returns a dict of arrays: t (publish times), estimate,
    sensor, error; rows without a sensor sample are left out."""
    t_publish = np.asarray(t_publish, dtype=float)
    f_estimate = np.asarray(f_estimate, dtype=float)
    sel = np.isfinite(t_publish) & (t_publish >= window[0]) & (t_publish <= window[1])
    t, est = t_publish[sel], f_estimate[sel]
    idx = latest_at(t_sensor, t)
    ok = idx >= 0
    sensor = np.asarray(f_sensor_world, dtype=float)[idx[ok]]
    t, est = t[ok], est[ok]
    ok = np.all(np.isfinite(sensor), axis=1) & np.all(np.isfinite(est), axis=1)
    return {"t": t[ok], "estimate": est[ok], "sensor": sensor[ok], "error": est[ok] - sensor[ok]}


def metrics(c):
    """metrics.json entries of compare()'s result: rms_f{x,y,z}_N (RMS error), relative_rms_f*
    (RMS error / RMS sensor signal), peak_f*_N (largest |sensor| reading), rms_signal_f*_N and
    mean_error_f*_N."""
    out = {}
    rms = np.sqrt(np.mean(c["error"] ** 2, axis=0))
    signal = np.sqrt(np.mean(c["sensor"] ** 2, axis=0))
    for j, axis in enumerate("xyz"):
        out["rms_f%s_N" % axis] = float(rms[j])
        out["rms_signal_f%s_N" % axis] = float(signal[j])
        out["relative_rms_f%s" % axis] = float(rms[j] / signal[j]) if signal[j] > 0 else float("inf")
        out["peak_f%s_N" % axis] = float(np.max(np.abs(c["sensor"][:, j])))
        out["mean_error_f%s_N" % axis] = float(np.mean(c["error"][:, j]))
    return out

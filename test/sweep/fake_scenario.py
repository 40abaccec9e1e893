#!/usr/bin/python3
"""A fake scenario for the sweep's tests (no ROS): argv = OUT_DIR then name:=value arguments like
roslaunch gets. seed 2 hangs (the sweep must time it out), seed 3 exits 1 without metrics; seed 5
fails like roslaunch whose own master did not come up, at its first start only, seed 6 at every
start, seed 7 after it wrote its metrics; the others write OUT_DIR/metrics.json (value = seed * (1 + mismatch)) and env.json (the isolation it
was given)."""
import json
import os
import sys
import time

out = sys.argv[1]
args = dict(a.split(":=", 1) for a in sys.argv[2:])
seed = int(args["seed"])
if seed == 2:
    time.sleep(3600)
if seed == 3:
    sys.exit(1)
MASTER_FAILURE = "RLException: ERROR: could not contact master [http://localhost:11311/]"
os.makedirs(out, exist_ok=True)
starts = os.path.join(out, "starts")
with open(starts, "a") as f:
    f.write("start\n")
with open(starts) as f:
    n_starts = len(f.read().splitlines())
if seed == 6 or (seed == 5 and n_starts == 1):
    print(MASTER_FAILURE, flush=True)
    sys.exit(1)
if seed == 7:
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump({"value": 7.0}, f)
    print(MASTER_FAILURE, flush=True)
    sys.exit(1)
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "env.json"), "w") as f:
    json.dump({k: os.environ.get(k) for k in ("ROS_MASTER_URI", "ROS_HOME", "PFC_LCM_URL")}
              | {"lcm_url_arg": args.get("lcm_url"), "args": args}, f)
with open(os.path.join(out, "metrics.json"), "w") as f:
    json.dump({"value": seed * (1.0 + float(args.get("mismatch", 0))), "flag": 1}, f)

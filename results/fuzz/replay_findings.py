"""Drive every finding under a fuzz results folder again with ``asildrive run`` and say which
still fail the way their file name says (``kind__template__junction.yaml``); exit 1 if any
does. Run from the project root, e.g. after the fail-safe fixes:

    python results/fuzz/replay_findings.py results/fuzz/before

The junction is not checked (the summary does not name it); the kind is.
"""

from __future__ import annotations

import json
import pathlib
import re
import subprocess
import sys
import tempfile

COUNT = {
    "collisions_pedestrian": lambda s: s["collisions"]["pedestrian"] + s["collisions"]["cyclist"],
    "collisions_vehicle": lambda s: s["collisions"]["vehicle"],
    "collisions_layout": lambda s: s["collisions"]["static"],
    "crosswalk_yield": lambda s: s["crosswalk_yield_failures"],
    "stop_infraction": lambda s: s["stop_sign_violations"],
    "red_light": lambda s: s["red_light_violations"],
    "outside_route_lanes": lambda s: s["off_road"],
    "vehicle_blocked": lambda s: int(s["outcome"] == "blocked"),
}


def main(root: str) -> int:
    still = 0
    with tempfile.TemporaryDirectory() as tmp:
        for f in sorted(pathlib.Path(root).glob("**/findings/*.yaml")):
            seed = re.search(r"reproduce.*--seed (\d+)", f.read_text()).group(1)
            kind = f.name.split("__")[0]
            cmd = [sys.executable, "-m", "asildrive.cli", "run", "--scenario", str(f)]
            cmd += ["--seed", seed, "--out", f"{tmp}/{f.parent.parent.name}_{f.stem}", "--json"]
            summary = json.loads(subprocess.run(cmd, capture_output=True, text=True).stdout)
            n = COUNT[kind](summary)
            still += n > 0
            verdict = "still fails" if n else "passes"
            print(f"{f.parent.parent.name}/{f.stem} seed {seed}: {verdict} ({summary['outcome']})")
    print(f"{still} finding(s) still fail")
    return 1 if still else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "results/fuzz/before"))

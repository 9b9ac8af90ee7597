"""``asildrive bench replay``: ms per 800 x 800 frame (drawing) and per encoded frame (GIF)."""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from asildrive.numeric import percentile


def bench_replay(frames: int = 200) -> dict[str, float]:
    """Record a short heavy-traffic run, then time rendering and encoding separately."""
    from asildrive.bench.sim import bench_scenario
    from asildrive.drivers.stack import StackDriver
    from asildrive.episode import run_episode
    from asildrive.replay.animate import animation_bytes
    from asildrive.replay.render import FrameRenderer
    from asildrive.replay.run import load_run
    from asildrive.world.factory import make_world

    with tempfile.TemporaryDirectory() as tmp:
        scenario = bench_scenario(frames)
        run_episode(make_world(), StackDriver(), None, scenario, 0, out_dir=Path(tmp), steps=frames)
        run = load_run(Path(tmp))
        t0 = time.perf_counter()
        renderer = FrameRenderer(run, 800)
        map_s = time.perf_counter() - t0
        times = []
        for i in range(len(run.ticks)):
            t0 = time.perf_counter()
            renderer.render(i)
            times.append((time.perf_counter() - t0) * 1e3)
        t0 = time.perf_counter()
        animation_bytes(run, "gif", every=1, size=800)
        gif_ms = (time.perf_counter() - t0) * 1e3 / len(run.ticks)
    times.sort()
    return {
        "frames": float(len(times)),
        "map_layer_ms": map_s * 1e3,
        "frame_p50_ms": percentile(times, 50),
        "frame_p99_ms": percentile(times, 99),
        "frame_mean_ms": statistics.fmean(times),
        "gif_render_and_encode_ms_per_frame": gif_ms,
        "gif_encode_ms_per_frame": max(gif_ms - statistics.fmean(times), 0.0),
    }

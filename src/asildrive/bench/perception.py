"""``asildrive bench perception``: per-tick cost of rendering the sensors and of sensor-mode
perception (lanes, markings, LiDAR, detector, light colour and fusion), timed separately."""

from __future__ import annotations

from asildrive.numeric import percentile

BENCH_CASES = (("random", 1), ("red_light_heavy_rain", 0))  # (scenario, seed)


def bench_perception(ticks: int = 300) -> dict[str, float]:
    """Drive sensor-mode episodes (a random one and one in heavy rain) and time every tick."""
    from asildrive.drivers.stack import StackDriver
    from asildrive.episode import Episode
    from asildrive.perception.factory import PerceptionOptions
    from asildrive.world.factory import make_world
    from asildrive.world.scenario import load_scenario

    world = make_world()
    render, perceive = [], []
    stages: dict[str, list[float]] = {}
    for name, seed in BENCH_CASES:
        scenario = load_scenario(name, seed).with_overrides(steps=ticks)
        episode = Episode(world, StackDriver(), PerceptionOptions("sensor"), scenario, seed)
        episode.reset()
        done = False
        while not done:
            decision, command = episode.decide()
            done = episode.act(command, decision)
            if episode.ticks > 3:  # the first ticks build caches
                p = episode.perception
                render.append(p.rig.render_ms)
                perceive.append(p.perception_ms)
                for stage, ms in p.stage_ms.items():
                    stages.setdefault(stage, []).append(ms)
        episode.finish()
    render.sort()
    perceive.sort()
    figures = {
        "ticks": float(len(render)),
        "render_p50_ms": percentile(render, 50),
        "render_p99_ms": percentile(render, 99),
        "perception_p50_ms": percentile(perceive, 50),
        "perception_p99_ms": percentile(perceive, 99),
    }
    for stage, values in stages.items():
        values.sort()
        figures[f"{stage}_p50_ms"] = percentile(values, 50)
        figures[f"{stage}_p99_ms"] = percentile(values, 99)
    return figures

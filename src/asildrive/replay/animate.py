"""Frames to files: PNG (OpenCV), GIF and MP4 (imageio, with its ffmpeg wheel for MP4)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from asildrive.replay.render import FrameRenderer
from asildrive.replay.run import ReplayError, Run

FORMATS = (".gif", ".mp4")


def frame_indices(run: Run, start_s: float | None, end_s: float | None, every: int) -> range:
    """Positions in ``run.ticks`` between two times (s), every ``every``-th."""
    if every < 1:
        raise ReplayError("--every must be >= 1")
    t0, t1 = run.ticks[0]["t"], run.ticks[-1]["t"]
    lo = t0 if start_s is None else start_s
    hi = t1 if end_s is None else end_s
    if lo > hi or lo > t1 or hi < t0:
        raise ReplayError(f"no ticks between {lo} s and {hi} s (the run covers {t0}..{t1} s)")
    first = max(round((lo - t0) / run.dt), 0)
    last = min(round((hi - t0) / run.dt), len(run.ticks) - 1)
    return range(first, last + 1, every)


def write_frame(
    run: Run, tick: int, out: Path, size: int = 800, highlight: tuple[int, ...] = ()
) -> Path:
    frame = FrameRenderer(run, size, highlight).render(run.index_of_tick(tick))
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), frame):
        raise ReplayError(f"cannot write {out} (use a .png file name)")
    return out


def _rgb_frames(run: Run, indices: range, size: int) -> list[np.ndarray]:
    renderer = FrameRenderer(run, size)
    return [cv2.cvtColor(renderer.render(i), cv2.COLOR_BGR2RGB) for i in indices]


def animation_bytes(
    run: Run,
    fmt: str = "gif",
    every: int = 4,
    size: int = 400,
    start_s: float | None = None,
    end_s: float | None = None,
) -> bytes:
    """An encoded GIF or MP4 of the run (real-time playback speed)."""
    import imageio.v3 as iio

    indices = frame_indices(run, start_s, end_s, every)
    frames = np.stack(_rgb_frames(run, indices, size))
    fps = 1.0 / (run.dt * every)
    if fmt == "gif":
        return iio.imwrite("<bytes>", frames, extension=".gif", duration=1000.0 / fps, loop=0)
    return _mp4(frames, fps)


def _mp4(frames: np.ndarray, fps: float) -> bytes:
    import tempfile

    import imageio

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "replay.mp4"
        with imageio.get_writer(
            path, fps=fps, codec="libx264", quality=7, macro_block_size=8
        ) as writer:
            for frame in frames:
                writer.append_data(frame)
        return path.read_bytes()


def write_animation(
    run: Run,
    out: Path,
    start_s: float | None = None,
    end_s: float | None = None,
    every: int = 1,
    size: int = 800,
) -> Path:
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        raise ReplayError(
            f"unsupported animation format {out.suffix!r} (choose from: .gif, "
            ".mp4; --frame TICK writes a .png)"
        )
    data = animation_bytes(run, suffix[1:], every, size, start_s, end_s)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(data)
    return out

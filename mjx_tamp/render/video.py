"""Frames to files: PNG (one frame), GIF (Pillow) and MP4 (H.264 through imageio-ffmpeg's bundled ffmpeg)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from mjx_tamp.render.errors import RenderError
from mjx_tamp.render.snapshot import write_png

SUFFIXES = (".png", ".gif", ".mp4")  # .png: the last frame only


def check_out(path: str | Path, suffixes: tuple[str, ...] = SUFFIXES) -> Path:
    """`path` as a Path when its suffix is one of `suffixes`, else a RenderError saying which are."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise RenderError(f"--out {path}: the file name must end in one of {', '.join(suffixes)}")
    return path


def write_frames(frames: list[np.ndarray], path: str | Path, fps: float) -> Path:
    """Write (h, w, 3) uint8 frames at `fps` [1/s] in the format of the suffix of `path`."""
    path = check_out(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    suffix = path.suffix.lower()
    if suffix == ".png":
        return write_png(frames[-1], path)
    if suffix == ".gif":
        _write_gif(frames, path, fps)
    else:
        _write_mp4(frames, path, fps)
    return path


def _write_gif(frames: list[np.ndarray], path: Path, fps: float) -> None:
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    # GIF delays are whole centiseconds; Pillow takes milliseconds
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)


def _write_mp4(frames: list[np.ndarray], path: Path, fps: float) -> None:
    import imageio_ffmpeg

    h, w = frames[0].shape[:2]
    pad = ((0, h % 2), (0, w % 2), (0, 0))  # H.264 in yuv420p needs even sizes
    size = (w + w % 2, h + h % 2)
    writer = imageio_ffmpeg.write_frames(str(path), size, fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                         macro_block_size=1, ffmpeg_log_level="error")
    with warnings.catch_warnings():  # JAX warns at any fork; ffmpeg's fork is followed by exec at once
        warnings.filterwarnings("ignore", message="os.fork", category=RuntimeWarning)
        writer.send(None)  # start ffmpeg
    try:
        for frame in frames:
            writer.send(np.ascontiguousarray(np.pad(frame, pad, mode="edge")))
    finally:
        writer.close()

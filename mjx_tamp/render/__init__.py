"""Offscreen images and videos of scenes, executed plans and policy rollouts; the interactive viewer.

- frames.py: a reusable offscreen renderer (cameras, goal markers); snapshot.py: one frame as PNG.
- trajectory.py: a recorded motion (qpos per control step) and its replay into frames.
- plan_trace.py / rollout_trace.py: trajectories of a TAMP plan run in MuJoCo, of policy pushes in MJX.
- grid.py, video.py: tiling frames, writing GIF / MP4; viewer.py: mujoco.viewer playback.
"""

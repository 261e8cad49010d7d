"""Offscreen images of scenes (and, later, videos of plans and rollouts)."""

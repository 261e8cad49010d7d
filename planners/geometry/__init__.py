"""Generic geometric tools on any MjModel: collision checking, mink IK, OMPL motion planning, samplers."""

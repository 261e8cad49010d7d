"""Evaluation of push policies (learned or scripted) over fixed problem instances, in MJX or MuJoCo C."""

"""The push-skill environment: one task definition (task.py), two backends (cpu.py, mjx_env.py)."""

from mjx_tamp.env.cpu import PushEnv
from mjx_tamp.env.instance import PushInstance, home_instance, stack_instances
from mjx_tamp.env.state import TaskState

__all__ = ["PushEnv", "PushInstance", "TaskState", "home_instance", "stack_instances"]

"""The TIAGo block domain: the robot world, stream functions, problem builder and plan executor."""

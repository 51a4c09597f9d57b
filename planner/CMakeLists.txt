# planner module (in progress).

# Tests of the planner module.

# Tests of the tools module.

#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "graspless/model/plan.hpp"
#include "graspless/motion/trace.hpp"

// Plans and traces as numpy arrays: one row per waypoint or sample.
namespace graspless::python {

namespace py = pybind11;

// N x 3: x, y, theta of every waypoint.
py::array_t<double> plan_poses(const Plan& plan);
// N: z of every move's step, NaN at the start and at regrasps.
py::array_t<double> plan_z(const Plan& plan);
// N x fingers: the commanded normal force of force-controlled fingers, NaN for position ones.
py::array_t<double> plan_commands(const Plan& plan);

py::array_t<double> trace_times(const motion::Trace& trace);
// N x 6: x, y, z, roll, pitch, yaw of the planned or the simulated pose of every sample.
py::array_t<double> trace_poses(const motion::Trace& trace, bool simulated);
// N x fingers: the measured normal force, or whether the finger touched (1.0) or not (0.0).
py::array_t<double> trace_finger_values(const motion::Trace& trace, bool contact);

}  // namespace graspless::python

#include "arrays.hpp"

#include <limits>

namespace graspless::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::array_t<double> matrix(std::size_t rows, std::size_t columns) {
  return py::array_t<double>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
}

}  // namespace

py::array_t<double> plan_poses(const Plan& plan) {
  auto out = matrix(plan.path.size(), 3);
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const Pose& pose = plan.path[i].pose;
    const auto row = static_cast<py::ssize_t>(i);
    view(row, 0) = pose.x;
    view(row, 1) = pose.y;
    view(row, 2) = pose.theta;
  }
  return out;
}

py::array_t<double> plan_z(const Plan& plan) {
  py::array_t<double> out(static_cast<py::ssize_t>(plan.path.size()));
  auto view = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    view(static_cast<py::ssize_t>(i)) = plan.path[i].z.value_or(kNaN);
  }
  return out;
}

py::array_t<double> plan_commands(const Plan& plan) {
  const auto fingers = static_cast<std::size_t>(plan.scene.fingers.count);
  auto out = matrix(plan.path.size(), fingers);
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    for (std::size_t f = 0; f < fingers; ++f) {
      const FingerControl& control = plan.path[i].fingers[f].control;
      view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(f)) =
          control.mode == ControlMode::kForce ? control.normal_force : kNaN;
    }
  }
  return out;
}

py::array_t<double> trace_times(const motion::Trace& trace) {
  py::array_t<double> out(static_cast<py::ssize_t>(trace.samples.size()));
  auto view = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    view(static_cast<py::ssize_t>(i)) = trace.samples[i].time;
  }
  return out;
}

py::array_t<double> trace_poses(const motion::Trace& trace, bool simulated) {
  auto out = matrix(trace.samples.size(), 6);
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const motion::Pose6& p = simulated ? trace.samples[i].simulated : trace.samples[i].planned;
    const double values[6] = {p.x, p.y, p.z, p.roll, p.pitch, p.yaw};
    for (py::ssize_t k = 0; k < 6; ++k) view(static_cast<py::ssize_t>(i), k) = values[k];
  }
  return out;
}

py::array_t<double> trace_finger_values(const motion::Trace& trace, bool contact) {
  const auto fingers = static_cast<std::size_t>(trace.finger_count);
  auto out = matrix(trace.samples.size(), fingers);
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    for (std::size_t f = 0; f < fingers; ++f) {
      const motion::FingerSample& sample = trace.samples[i].fingers[f];
      view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(f)) =
          contact ? (sample.in_contact ? 1.0 : 0.0) : sample.normal_force;
    }
  }
  return out;
}

}  // namespace graspless::python

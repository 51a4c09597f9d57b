#pragma once

#include <cstdint>
#include <limits>
#include <vector>

struct glp_prob;

namespace graspless::mechanics {

// The one place GLPK is used: a small RAII linear program "maximise c^T x subject to row and
// column bounds". Rows and columns are 0-based here.
//
// Threads: Debian's GLPK 5.0 keeps its environment in thread-local storage (glp_config("TLS") is
// "_Thread_local"), so problems in different threads are independent. But every block a problem
// allocates is linked into the environment of the thread that allocated it, so a problem must be
// created, used and destroyed in one thread: deleting it in another aborts ("glp_free: memory
// allocation error"). Each thread's environment lives until the process ends unless that thread
// calls glp_free_env().
class LinearProgram {
 public:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  enum class Status { kOptimal, kInfeasible, kUnbounded, kFailed };

  struct Entry {
    int row;
    int column;
    double value;
  };

  LinearProgram();
  ~LinearProgram();
  LinearProgram(const LinearProgram&) = delete;
  LinearProgram& operator=(const LinearProgram&) = delete;

  // Replaces the whole problem. Column bounds default to [0, inf), objective to 0.
  void reset(int rows, int columns, const std::vector<Entry>& entries);
  void set_row_bounds(int row, double lo, double hi);
  void set_column_bounds(int column, double lo, double hi);
  void set_objective(int column, double coefficient);
  // Replaces one column's coefficients (the basis is kept for a warm start).
  void set_column(int column, const std::vector<int>& rows, const std::vector<double>& values);

  Status maximize();
  double objective_value() const;
  double column_value(int column) const;
  std::int64_t solves() const { return solves_; }

 private:
  glp_prob* problem_;
  std::int64_t solves_ = 0;
  std::vector<int> row_index_;
  std::vector<int> column_index_;
  std::vector<double> values_;
};

}  // namespace graspless::mechanics

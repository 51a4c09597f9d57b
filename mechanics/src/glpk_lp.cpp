#include "glpk_lp.hpp"

#include <glpk.h>

#include <cassert>
#include <cmath>

namespace graspless::mechanics {
namespace {

constexpr int kIterationLimit = 5000;

void set_bounds(glp_prob* problem, bool is_row, int index, double lo, double hi) {
  int type = GLP_FR;
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    type = lo == hi ? GLP_FX : GLP_DB;
  } else if (has_lo) {
    type = GLP_LO;
  } else if (has_hi) {
    type = GLP_UP;
  }
  const double glpk_lo = has_lo ? lo : 0.0;
  const double glpk_hi = has_hi ? hi : 0.0;
  if (is_row) {
    glp_set_row_bnds(problem, index + 1, type, glpk_lo, glpk_hi);
  } else {
    glp_set_col_bnds(problem, index + 1, type, glpk_lo, glpk_hi);
  }
}

}  // namespace

LinearProgram::LinearProgram() : problem_(glp_create_prob()) { glp_set_obj_dir(problem_, GLP_MAX); }

LinearProgram::~LinearProgram() { glp_delete_prob(problem_); }

void LinearProgram::reset(int rows, int columns, const std::vector<Entry>& entries) {
  const int old_rows = glp_get_num_rows(problem_);
  const int old_columns = glp_get_num_cols(problem_);
  // Keeping the same shape keeps GLPK's basis, which warm-starts the next solve.
  if (old_rows != rows || old_columns != columns) {
    glp_erase_prob(problem_);
    glp_set_obj_dir(problem_, GLP_MAX);
    if (rows > 0) glp_add_rows(problem_, rows);
    if (columns > 0) glp_add_cols(problem_, columns);
  }
  for (int c = 0; c < columns; ++c) {
    glp_set_col_bnds(problem_, c + 1, GLP_LO, 0.0, 0.0);
    glp_set_obj_coef(problem_, c + 1, 0.0);
  }
  row_index_.assign(1, 0);
  column_index_.assign(1, 0);
  values_.assign(1, 0.0);
  for (const Entry& entry : entries) {
    assert(entry.row >= 0 && entry.row < rows && entry.column >= 0 && entry.column < columns);
    row_index_.push_back(entry.row + 1);
    column_index_.push_back(entry.column + 1);
    values_.push_back(entry.value);
  }
  glp_load_matrix(problem_, static_cast<int>(entries.size()), row_index_.data(),
                  column_index_.data(), values_.data());
}

void LinearProgram::set_row_bounds(int row, double lo, double hi) {
  set_bounds(problem_, true, row, lo, hi);
}

void LinearProgram::set_column_bounds(int column, double lo, double hi) {
  set_bounds(problem_, false, column, lo, hi);
}

void LinearProgram::set_objective(int column, double coefficient) {
  glp_set_obj_coef(problem_, column + 1, coefficient);
}

void LinearProgram::set_column(int column, const std::vector<int>& rows,
                               const std::vector<double>& values) {
  assert(rows.size() == values.size());
  row_index_.assign(1, 0);
  values_.assign(1, 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    row_index_.push_back(rows[i] + 1);
    values_.push_back(values[i]);
  }
  glp_set_mat_col(problem_, column + 1, static_cast<int>(rows.size()), row_index_.data(),
                  values_.data());
}

LinearProgram::Status LinearProgram::maximize() {
  ++solves_;
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  parameters.presolve = GLP_OFF;
  // GLPK has no limit by default, and from a kept basis it was seen to stall forever on a
  // coupled LP (one random prism configuration in 6000); these LPs need a few hundred.
  parameters.it_lim = kIterationLimit;
  int code = glp_simplex(problem_, &parameters);
  if (code != 0) {
    // The kept basis does not fit the new coefficients (GLP_EBADB, GLP_ESING, GLP_ECOND), or
    // GLPK failed from it (GLP_EFAIL, seen on about 1 in 200 random step configurations, or
    // GLP_EITLIM): start from the standard basis.
    glp_std_basis(problem_);
    code = glp_simplex(problem_, &parameters);
  }
  if (code != 0) return Status::kFailed;
  switch (glp_get_status(problem_)) {
    case GLP_OPT:
      return Status::kOptimal;
    case GLP_NOFEAS:
      return Status::kInfeasible;
    case GLP_UNBND:
      return Status::kUnbounded;
    default:
      return Status::kFailed;
  }
}

double LinearProgram::objective_value() const { return glp_get_obj_val(problem_); }

double LinearProgram::column_value(int column) const {
  return glp_get_col_prim(problem_, column + 1);
}

}  // namespace graspless::mechanics

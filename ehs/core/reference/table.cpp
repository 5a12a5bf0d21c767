#include "ehs/core/reference/table.hpp"

namespace ehs {

void TableParams::validate(check::Problems& problems) const {
  validate_samples(problems, role, file, t_s, y_m, lines);
}

void TableParams::validate() const { check::throw_if_invalid(*this); }

void TableParams::validate_horizon(check::Problems& problems, double duration_s) const {
  validate_samples_horizon(problems, role, file, t_s, lines, duration_s);
}

namespace {
// The samples, checked with the file's name and lines in the messages before they are taken.
const TableParams& checked(const TableParams& p) {
  p.validate();
  return p;
}
}  // namespace

TableTrajectory::TableTrajectory(const TableParams& params)
    : curve_(checked(params).t_s, params.y_m, params.interpolation, params.role) {}

}  // namespace ehs

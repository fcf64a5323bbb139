#include "tcbench/box.hpp"

#include <cmath>
#include <limits>

namespace tcbench {

double Box::violation(const VectorView& z) const {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (std::isnan(z(i))) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, lower(i) - z(i), z(i) - upper(i)});
  }
  return worst;
}

Box Box::uniform(int dim, double lo, double hi) {
  return Box{Vector::Constant(dim, lo), Vector::Constant(dim, hi)};
}

}  // namespace tcbench

#include <stdexcept>

#include "solver/lbfgs.h"
#include "solver/nlopt_lbfgs.h"
#include "solver/verlet.h"

namespace rbc::solver {

Result solve(energy::Model& model, const std::vector<double>& x0, const Options& o, const Progress& progress) {
  Monitor mon(model, o, progress);
  Result r;
  if (o.method == "lbfgs") r = lbfgs(model, x0, o, mon);
  else if (o.method == "nlopt") r = nlopt_lbfgs(model, x0, o, mon);
  else if (o.method == "verlet") r = verlet(model, x0, o, mon);
  else throw std::invalid_argument("unknown solver '" + o.method + "'");
  r.method = o.method;
  mon.finish(r);
  return r;
}

}  // namespace rbc::solver

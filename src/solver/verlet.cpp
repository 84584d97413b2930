#include "solver/verlet.h"

#include <cmath>

namespace rbc::solver {

Result verlet(Problem& problem, const Options& o, const Hooks& hooks, Monitor& mon) {
  Result r;
  const std::size_t n = problem.x().size();
  std::vector<double> x = problem.x(), v(n, 0.0), g, xn(n), vh(n), gn;
  double t = 0, dt = o.dt;
  const double m = o.mass, mu = o.damping;
  long step = 0;
  int halvings = 0, consecutive = 0, good = 0;
  // Stuck: an element held at its barrier keeps Δt tiny, so time stops advancing while steps are
  // spent. Checked every 10 000 steps: less than 1e-3 of the nominal progress (10 000·Δt) means stop.
  constexpr long kWindow = 10000;
  double t_window = 0;
  if (const Checkpoint* c = hooks.resume) {  // the whole integrator state: the trajectory continues exactly
    x = c->x, v = c->v, t = c->time, dt = c->dt, step = c->iteration, good = c->good_steps, t_window = c->t_window;
    r.x_previous = c->x_previous;
    problem.add_evaluations(c->evaluations);
  }
  energy::Evaluation e = problem.evaluate(x, g);
  auto state = [&] {
    return Checkpoint{"verlet", step, problem.evaluations(), t, dt, good, t_window, x, v, r.x_previous, {}};
  };
  std::string limited_term;
  if (!hooks.resume) mon.record(step, t, x, e, g, true);  // a resumed run's first row is already written
  while (true) {
    if (mon.done(g, r)) break;
    if (t >= o.t_max) {
      r.stop_reason = "t_max";
      break;
    }
    // 1–2: half kick with drag, drift.
    for (std::size_t i = 0; i < n; ++i) {
      vh[i] = v[i] + dt / (2 * m) * (-g[i] - mu * v[i]);
      xn[i] = x[i] + dt * vh[i];
    }
    // 3: forces; the guard: a step that crosses a limit is redone with Δt/2.
    const energy::Evaluation en = problem.evaluate(xn, gn);
    if (!en.feasible || !std::isfinite(en.total)) {
      dt *= 0.5;
      ++halvings;
      good = 0;
      limited_term = en.violation.term;
      if (++consecutive > 30) {
        r.stop_reason = "solver_error";
        r.message = "time step halved 30 times in a row at a limit (" + en.violation.term + ")";
        break;
      }
      continue;
    }
    consecutive = 0;
    // After a run of good steps the time step grows back towards its nominal value.
    if (dt < o.dt && ++good >= 20) dt = std::min(o.dt, 2 * dt), good = 0;
    // 4: second half kick, the drag implicit.
    for (std::size_t i = 0; i < n; ++i) v[i] = (vh[i] + dt / (2 * m) * -gn[i]) / (1 + mu * dt / (2 * m));
    r.x_previous = x;
    x.swap(xn);
    g.swap(gn);
    e = en;
    t += dt;
    ++step;
    if (step % kWindow == 0) {
      if (t - t_window < 1e-3 * kWindow * o.dt) {
        r.stop_reason = "stuck_at_limit";
        r.message = "an element of term '" + limited_term + "' is held at its barrier: simulated time advanced " +
                    std::to_string(t - t_window) + " τ in " + std::to_string(kWindow) +
                    " steps; try a smaller dynamics.dt, larger dynamics.mass and dynamics.damping, or a finer mesh";
        break;
      }
      t_window = t;
    }
    mon.record(step, t, x, e, g);
    if (hooks.checkpoint && o.checkpoint_every > 0 && step % o.checkpoint_every == 0) hooks.checkpoint(state());
  }
  mon.record(step, t, x, e, g, true);
  r.final_state = state();
  r.x = x;
  r.iterations = step;
  if (halvings)
    r.message += (r.message.empty() ? "" : "; ") + std::string("time step halved ") + std::to_string(halvings) +
                 " times by the limit guard";
  return r;
}

}  // namespace rbc::solver

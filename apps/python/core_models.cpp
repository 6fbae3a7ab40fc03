// mdplab._core, part one: the model (zero-copy views of its arrays), Cassandra files, the
// problem registry, and the exact solvers with their certified results. The GIL is released
// while a solver runs; Ctrl-C stops it through the solver's observer (Interrupter).
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "core.hpp"
#include "mdp/io/cassandra.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/finite_horizon.hpp"
#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/q_values.hpp"
#include "mdp/solve/solver.hpp"

namespace mdplab_py {
namespace {

template <class T>
using Array = py::array_t<T, py::array::c_style | py::array::forcecast>;

template <class T>
std::vector<T> to_vector(const Array<T>& a, const char* what) {
  if (a.ndim() != 1)
    throw mdp::ModelError(std::string(what) + " must be one-dimensional (it has " +
                          std::to_string(a.ndim()) + " dimensions)");
  return std::vector<T>(a.data(), a.data() + a.size());
}

// Builds a model from its state–action row arrays (validated by mdp::Mdp, whose ModelError
// names the state and action of the first violation). The Python layer checks shapes, dtypes
// and offsets before calling, so that no malformed offset reaches the library.
MdpPtr mdp_from_data(const Array<std::int64_t>& state_rows, const Array<std::int32_t>& row_action,
                     const Array<std::int64_t>& row_nonzeros, const Array<std::int32_t>& next_state,
                     const Array<double>& probability, const Array<double>& reward, double discount,
                     std::vector<std::string> state_names, std::vector<std::string> action_names,
                     std::optional<Array<double>> start, std::string name, bool cost,
                     double row_sum_tolerance) {
  mdp::MdpData d;
  d.state_names = std::move(state_names);
  d.action_names = std::move(action_names);
  d.state_rows = to_vector(state_rows, "state_rows");
  d.row_action = to_vector(row_action, "row_action");
  d.row_nonzeros = to_vector(row_nonzeros, "row_nonzeros");
  d.next_state = to_vector(next_state, "next_state");
  d.probability = to_vector(probability, "probability");
  d.reward = to_vector(reward, "reward");
  d.discount = discount;
  d.sense = cost ? mdp::Sense::cost : mdp::Sense::reward;
  if (cost)
    for (double& r : d.reward) r = -r;
  if (start) d.start = to_vector(*start, "start");
  d.name = std::move(name);
  return std::make_shared<mdp::Mdp>(std::move(d), row_sum_tolerance);
}

py::dict grid_dict(const mdp::problems::GridLayout& g) {
  py::dict d;
  d["rows"] = g.rows;
  d["cols"] = g.cols;
  d["cell_state"] = g.cell_state;
  d["cell_kind"] = std::string(g.cell_kind.begin(), g.cell_kind.end());
  d["action_moves"] = g.action_moves;
  d["action_labels"] = g.action_labels;
  d["column_labels"] = g.column_labels;
  d["column_caption"] = g.column_caption;
  d["row_labels"] = g.row_labels;
  d["row_caption"] = g.row_caption;
  return d;
}

// A solver's result together with the model it refers to (for action names and Q layout).
struct PySolution {
  MdpPtr m;
  mdp::Solution s;
  // The optimal rows of each state, computed on first use (a pass over the model).
  std::optional<std::vector<std::vector<mdp::RowIndex>>> optimal;
};

// Action indices (into action_names) of a row policy; -1 in terminal states.
std::vector<std::int32_t> policy_actions(const mdp::Mdp& m, const mdp::Policy& p) {
  std::vector<std::int32_t> a(p.size(), -1);
  for (std::size_t s = 0; s < p.size(); ++s)
    if (p[s] != mdp::kNoRow) a[s] = m.row_action(p[s]);
  return a;
}

py::dict trace_dict(const std::vector<mdp::IterationRecord>& t) {
  std::vector<std::int64_t> it, changes;
  std::vector<double> max_change, span, bound, seconds;
  for (const auto& r : t) {
    it.push_back(r.iteration);
    changes.push_back(r.policy_changes);
    max_change.push_back(r.max_change);
    span.push_back(r.span);
    bound.push_back(r.bound);
    seconds.push_back(r.seconds);
  }
  py::dict d;
  d["iteration"] = owned_array(std::move(it));
  d["max_change"] = owned_array(std::move(max_change));
  d["span"] = owned_array(std::move(span));
  d["policy_changes"] = owned_array(std::move(changes));
  d["bound"] = owned_array(std::move(bound));
  d["seconds"] = owned_array(std::move(seconds));
  return d;
}

std::unique_ptr<PySolution> run_solve(MdpPtr m, const std::string& method, double epsilon,
                                      std::int64_t max_iterations, int mpi_sweeps,
                                      const std::string& evaluation, bool compute_q,
                                      bool record_trace) {
  const mdp::SolveMethod sm = mdp::parse_solve_method(method);
  mdp::SolveOptions o;
  o.epsilon = epsilon;
  o.max_iterations = max_iterations;
  o.mpi_sweeps = mpi_sweeps;
  o.evaluation = mdp::parse_evaluation_method(evaluation);
  o.compute_q = compute_q;
  o.record_trace = record_trace;
  Interrupter stop;
  o.observer = [&stop](const mdp::IterationRecord&) { return stop.poll(); };
  auto out = std::make_unique<PySolution>();
  out->m = m;
  {
    py::gil_scoped_release release;
    out->s = mdp::solve(*m, sm, o);
  }
  stop.rethrow();
  return out;
}

mdp::Policy rows_from_array(const mdp::Mdp& m, const Array<std::int64_t>& rows) {
  if (rows.ndim() != 1 || rows.size() != m.num_states())
    throw mdp::InvalidArgument("a policy needs one row per state (" +
                               std::to_string(m.num_states()) + "), got an array of size " +
                               std::to_string(rows.size()));
  mdp::Policy p(rows.data(), rows.data() + rows.size());
  mdp::validate_policy(m, p);
  return p;
}

py::dict evaluation_dict(const mdp::Evaluation& e) {
  py::dict d;
  d["value"] = owned_array(e.value);
  d["error_bound"] = e.error_bound;
  d["method"] = mdp::to_string(e.method);
  d["iterations"] = e.iterations;
  d["seconds"] = e.seconds;
  d["residual"] = e.residual;
  d["inverse_norm"] = e.inverse_norm;
  return d;
}

}  // namespace

void bind_models(py::module_& m) {
  py::class_<mdp::Mdp, std::shared_ptr<mdp::Mdp>>(
      m, "Mdp",
      "A validated finite MDP in state–action row form (docs/model.md): row k is one pair "
      "(s, a); the rows of state s are state_rows[s]..state_rows[s+1] (none: s is terminal); "
      "the transitions of row k are the nonzeros row_nonzeros[k]..row_nonzeros[k+1]. Build one "
      "with Mdp.from_arrays (pymdptoolbox layouts), Mdp.from_csr, read_cassandra or "
      "problems.make. Immutable; the array properties are read-only views (no copy).")
      .def_static("_from_data", &mdp_from_data, py::arg("state_rows"), py::arg("row_action"),
                  py::arg("row_nonzeros"), py::arg("next_state"), py::arg("probability"),
                  py::arg("reward"), py::arg("discount"), py::arg("state_names"),
                  py::arg("action_names"), py::arg("start") = py::none(), py::arg("name") = "",
                  py::arg("cost") = false, py::arg("row_sum_tolerance") = 1e-9)
      .def_property_readonly("num_states", &mdp::Mdp::num_states, "Number of states S.")
      .def_property_readonly("num_actions", &mdp::Mdp::num_actions,
                             "Number of distinct action names A.")
      .def_property_readonly("num_rows", &mdp::Mdp::num_rows,
                             "Number of state–action rows (Σ_s |A(s)|).")
      .def_property_readonly("num_nonzeros", &mdp::Mdp::num_nonzeros,
                             "Number of nonzero transitions.")
      .def_property_readonly("discount", &mdp::Mdp::discount, "The discount γ ∈ (0, 1].")
      .def_property_readonly("name", &mdp::Mdp::name, "Where the model came from.")
      .def_property_readonly(
          "is_cost", [](const mdp::Mdp& x) { return x.sense() == mdp::Sense::cost; },
          "True when the model's numbers are costs (stored negated; values are reported as "
          "rewards, i.e. negated costs, by every array of this module).")
      .def_property_readonly("state_names", &mdp::Mdp::state_names, "One name per state.")
      .def_property_readonly("action_names", &mdp::Mdp::action_names,
                             "The global list of action names.")
      .def_property_readonly(
          "state_rows",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().state_rows(), self);
          },
          "Row offsets per state, size S+1 (int64 view).")
      .def_property_readonly(
          "row_actions",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().row_actions(), self);
          },
          "The action index of each row (int32 view).")
      .def_property_readonly(
          "row_nonzeros",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().row_nonzeros(), self);
          },
          "Nonzero offsets per row, size rows+1 (int64 view).")
      .def_property_readonly(
          "next_states",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().next_states(), self);
          },
          "Successor of each nonzero (int32 view).")
      .def_property_readonly(
          "probabilities",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().probabilities(), self);
          },
          "P(s'|s,a) of each nonzero (float64 view).")
      .def_property_readonly(
          "nonzero_rewards",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().rewards(), self);
          },
          "R(s,a,s') of each nonzero, in maximisation form (float64 view).")
      .def_property_readonly(
          "expected_rewards",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().expected_rewards(), self);
          },
          "r(s,a) = Σ_s' P R of each row, in maximisation form (float64 view).")
      .def_property_readonly(
          "start_distribution",
          [](py::object self) {
            return readonly_view(self.cast<const mdp::Mdp&>().start_distribution(), self);
          },
          "The start distribution (empty when the model has none).")
      .def_property_readonly(
          "terminal",
          [](const mdp::Mdp& x) {
            std::vector<bool> t(static_cast<std::size_t>(x.num_states()));
            for (mdp::StateIndex s = 0; s < x.num_states(); ++s) t[s] = x.is_terminal(s);
            py::array_t<bool> a(static_cast<py::ssize_t>(t.size()));
            for (std::size_t s = 0; s < t.size(); ++s) a.mutable_at(s) = t[s];
            return a;
          },
          "A bool per state: True when the state has no actions (its value is 0).")
      .def(
          "with_discount",
          [](const mdp::Mdp& x, double gamma) {
            mdp::MdpData d = x.data();
            d.discount = gamma;
            return std::make_shared<mdp::Mdp>(std::move(d));
          },
          py::arg("discount"), "A copy of the model with another discount.")
      .def("__repr__", [](const mdp::Mdp& x) {
        return "<mdplab.Mdp '" + x.name() + "': " + std::to_string(x.num_states()) + " states, " +
               std::to_string(x.num_actions()) + " actions, " + std::to_string(x.num_rows()) +
               " rows, " + std::to_string(x.num_nonzeros()) + " transitions, discount " +
               py::repr(py::float_(x.discount())).cast<std::string>() + ">";
      });

  m.def(
      "_read_cassandra",
      [](const std::string& path, std::optional<double> discount, double row_sum_tolerance,
         bool lenient, std::size_t max_memory_bytes, std::optional<std::string> text) {
        mdp::CassandraReadOptions o;
        o.discount = discount;
        o.row_sum_tolerance = row_sum_tolerance;
        o.lenient = lenient;
        o.max_memory_bytes = max_memory_bytes;
        std::optional<mdp::CassandraModel> cm;
        {
          py::gil_scoped_release release;
          if (text) {
            std::istringstream in(*text);
            cm.emplace(mdp::read_cassandra(in, path, o));
          } else {
            cm.emplace(mdp::read_cassandra_file(path, o));
          }
        }
        auto model = std::make_shared<mdp::Mdp>(std::move(cm->mdp));
        return py::make_tuple(model, cm->is_pomdp, cm->num_observations, cm->warnings);
      },
      py::arg("path"), py::arg("discount") = py::none(), py::arg("row_sum_tolerance") = 1e-5,
      py::arg("lenient") = true, py::arg("max_memory_bytes") = std::size_t{8} << 30,
      py::arg("text") = py::none());
  m.def(
      "_cassandra_text",
      [](const mdp::Mdp& x) {
        std::ostringstream out;
        mdp::write_cassandra(out, x);
        return out.str();
      },
      py::arg("mdp"));

  m.def("_problem_list", [] {
    py::list out;
    for (const auto& p : mdp::problems::list_problems()) {
      py::list params;
      for (const auto& q : p.parameters) {
        py::dict d;
        d["name"] = q.name;
        d["default"] = q.default_value;
        d["description"] = q.description;
        d["type"] = std::string(mdp::to_string(q.type));
        d["choices"] = q.choices;
        params.append(d);
      }
      py::dict d;
      d["name"] = p.name;
      d["description"] = p.description;
      d["parameters"] = params;
      out.append(d);
    }
    return out;
  });
  m.def(
      "_make_problem",
      [](const std::string& spec) {
        std::optional<mdp::problems::Problem> p;
        {
          py::gil_scoped_release release;
          p.emplace(mdp::problems::make_problem(spec));
        }
        auto model = std::make_shared<mdp::Mdp>(std::move(p->mdp));
        py::object grid = p->grid ? py::object(grid_dict(*p->grid)) : py::object(py::none());
        return py::make_tuple(model, grid);
      },
      py::arg("spec"));

  py::class_<PySolution>(m, "Solution",
                         "The certified result of an exact solver (mdplab.solve). Values are "
                         "in reward form; arrays are read-only views of the result.")
      .def_property_readonly(
          "method", [](const PySolution& r) { return mdp::to_string(r.s.method); },
          "The solver: 'vi', 'gs', 'pi', 'mpi' or 'lp'.")
      .def_property_readonly(
          "value",
          [](py::object self) { return readonly_view(self.cast<PySolution&>().s.value, self); },
          "V per state: the midpoint of the certified interval (vi, gs, mpi) or the exact value "
          "of the returned policy (pi, lp, discount 1).")
      .def_property_readonly(
          "lower",
          [](py::object self) { return readonly_view(self.cast<PySolution&>().s.lower, self); },
          "Certified lower bound on V* per state.")
      .def_property_readonly(
          "upper",
          [](py::object self) { return readonly_view(self.cast<PySolution&>().s.upper, self); },
          "Certified upper bound on V* per state.")
      .def_property_readonly(
          "policy_rows",
          [](py::object self) { return readonly_view(self.cast<PySolution&>().s.policy, self); },
          "The greedy policy as a row per state (-1 in terminal states).")
      .def_property_readonly(
          "policy",
          [](const PySolution& r) { return owned_array(policy_actions(*r.m, r.s.policy)); },
          "The greedy policy as an action index per state (-1 in terminal states).")
      .def_property_readonly(
          "q",
          [](py::object self) -> py::object {
            const auto& r = self.cast<PySolution&>();
            if (r.s.q.empty()) return py::none();
            return readonly_view(r.s.q, self);
          },
          "Q per state–action row (solve(..., q=True)), else None.")
      .def_property_readonly(
          "error_bound", [](const PySolution& r) { return r.s.error_bound; },
          "Guaranteed bound on max_s |value(s) − V*(s)|.")
      .def_property_readonly(
          "iterations", [](const PySolution& r) { return r.s.iterations; }, "Iterations performed.")
      .def_property_readonly(
          "seconds", [](const PySolution& r) { return r.s.seconds; }, "The solver's own wall time.")
      .def_property_readonly(
          "partial", [](const PySolution& r) { return r.s.partial; },
          "True when the solver was stopped early.")
      .def_property_readonly(
          "polish_steps", [](const PySolution& r) { return r.s.polish_steps; },
          "Policy-iteration steps spent certifying the result.")
      .def_property_readonly(
          "optimal_actions",
          [](PySolution& r) {
            if (!r.optimal)
              r.optimal = mdp::optimal_actions(
                  *r.m, r.s.value, mdp::optimal_action_tolerance(r.s.value, r.s.error_bound));
            py::list out;
            for (const auto& rows : *r.optimal) {
              py::list a;
              for (auto k : rows) a.append(r.m->row_action(k));
              out.append(a);
            }
            return out;
          },
          "For every state, every action index whose Q is within the certified tolerance of "
          "the best (all optimal actions, ties included); empty for terminal states.")
      .def_property_readonly(
          "trace", [](const PySolution& r) { return trace_dict(r.s.trace); },
          "Per-iteration records as arrays: iteration, max_change, span, policy_changes, "
          "bound, seconds.")
      .def_property_readonly(
          "evaluation_method",
          [](const PySolution& r) -> py::object {
            if (!r.s.evaluation_method) return py::none();
            return py::str(mdp::to_string(*r.s.evaluation_method));
          },
          "The linear solver of the last exact policy evaluation ('direct', 'iterative'), or "
          "None.")
      .def("__repr__", [](const PySolution& r) {
        return "<mdplab.Solution " + mdp::to_string(r.s.method) + ": " +
               std::to_string(r.s.iterations) + " iterations, error bound " +
               py::repr(py::float_(r.s.error_bound)).cast<std::string>() + ">";
      });

  m.def("_solve", &run_solve, py::arg("mdp"), py::arg("method"), py::arg("epsilon"),
        py::arg("max_iterations"), py::arg("mpi_sweeps"), py::arg("evaluation"), py::arg("q"),
        py::arg("trace"));
  m.def(
      "solver_methods",
      [] {
        std::vector<std::string> names;
        for (auto s : mdp::solver_methods()) names.push_back(mdp::to_string(s));
        return names;
      },
      "The short names of the exact solvers: vi, gs, pi, mpi, lp.");
  m.def(
      "_evaluate_rows",
      [](const mdp::Mdp& x, const Array<std::int64_t>& rows, const std::string& method) {
        mdp::Policy p = rows_from_array(x, rows);
        mdp::EvaluationOptions o;
        o.method = mdp::parse_evaluation_method(method);
        std::optional<mdp::Evaluation> e;
        {
          py::gil_scoped_release release;
          e.emplace(mdp::evaluate_policy(x, p, o));
        }
        return evaluation_dict(*e);
      },
      py::arg("mdp"), py::arg("rows"), py::arg("method"));
  m.def(
      "_evaluate_stochastic",
      [](const mdp::Mdp& x, const Array<double>& pi, const std::string& method) {
        mdp::StochasticPolicy p = to_vector(pi, "policy");
        if (p.size() != static_cast<std::size_t>(x.num_rows()))
          throw mdp::InvalidArgument("a stochastic policy needs one probability per row (" +
                                     std::to_string(x.num_rows()) + "), got " +
                                     std::to_string(p.size()));
        mdp::validate_policy(x, p);
        mdp::EvaluationOptions o;
        o.method = mdp::parse_evaluation_method(method);
        std::optional<mdp::Evaluation> e;
        {
          py::gil_scoped_release release;
          e.emplace(mdp::evaluate_policy(x, p, o));
        }
        return evaluation_dict(*e);
      },
      py::arg("mdp"), py::arg("pi"), py::arg("method"));
  m.def(
      "_finite_horizon",
      [](const mdp::Mdp& x, int horizon, std::optional<Array<double>> terminal) {
        std::vector<double> tv;
        if (terminal) {
          tv = to_vector(*terminal, "terminal_values");
          if (tv.size() != static_cast<std::size_t>(x.num_states()))
            throw mdp::InvalidArgument("terminal_values needs one value per state (" +
                                       std::to_string(x.num_states()) + "), got " +
                                       std::to_string(tv.size()));
        }
        std::optional<mdp::FiniteHorizonSolution> f;
        {
          py::gil_scoped_release release;
          f.emplace(mdp::finite_horizon(x, horizon, terminal ? &tv : nullptr));
        }
        const auto S = static_cast<py::ssize_t>(x.num_states());
        py::array_t<double> value({static_cast<py::ssize_t>(f->value.size()), S});
        for (std::size_t t = 0; t < f->value.size(); ++t)
          std::copy(f->value[t].begin(), f->value[t].end(), value.mutable_data(t, 0));
        py::array_t<std::int32_t> policy({static_cast<py::ssize_t>(f->policy.size()), S});
        for (std::size_t t = 0; t < f->policy.size(); ++t) {
          const auto a = policy_actions(x, f->policy[t]);
          std::copy(a.begin(), a.end(), policy.mutable_data(t, 0));
        }
        py::dict d;
        d["value"] = value;
        d["policy"] = policy;
        d["error_bound"] = f->error_bound;
        d["seconds"] = f->seconds;
        return d;
      },
      py::arg("mdp"), py::arg("horizon"), py::arg("terminal_values") = py::none());
  m.def(
      "_q_values",
      [](const mdp::Mdp& x, const Array<double>& v) {
        std::vector<double> vv = to_vector(v, "values");
        if (vv.size() != static_cast<std::size_t>(x.num_states()))
          throw mdp::InvalidArgument("values need one entry per state");
        return owned_array(mdp::q_values(x, vv));
      },
      py::arg("mdp"), py::arg("values"));
}

}  // namespace mdplab_py

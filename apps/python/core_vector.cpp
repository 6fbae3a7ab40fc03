// mdplab._core, part three: the approximate (vector) learners on continuous tasks — the lab's
// `run_vector_learn`, the code path of `mdplab learn --problem mountain-car --algo
// sarsa-linear`, returning the CLI's JSON document; and a vector learner driven a step at a
// time over a `_VectorEnv`, with the guards that turn a call out of order into an exception
// (the library leaves it undefined). The GIL is released while runs train; Ctrl-C stops them
// through the progress callback.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core.hpp"
#include "mdp/experiment/vector_run.hpp"
#include "mdp/lab/vector_learn.hpp"
#include "mdp/lab/vector_learn_report.hpp"
#include "mdp/learn/vector_catalogue.hpp"
#include "mdp/learn/vector_learner.hpp"
#include "mdp/model/error.hpp"
#include "mdp/util/random.hpp"

namespace mdplab_py {
namespace {

// Python keyword arguments as the lab's settings of `info`, each named in messages as the
// keyword the user wrote. A keyword is the declared key itself (`batch_size`), or with a
// trailing underscore for a Python keyword (`lambda_`), or with underscores for the dashes of a
// key (`initial_value` for `initial-value`).
std::vector<mdp::lab::GivenVectorSetting> python_settings(
    const mdp::VectorAlgorithmInfo& info, const std::map<std::string, std::string>& params) {
  std::vector<mdp::lab::GivenVectorSetting> out;
  for (const auto& [word, v] : params) {
    std::string key = word;
    while (!key.empty() && key.back() == '_') key.pop_back();
    if (!mdp::find_parameter(info.parameters, key)) {
      std::string dashed = key;
      std::replace(dashed.begin(), dashed.end(), '_', '-');
      if (mdp::find_parameter(info.parameters, dashed)) key = dashed;
    }
    out.push_back({key, v, word});
  }
  return out;
}

// `mdplab learn` with a vector learner: the same request the CLI builds from its flags.
std::string run_learn_vector(
    const std::string& problem, const std::string& algorithm,
    const std::map<std::string, std::string>& params, std::optional<std::int64_t> episodes,
    std::optional<std::int64_t> steps, std::optional<std::int64_t> max_episode_steps, int runs,
    std::uint64_t seed, int threads, std::optional<std::int64_t> eval_every,
    std::optional<int> eval_episodes, bool gamma_given, bool policy_given, bool no_reference) {
  mdp::lab::VectorLearnRequest q;
  q.problem = problem;
  q.algorithm = algorithm;
  q.settings = python_settings(
      mdp::vector_algorithm_info(mdp::lab::vector_algorithm_name(algorithm)), params);
  q.training = mdp::lab::TrainingRequest{episodes, steps, max_episode_steps};
  q.runs = runs;
  q.seed = seed;
  q.threads = threads;
  if (eval_every) {
    if (*eval_every < 1)
      throw mdp::InvalidArgument("eval_every must be a positive number of episodes, got " +
                                 std::to_string(*eval_every));
    q.eval_every = *eval_every;
  }
  if (eval_episodes) {
    if (*eval_episodes < 0)
      throw mdp::InvalidArgument("eval_episodes must be non-negative, got " +
                                 std::to_string(*eval_episodes));
    q.eval_episodes = *eval_episodes;
  }
  q.gamma_given = gamma_given;
  q.policy_given = policy_given;
  q.no_reference = no_reference;
  Interrupter stop;
  q.on_progress = [&stop](std::int64_t, std::int64_t, bool) { return stop.poll(); };
  std::optional<mdp::lab::VectorLearnRun> run;
  {
    py::gil_scoped_release release;
    run.emplace(mdp::lab::run_vector_learn(q));
  }
  stop.rethrow();
  return mdp::lab::vector_learn_json(run->report()).dump();
}

// A vector learner over a _VectorEnv, which it keeps alive (the learner was made for that
// task's observation bounds), with the step protocol tracked: the library's learners assume
// start → (act → observe)* → end and would read stale state otherwise.
struct PyVectorLearner {
  enum class Phase { idle, choosing, acted, over };
  std::shared_ptr<PyVectorEnv> env;
  const mdp::VectorAlgorithmInfo* info = nullptr;
  mdp::ParameterValues settings;
  std::unique_ptr<mdp::VectorLearner> learner;
  Phase phase = Phase::idle;
  int last_action = -1;
  std::int64_t episodes = 0;
  std::int64_t steps = 0;

  // `obs` as an observation of this task: the right length, finite.
  std::vector<double> observation(
      const py::array_t<double, py::array::c_style | py::array::forcecast>& obs,
      const char* what) const {
    const auto n = static_cast<py::ssize_t>(env->env->observation_size());
    if (obs.ndim() != 1 || obs.shape(0) != n)
      throw mdp::InvalidArgument(std::string(what) + ": an observation of " + env->env->name() +
                                 " is a 1-D array of " + std::to_string(n) + " numbers");
    std::vector<double> v(obs.data(), obs.data() + n);
    for (double x : v)
      if (!std::isfinite(x))
        throw mdp::InvalidArgument(std::string(what) + ": the observation has a NaN or infinity");
    return v;
  }
};

std::shared_ptr<PyVectorLearner> make_py_vector_learner(
    std::shared_ptr<PyVectorEnv> env, const std::string& algorithm,
    const std::map<std::string, std::string>& params, mdp::Rng& rng) {
  auto out = std::make_shared<PyVectorLearner>();
  out->info = &mdp::vector_algorithm_info(mdp::lab::vector_algorithm_name(algorithm));
  out->settings =
      mdp::lab::vector_settings(*out->info, algorithm, python_settings(*out->info, params));
  // As run_vector_experiment makes run i's learner: initial weights from the run's generator.
  out->learner = mdp::make_vector_learner(*out->info, *env->env, out->settings, rng);
  out->env = std::move(env);
  return out;
}

}  // namespace

void bind_vector_learning(py::module_& m) {
  m.def("_learn_vector", &run_learn_vector, py::arg("problem"), py::arg("algorithm"),
        py::arg("params"), py::arg("episodes"), py::arg("steps"), py::arg("max_episode_steps"),
        py::arg("runs"), py::arg("seed"), py::arg("threads"), py::arg("eval_every"),
        py::arg("eval_episodes"), py::arg("gamma_given"), py::arg("policy_given"),
        py::arg("no_reference"));
  m.def("_is_vector_algorithm",
        [](const std::string& algorithm) { return mdp::lab::is_vector_algorithm(algorithm); });
  m.def("_refuse_vector_options",
        [](const std::string& algorithm, const std::vector<std::string>& given) {
          mdp::lab::refuse_vector_options(algorithm, given, "mdplab.learners()");
        });
  m.def("_vector_learner_list", [] {
    py::list out;
    for (const auto& a : mdp::vector_algorithms()) {
      py::list params;
      for (const auto& q : a.parameters) {
        py::dict d;
        d["name"] = q.name;
        d["default"] = q.default_value;
        d["description"] = q.description;
        params.append(d);
      }
      py::dict d;
      d["name"] = a.name;
      d["title"] = a.title;
      d["source"] = a.source;
      d["parameters"] = params;
      out.append(d);
    }
    return out;
  });

  using Phase = PyVectorLearner::Phase;
  using Obs = py::array_t<double, py::array::c_style | py::array::forcecast>;
  py::class_<PyVectorLearner, std::shared_ptr<PyVectorLearner>>(
      m, "_VectorLearner",
      "An approximate control learner on a continuous task, driven a step at a time (the core "
      "of mdplab.VectorLearner).")
      .def(py::init(&make_py_vector_learner), py::arg("env"), py::arg("algorithm"),
           py::arg("params"), py::arg("rng"))
      .def_property_readonly("algorithm", [](const PyVectorLearner& l) { return l.info->name; })
      .def_property_readonly("settings",
                             [](const PyVectorLearner& l) {
                               std::map<std::string, std::string> s;
                               for (const auto& p : l.info->parameters) {
                                 const auto it = l.settings.find(p.name);
                                 s[p.name] = it != l.settings.end() ? it->second : p.default_value;
                               }
                               return s;
                             })
      .def_property_readonly("num_actions",
                             [](const PyVectorLearner& l) { return l.learner->num_actions(); })
      .def_property_readonly("in_episode",
                             [](const PyVectorLearner& l) { return l.phase != Phase::idle; })
      .def_property_readonly("episodes", [](const PyVectorLearner& l) { return l.episodes; })
      .def_property_readonly("steps", [](const PyVectorLearner& l) { return l.steps; })
      .def_property_readonly("updates",
                             [](const PyVectorLearner& l) { return l.learner->updates(); })
      .def(
          "start_episode",
          [](PyVectorLearner& l, const Obs& obs) {
            if (l.phase != Phase::idle)
              throw mdp::InvalidArgument("start_episode: an episode is under way (end_episode)");
            const std::vector<double> s0 = l.observation(obs, "start_episode");
            l.learner->start_episode(s0);
            l.phase = Phase::choosing;
          },
          py::arg("observation"))
      .def(
          "act",
          [](PyVectorLearner& l, mdp::Rng& rng) {
            if (l.phase == Phase::idle)
              throw mdp::InvalidArgument("act: no episode under way (start_episode)");
            if (l.phase == Phase::acted)
              throw mdp::InvalidArgument("act: the last action is not observed yet (observe)");
            if (l.phase == Phase::over)
              throw mdp::InvalidArgument("act: the episode ended (end_episode)");
            l.last_action = l.learner->act(rng);
            l.phase = Phase::acted;
            return l.last_action;
          },
          py::arg("rng"))
      .def(
          "observe",
          [](PyVectorLearner& l, int action, double reward, const Obs& next, bool terminated,
             bool truncated, mdp::Rng& rng) {
            if (l.phase != Phase::acted)
              throw mdp::InvalidArgument("observe: no action taken since the last observe (act)");
            if (action != l.last_action)
              throw mdp::InvalidArgument(
                  "observe: action " + std::to_string(action) + " is not the action act() chose (" +
                  std::to_string(l.last_action) + "): an on-policy learner's update depends on it");
            if (!std::isfinite(reward))
              throw mdp::InvalidArgument("observe: the reward is NaN or infinite");
            const std::vector<double> s1 = l.observation(next, "observe");
            mdp::VectorTransition t;
            t.action = action;
            t.reward = reward;
            t.next = s1;
            t.terminated = terminated;
            t.truncated = truncated;
            l.learner->observe(t, rng);
            ++l.steps;
            l.phase = terminated || truncated ? Phase::over : Phase::choosing;
          },
          py::arg("action"), py::arg("reward"), py::arg("next"), py::arg("terminated"),
          py::arg("truncated"), py::arg("rng"))
      .def("end_episode",
           [](PyVectorLearner& l) {
             if (l.phase == Phase::idle)
               throw mdp::InvalidArgument("end_episode: no episode under way (start_episode)");
             if (l.phase != Phase::over)
               throw mdp::InvalidArgument(
                   "end_episode: the episode has not ended (observe a step with terminated=True "
                   "or truncated=True first)");
             l.learner->end_episode();
             l.phase = Phase::idle;
             ++l.episodes;
           })
      .def(
          "run_episode",
          [](PyVectorLearner& l, mdp::Rng& rng, std::int64_t max_steps) {
            if (l.phase != Phase::idle)
              throw mdp::InvalidArgument("run_episode: an episode is under way (end_episode)");
            if (max_steps < 0) throw mdp::InvalidArgument("run_episode: max_steps must be >= 0");
            mdp::VectorEpisodeStats st;
            {
              py::gil_scoped_release release;
              st = mdp::run_vector_episode(*l.learner, *l.env->env, rng, max_steps);
            }
            l.env->running = false;
            ++l.episodes;
            l.steps += st.length;
            return py::make_tuple(st.total_reward, st.length, st.terminated, st.truncated);
          },
          py::arg("rng"), py::arg("max_steps") = 0)
      // The three reads of what the learner learned first bring a derived function up to date
      // (`prepare_evaluation`: a distilled network is refitted to its table when the table
      // changed), as the library's run harness does before every greedy evaluation; it does
      // not change what training does next.
      .def(
          "action_values",
          [](PyVectorLearner& l, const Obs& obs) {
            l.learner->prepare_evaluation();
            const std::vector<double> s = l.observation(obs, "action_values");
            std::vector<double> q(static_cast<std::size_t>(l.learner->num_actions()));
            l.learner->action_values(s, q);
            return owned_array(std::move(q));
          },
          py::arg("observation"))
      .def(
          "greedy_action",
          [](PyVectorLearner& l, const Obs& obs) {
            l.learner->prepare_evaluation();
            return l.learner->greedy_action(l.observation(obs, "greedy_action"));
          },
          py::arg("observation"))
      .def(
          "evaluate",
          [](PyVectorLearner& l, int episodes, mdp::Rng& rng) {
            if (episodes < 1) throw mdp::InvalidArgument("evaluate: episodes must be >= 1");
            l.learner->prepare_evaluation();
            std::unique_ptr<mdp::VectorEnvironment> env = l.env->env->clone();
            mdp::GreedyEvaluation g;
            {
              py::gil_scoped_release release;
              g = mdp::evaluate_greedy(*l.learner, *env, episodes, rng);
            }
            py::dict d;
            d["episodes"] = g.episodes;
            d["mean_return"] = g.mean_return;
            d["ci95"] = g.ci95;
            d["mean_length"] = g.mean_length;
            d["terminated_rate"] = g.terminated_rate;
            d["success_rate"] = g.success_rate;
            d["termination"] = mdp::to_string(env->termination_meaning());
            return d;
          },
          py::arg("episodes"), py::arg("rng"));
}

}  // namespace mdplab_py

#include "mdp/lab/tic_tac_toe_study.hpp"

#include <fmt/format.h>

#include "mdp/env/afterstate_environment.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/tic_tac_toe.hpp"
#include "mdp/solve/policy_evaluation.hpp"

namespace mdp::lab {

namespace {

// The action position of cell `cell` (0-8) in state `s` of a tic-tac-toe model.
int ttt_position(const Mdp& m, StateIndex s, int cell) {
  const auto a = m.find_action("c" + std::to_string(cell + 1));
  const auto k = a ? m.find_row(s, *a) : std::nullopt;
  if (!k)
    throw InvalidArgument("tic-tac-toe: cell " + std::to_string(cell + 1) + " is not free in " +
                          m.state_name(s));
  return static_cast<int>(*k - m.row_begin(s));
}

int ttt_cell(const Mdp& m, StateIndex s, int position) {
  return m.row_action_name(m.row_begin(s) + position)[1] - '1';
}

}  // namespace

Policy transfer_policy(const Mdp& trained, const std::vector<int>& greedy, const Mdp& target) {
  Policy pi(static_cast<std::size_t>(target.num_states()), kNoRow);
  for (StateIndex s = 0; s < target.num_states(); ++s) {
    if (target.is_terminal(s)) continue;
    const auto t = trained.find_state(target.state_name(s));
    if (!t)
      throw InvalidArgument("tic-tac-toe: position " + target.state_name(s) +
                            " was not a state of the game the policy was learned on");
    const int cell = ttt_cell(trained, *t, greedy[static_cast<std::size_t>(*t)]);
    pi[static_cast<std::size_t>(s)] = target.row_begin(s) + ttt_position(target, s, cell);
  }
  return pi;
}

double greedy_value_against(const Mdp& trained, const std::vector<int>& greedy, char player,
                            const std::string& opponent, double draw) {
  problems::TicTacToeOptions o;
  o.player = player;
  o.opponent = opponent;
  o.draw = draw;
  const problems::Problem p = problems::tic_tac_toe(o);
  const Evaluation e = evaluate_policy(p.mdp, transfer_policy(trained, greedy, p.mdp));
  double v = 0.0;
  for (StateIndex s = 0; s < p.mdp.num_states(); ++s)
    v += p.mdp.start_distribution()[static_cast<std::size_t>(s)] *
         e.value[static_cast<std::size_t>(s)];
  return v;
}

SelfPlay self_play(const LearnerConfig& config, std::int64_t games, std::uint64_t seed,
                   std::uint64_t stream, double draw) {
  problems::TicTacToeOptions ox{'x', "random", draw}, oo{'o', "random", draw};
  SelfPlay sp{problems::tic_tac_toe(ox), problems::tic_tac_toe(oo), nullptr, nullptr, {}};
  const Mdp& mx = sp.x_game.mdp;
  const Mdp& mo = sp.o_game.mdp;
  const MdpAfterstateEnvironment ex(std::make_shared<const MdpSampler>(mx), sp.x_game.afterstates);
  const MdpAfterstateEnvironment eo(std::make_shared<const MdpSampler>(mo), sp.o_game.afterstates);
  sp.x = make_learner(config, ex);
  sp.o = make_learner(config, eo);
  const StateIndex x_end[3] = {*mx.find_state("win"), *mx.find_state("loss"),
                               *mx.find_state("draw")};
  const StateIndex o_end[3] = {*mo.find_state("loss"), *mo.find_state("win"),
                               *mo.find_state("draw")};
  Rng rng(seed, stream);
  for (std::int64_t g = 0; g < games; ++g) {
    problems::TicTacToeBoard b = problems::tic_tac_toe_empty();
    StateIndex sx = *mx.find_state(problems::tic_tac_toe_name(b)), so = 0;
    int ax = 0, ao = 0;
    bool o_started = false;
    sp.x->start_episode(sx);
    // The game's end for both: `k` 0 X won, 1 O won, 2 draw.
    auto finish = [&](int k) {
      const double rx = k == 0 ? 1.0 : k == 2 ? draw : 0.0, ro = k == 1 ? 1.0 : k == 2 ? draw : 0.0;
      sp.x->observe({sx, ax, rx, x_end[k], true, false}, rng);
      sp.x->end_episode();
      if (o_started) {
        sp.o->observe({so, ao, ro, o_end[k], true, false}, rng);
        sp.o->end_episode();
      }
      ++sp.outcomes[static_cast<std::size_t>(k)];
    };
    while (true) {
      ax = sp.x->act(rng);
      b[static_cast<std::size_t>(ttt_cell(mx, sx, ax))] = 'x';
      if (problems::tic_tac_toe_winner(b)) {
        finish(0);
        break;
      }
      if (problems::tic_tac_toe_full(b)) {
        finish(2);
        break;
      }
      const StateIndex so_next = *mo.find_state(problems::tic_tac_toe_name(b));
      if (!o_started) {
        sp.o->start_episode(so_next);
        o_started = true;
      } else {
        sp.o->observe({so, ao, 0.0, so_next, false, false}, rng);
      }
      so = so_next;
      ao = sp.o->act(rng);
      b[static_cast<std::size_t>(ttt_cell(mo, so, ao))] = 'o';
      if (problems::tic_tac_toe_winner(b)) {
        finish(1);
        break;
      }
      if (problems::tic_tac_toe_full(b)) {
        finish(2);
        break;
      }
      const StateIndex sx_next = *mx.find_state(problems::tic_tac_toe_name(b));
      sp.x->observe({sx, ax, 0.0, sx_next, false, false}, rng);
      sx = sx_next;
    }
  }
  return sp;
}

}  // namespace mdp::lab

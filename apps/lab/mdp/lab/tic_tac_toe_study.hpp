#pragma once
/// @file
/// Tic-tac-toe studies beyond one fixed opponent: self-play of two td0-afterstate learners
/// (S&B §1.5's "playing against itself") and the exact value of a learned greedy policy against
/// any opponent.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mdp/learn/learner.hpp"
#include "mdp/model/policy.hpp"
#include "mdp/problems/registry.hpp"

namespace mdp::lab {

/// The deterministic policy on tic-tac-toe model `target` that plays, in each of its positions,
/// the move `greedy` (action positions of `trained`, a tic-tac-toe model of the same mark whose
/// states include every position of `target`) chooses there. Throws `InvalidArgument` when a
/// position of `target` is not a state of `trained`.
Policy transfer_policy(const Mdp& trained, const std::vector<int>& greedy, const Mdp& target);

/// The exact value at the start of the greedy policy `greedy` (learned on `trained`, playing
/// `player`) against `opponent` with draw reward `draw`: with draw 0 the probability of
/// winning; against minimax with draw 0.5, 0.5 exactly when it never loses.
double greedy_value_against(const Mdp& trained, const std::vector<int>& greedy, char player,
                            const std::string& opponent, double draw);

/// Two td0-afterstate learners trained by playing each other.
struct SelfPlay {
  problems::Problem x_game;                ///< X's positions (the game against random: all of them)
  problems::Problem o_game;                ///< O's positions
  std::unique_ptr<Learner> x;              ///< the learner playing X
  std::unique_ptr<Learner> o;              ///< the learner playing O
  std::array<std::int64_t, 3> outcomes{};  ///< games won by X, won by O, drawn
};

/// Trains X and O, each a td0-afterstate learner with `config` (its own step sizes and
/// exploration), against each other for `games` games, all draws from `Rng(seed, stream)`.
/// Each learner sees the other's reply as the environment's move: X's transition runs from the
/// position where it moved to the next position where it is to move, as in the fixed-opponent
/// MDP. `draw` is the reward of a draw for both.
SelfPlay self_play(const LearnerConfig& config, std::int64_t games, std::uint64_t seed,
                   std::uint64_t stream = 0, double draw = 0.5);

}  // namespace mdp::lab

// mdplab play tic-tac-toe: a game against the computer in the terminal. The game itself (the
// rules, the computer's moves, the text shown) is the lab's TicTacToeMatch; this file reads the
// lines typed and prints what the game answers.

#include <fmt/format.h>

#include <iostream>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "mdp/lab/tic_tac_toe_play.hpp"
#include "mdp/model/error.hpp"

namespace mdplab {

namespace {

struct PlayArgs {
  std::string game;
  std::string as = "x";
  std::string against = "optimal";
  std::uint64_t seed = 0;
  Format format = Format::text;
};

void run_play(const PlayArgs& a) {
  if (a.game != "tic-tac-toe")
    throw mdp::InvalidArgument("play: the only game is tic-tac-toe, got '" + a.game + "'");
  mdp::lab::PlayOptions o;
  o.human = a.as == "o" || a.as == "O" ? 'o' : 'x';
  if (a.as != "x" && a.as != "X" && o.human != 'o')
    throw mdp::InvalidArgument("play: --as is x or o, got '" + a.as + "'");
  o.against = a.against;
  o.seed = a.seed;
  mdp::lab::TicTacToeMatch match(o);
  const bool text = a.format == Format::text;
  nlohmann::json moves = nlohmann::json::array();
  int rejected = 0;
  const std::string intro = match.begin();
  if (text) std::cout << intro << std::flush;
  std::string line;
  bool quit = false;
  while (!match.over()) {
    if (text) std::cout << match.prompt() << std::flush;
    if (!std::getline(std::cin, line)) {  // Ctrl-D (end of input): leave the game
      quit = true;
      break;
    }
    const auto before = match.board();
    const std::string reply = match.input(line);
    if (match.board() == before)
      ++rejected;
    else
      moves.push_back(line);
    if (text) std::cout << reply << std::flush;
  }
  if (text) {
    if (quit) std::cout << "\nGame abandoned.\n";
    return;
  }
  const char r = match.result();
  std::cout << nlohmann::json{{"game", "tic-tac-toe"},
                              {"human", std::string(1, o.human)},
                              {"against", o.against},
                              {"moves", moves},
                              {"rejected_inputs", rejected},
                              {"board", mdp::problems::tic_tac_toe_text(match.board())},
                              {"result", quit           ? "abandoned"
                                         : r == 'd'     ? "draw"
                                         : r == o.human ? "human"
                                                        : "computer"}}
                   .dump(2)
            << '\n';
}

}  // namespace

void add_play_command(CLI::App& app) {
  auto args = std::make_shared<PlayArgs>();
  auto* cmd = app.add_subcommand(
      "play",
      "Play tic-tac-toe against the computer: perfect play, a random player, or values "
      "learned by td0-afterstate (mdplab learn --save)");
  cmd->add_option("game", args->game, "The game: tic-tac-toe")->required();
  cmd->add_option("--as", args->as, "Your mark: x (moves first) or o")->capture_default_str();
  cmd->add_option("--against", args->against,
                  "The computer: optimal (minimax, ties at random), random, or learned:FILE "
                  "(afterstate values saved by mdplab learn --algo td0-afterstate --save FILE)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the computer's random choices")
      ->capture_default_str();
  add_format_option(cmd, args->format);
  cmd->callback([args] { run_play(*args); });
}

}  // namespace mdplab

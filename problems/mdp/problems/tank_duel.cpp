#include "mdp/problems/tank_duel.hpp"

#include <array>
#include <cstdlib>
#include <map>
#include <unordered_map>

#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace mdp::problems {

namespace {

constexpr int kDuelDx[4] = {0, 1, 0, -1};  // N E S W
constexpr int kDuelDy[4] = {-1, 0, 1, 0};
constexpr char kDuelHeading[4] = {'N', 'E', 'S', 'W'};
enum DuelAction { advance = 0, turn = 1, fire = 2, chase = 3, evade = 4 };
constexpr const char* kDuelActionNames[5] = {"advance", "turn", "fire", "chase", "evade"};

struct DuelTank {
  int x, y, h;
};

std::string duel_name(const DuelTank& a, const DuelTank& o, int ahp, int ohp) {
  std::string s = "a";
  s += static_cast<char>('0' + a.x);
  s += static_cast<char>('0' + a.y);
  s += kDuelHeading[a.h];
  s += "-o";
  s += static_cast<char>('0' + o.x);
  s += static_cast<char>('0' + o.y);
  s += kDuelHeading[o.h];
  s += '-';
  s += static_cast<char>('0' + ahp);
  s += static_cast<char>('0' + ohp);
  return s;
}

// Whether `target` lies in the line of fire of `shooter` (any distance along its heading).
bool duel_in_line(const DuelTank& shooter, const DuelTank& target) {
  switch (shooter.h) {
    case 0:
      return target.x == shooter.x && target.y < shooter.y;
    case 1:
      return target.y == shooter.y && target.x > shooter.x;
    case 2:
      return target.x == shooter.x && target.y > shooter.y;
    default:
      return target.y == shooter.y && target.x < shooter.x;
  }
}

// The tank after its own action, ignoring the other tank's move (collisions come later).
DuelTank duel_move(const DuelTank& me, const DuelTank& other, int action, int n) {
  DuelTank r = me;
  auto inside = [n](int x, int y) { return x >= 0 && y >= 0 && x < n && y < n; };
  auto step = [&](int h) {
    const int x = me.x + kDuelDx[h], y = me.y + kDuelDy[h];
    if (!inside(x, y)) return false;
    r.x = x;
    r.y = y;
    return true;
  };
  const int dx = other.x - me.x, dy = other.y - me.y;
  switch (action) {
    case advance:
      step(me.h);
      break;
    case turn:
      r.h = (me.h + 1) % 4;
      break;
    case fire:
      break;
    case chase: {
      const int h = std::abs(dx) >= std::abs(dy) ? (dx > 0 ? 1 : 3) : (dy > 0 ? 2 : 0);
      r.h = h;
      step(h);
      break;
    }
    case evade: {
      if (dy == 0) {
        if (!step(2)) step(0);
      } else if (dx == 0) {
        if (!step(1)) step(3);
      } else if (std::abs(dx) <= std::abs(dy)) {
        if (!step(dx > 0 ? 3 : 1)) step(dy > 0 ? 0 : 2);
      } else {
        if (!step(dy > 0 ? 0 : 2)) step(dx > 0 ? 3 : 1);
      }
      break;
    }
    default:
      break;
  }
  return r;
}

// The opponent's action distribution in a position (script mixed with uniform noise).
std::array<double, 5> duel_opponent(const DuelTank& a, const DuelTank& o, const std::string& script,
                                    double randomness) {
  int chosen = chase;
  if (script == "hunter")
    chosen = duel_in_line(o, a) ? fire : chase;
  else if (script == "turret")
    chosen = duel_in_line(o, a) ? fire : turn;
  else  // dodger
    chosen = duel_in_line(a, o) ? evade : duel_in_line(o, a) ? fire : chase;
  std::array<double, 5> p{};
  for (double& x : p) x = randomness / 5.0;
  p[static_cast<std::size_t>(chosen)] += 1.0 - randomness;
  return p;
}

}  // namespace

std::optional<TankDuelState> tank_duel_parse(const std::string& full) {
  const std::string name = full.rfind("after:", 0) == 0 ? full.substr(6) : full;
  if (name.size() != 12 || name[0] != 'a' || name[4] != '-' || name[5] != 'o' || name[9] != '-')
    return std::nullopt;
  auto heading = [](char c) {
    for (int h = 0; h < 4; ++h)
      if (kDuelHeading[h] == c) return h;
    return -1;
  };
  TankDuelState s;
  s.ax = name[1] - '0';
  s.ay = name[2] - '0';
  s.ah = heading(name[3]);
  s.ox = name[6] - '0';
  s.oy = name[7] - '0';
  s.oh = heading(name[8]);
  s.ahp = name[10] - '0';
  s.ohp = name[11] - '0';
  if (s.ah < 0 || s.oh < 0) return std::nullopt;
  return s;
}

Problem tank_duel(const TankDuelOptions& o) {
  if (o.size < 3 || o.size > 8) throw InvalidArgument("tank-duel: size must be 3 .. 8");
  if (o.hp < 1 || o.hp > 5) throw InvalidArgument("tank-duel: hp must be 1 .. 5");
  if (o.script != "hunter" && o.script != "turret" && o.script != "dodger")
    throw InvalidArgument("tank-duel: script must be hunter, turret or dodger, got '" + o.script +
                          "'");
  if (!(o.randomness >= 0.0 && o.randomness <= 1.0))
    throw InvalidArgument("tank-duel: randomness must be in [0, 1]");
  if (!(o.gamma > 0.0 && o.gamma < 1.0))
    throw InvalidArgument("tank-duel: gamma must be in (0, 1)");
  const int n = o.size;
  MdpBuilder b;
  const StateIndex win = b.add_state("win"), loss = b.add_state("loss"), draw = b.add_state("draw");
  b.set_terminal(win);
  b.set_terminal(loss);
  b.set_terminal(draw);
  for (const char* a : kDuelActionNames) b.add_action(a);
  // Every configuration is a state: both tanks on distinct cells, any headings and hit points.
  std::unordered_map<std::string, StateIndex> index;
  struct Config {
    DuelTank a, o;
    int ahp, ohp;
  };
  std::vector<Config> configs;
  for (int ahp = o.hp; ahp >= 1; --ahp)
    for (int ohp = o.hp; ohp >= 1; --ohp)
      for (int ay = 0; ay < n; ++ay)
        for (int ax = 0; ax < n; ++ax)
          for (int ah = 0; ah < 4; ++ah)
            for (int oy = 0; oy < n; ++oy)
              for (int ox = 0; ox < n; ++ox)
                for (int oh = 0; oh < 4; ++oh) {
                  if (ax == ox && ay == oy) continue;
                  const Config c{{ax, ay, ah}, {ox, oy, oh}, ahp, ohp};
                  const std::string name = duel_name(c.a, c.o, ahp, ohp);
                  index.emplace(name, b.add_state(name));
                  configs.push_back(c);
                }
  auto map = std::make_shared<AfterstateMap>();
  std::unordered_map<std::string, std::int64_t> after_index;
  for (const Config& c : configs) {
    const StateIndex s = index.at(duel_name(c.a, c.o, c.ahp, c.ohp));
    const auto opp = duel_opponent(c.a, c.o, o.script, o.randomness);
    for (int act = 0; act < 5; ++act) {
      // The afterstate: the agent's move as if the opponent stood still.
      DuelTank pa = duel_move(c.a, c.o, act, n);
      if (pa.x == c.o.x && pa.y == c.o.y) pa = DuelTank{c.a.x, c.a.y, pa.h};
      const std::string after = "after:" + duel_name(pa, c.o, c.ahp, c.ohp);
      const auto [it, fresh] =
          after_index.emplace(after, static_cast<std::int64_t>(map->names.size()));
      if (fresh) map->names.push_back(after);
      map->row_afterstate.push_back(it->second);
      for (int oa = 0; oa < 5; ++oa) {
        const double p = opp[static_cast<std::size_t>(oa)];
        if (p <= 0.0) continue;
        DuelTank na = duel_move(c.a, c.o, act, n), no = duel_move(c.o, c.a, oa, n);
        const bool same = na.x == no.x && na.y == no.y;
        const bool swap = na.x == c.o.x && na.y == c.o.y && no.x == c.a.x && no.y == c.a.y;
        if (same || swap) {
          na.x = c.a.x, na.y = c.a.y;
          no.x = c.o.x, no.y = c.o.y;
        }
        const bool agent_hits = act == fire && duel_in_line(na, no);
        const bool agent_hit = oa == fire && duel_in_line(no, na);
        const int ahp = c.ahp - (agent_hit ? 1 : 0), ohp = c.ohp - (agent_hits ? 1 : 0);
        double r = o.hit * ((agent_hits ? 1 : 0) - (agent_hit ? 1 : 0));
        StateIndex next;
        if (ahp == 0 && ohp == 0)
          next = draw;
        else if (ohp == 0)
          next = win, r += o.win;
        else if (ahp == 0)
          next = loss, r -= o.win;
        else
          next = index.at(duel_name(na, no, ahp, ohp));
        b.add_transition(s, static_cast<ActionIndex>(act), next, p, r);
      }
    }
  }
  b.set_start_state(index.at(duel_name({0, n - 1, 0}, {n - 1, 0, 2}, o.hp, o.hp)));
  b.set_discount(o.gamma);
  b.set_name("tank-duel (" + std::to_string(n) + "x" + std::to_string(n) + ", hp " +
             std::to_string(o.hp) + ", " + o.script + " opponent)");
  Mdp m = b.build();
  // States were added, and their rows built, in index order (the three terminals first, with
  // no rows), and the five actions of each in order: the map's rows are the model's.
  if (map->row_afterstate.size() != static_cast<std::size_t>(m.num_rows()))
    throw ModelError("tank-duel: the afterstate map and the model disagree on the rows");
  Problem p{std::move(m), std::nullopt};
  p.afterstates = std::move(map);
  return p;
}

void register_tank_duel() {
  register_problem(
      {"tank-duel",
       "A Robocode-style duel on a grid against a scripted stochastic tank (simultaneous moves; "
       "the lecture notes' case for Q over state-action pairs)",
       {integer_parameter("size", "3", "the arena is size x size cells (3-8)", 3),
        integer_parameter("hp", "2", "hit points of each tank (1-5)", 1),
        choice_parameter("script", "hunter", "the opponent: hunter, turret or dodger",
                         {"hunter", "turret", "dodger"}),
        real_parameter("randomness", "0.3", "probability of a random opponent action", 0.0, 1.0),
        {"hit", "1", "reward per hit scored (minus it per hit taken)", ParameterType::real},
        {"win", "2", "bonus for destroying the opponent (minus it for being destroyed)",
         ParameterType::real},
        real_parameter("gamma", "0.95", "discount", 0.0, 1.0)}},
      [](const Parameters& q) {
        TankDuelOptions o;
        o.size = static_cast<int>(q.integer("size"));
        o.hp = static_cast<int>(q.integer("hp"));
        o.script = q.text("script");
        o.randomness = q.real("randomness");
        o.hit = q.real("hit");
        o.win = q.real("win");
        o.gamma = q.real("gamma");
        return tank_duel(o);
      });
}

}  // namespace mdp::problems

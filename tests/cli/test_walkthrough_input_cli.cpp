// mdplab walkthrough: malformed episodes and transitions (one line `mdplab: error: FILE:LINE:`,
// exit 2), --help documenting the formats, --steps, and paging — never waiting when piped, and
// paging through $PAGER or the built-in pause on a terminal (a pseudo-terminal here).

#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>

#include "support/run.hpp"

namespace {

std::string temp_file(const std::string& name, const std::string& content) {
  const std::string path = "/tmp/mdplab-wt-" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << content;
  return path;
}

// One line on stderr, starting `mdplab: error: `, exit code 2.
void check_one_line_error(const mdptest::RunResult& r, const std::string& expected) {
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("mdplab: error: " + expected, 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

struct PtyResult {
  int exit_code = -1;
  std::string out;
  bool timed_out = false;
};

// Runs mdplab on a pseudo-terminal (stdin and stdout both terminals), typing `input`, with
// PAGER set to `pager` (unset when nullopt). Gives up after 20 s.
PtyResult run_on_pty(const std::vector<std::string>& args, const std::string& input,
                     const std::optional<std::string>& pager) {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    if (pager)
      setenv("PAGER", pager->c_str(), 1);
    else
      unsetenv("PAGER");
    setenv("LANG", "C.UTF-8", 1);
    std::vector<std::string> argv_s{MDPLAB_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  PtyResult r;
  if (pid < 0) return r;
  // Type the input slowly enough that each line is read after its prompt.
  std::size_t typed = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  char buf[4096];
  for (;;) {
    pollfd p{master, POLLIN, 0};
    const int ready = poll(&p, 1, 50);
    if (ready > 0) {
      const ssize_t n = read(master, buf, sizeof buf);
      if (n <= 0) break;  // EIO: the child closed the terminal
      r.out.append(buf, static_cast<std::size_t>(n));
    } else if (typed < input.size()) {
      const std::size_t nl = input.find('\n', typed);
      const std::size_t end = nl == std::string::npos ? input.size() : nl + 1;
      if (write(master, input.data() + typed, end - typed) < 0) break;
      typed = end;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  close(master);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace

TEST_CASE("walkthrough rejects malformed episodes with the file and line", "[cli][walkthrough]") {
  const std::string good = "A,-2,B,+3,A,-2";
  struct Case {
    std::string line, message;
  };
  const std::vector<Case> cases{
      {"A,-2,B", "an episode is state,reward"},  // odd: ends with a state
      {"A,-2,-2,+3", "field 3 is '-2', a number where a state name was expected"},
      {"A,x,B,+1", "field 2 is 'x', not a number"},  // reward is not a number
      {"A,-2,terminal,+1", "field 3: 'terminal' is reserved"},
      {"A,-2,,+1", "field 3 is empty"},
      {"A", "an episode is state,reward"},
      {"A,inf", "field 2 is 'inf', not a number"},
  };
  for (const Case& c : cases) {
    const std::string path = temp_file("bad.txt", "# episodes\n" + good + "\n\n" + c.line + "\n");
    const auto r = mdptest::run_mdplab({"walkthrough", "monte-carlo", "--file", path});
    check_one_line_error(r, path + ":4: " + c.message);
    // The same line on the command line is named by its position.
    const auto a = mdptest::run_mdplab({"walkthrough", "monte-carlo", good, c.line});
    check_one_line_error(a, "argument 2 '" + c.line + "': " + c.message);
    std::remove(path.c_str());
  }
  const std::string empty = temp_file("empty.txt", "# nothing\n\n");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "monte-carlo", "--file", empty}),
                       empty + ": no episodes in the file");
  std::remove(empty.c_str());
  check_one_line_error(
      mdptest::run_mdplab({"walkthrough", "monte-carlo", "--file", "/nonexistent/episodes"}),
      "/nonexistent/episodes: cannot open the file");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "monte-carlo", good, "--file", "x"}),
                       "give the episodes on the command line or with --file, not both");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "monte-carlo", good, "--gamma", "0"}),
                       "--gamma must be in (0, 1]");
  // A Unicode minus, as the book prints it, is a minus.
  const auto u = mdptest::run_mdplab({"walkthrough", "monte-carlo",
                                      "A,\xE2\x88\x92"
                                      "2,B,+3",
                                      "--format", "json"});
  CHECK(u.exit_code == 0);
  CHECK(u.out.find("\"G\": 1.0") != std::string::npos);
}

TEST_CASE("walkthrough td0 rejects malformed transitions with the file and line",
          "[cli][walkthrough]") {
  const std::string path = temp_file("td.txt", "A,+3,A\nA,-2,B,+1,C\n");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "td0", "--file", path}),
                       path + ":2: a line is a transition state,reward,next-state (3 fields)");
  std::remove(path.c_str());
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "td0", "A,+3,A", "A,x,B"}),
                       "argument 2 'A,x,B': field 2 is 'x', not a number");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "td0", "terminal,+3,A"}),
                       "argument 1 'terminal,+3,A': field 1: 'terminal' is reserved");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "td0", "A,1,B", "--alpha", "1.5"}),
                       "--alpha must be in (0, 1]");
  check_one_line_error(
      mdptest::run_mdplab({"walkthrough", "value-iteration", "--problem", "cliff-walk"}),
      "the walkthroughs of value and policy iteration use discounted models");
  check_one_line_error(
      mdptest::run_mdplab({"walkthrough", "value-iteration", "--problem", "random:states=80"}),
      "a walkthrough writes out every backup");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "sarsa-vs-q", "--narrate", "x"}),
                       "--narrate: expected auto or an episode number");
}

TEST_CASE("walkthrough help documents the input formats", "[cli][walkthrough]") {
  const auto mc = mdptest::run_mdplab({"walkthrough", "monte-carlo", "--help"});
  CHECK(mc.exit_code == 0);
  CHECK(mc.out.find("S0,R1,S1,R2,...,S(T-1),RT") != std::string::npos);
  CHECK(mc.out.find("FILE:LINE") != std::string::npos);
  CHECK(mc.out.find("--steps") != std::string::npos);
  const auto td = mdptest::run_mdplab({"walkthrough", "td0", "--help"});
  CHECK(td.out.find("S,R,S'") != std::string::npos);
  CHECK(td.out.find("terminal") != std::string::npos);
  const auto all = mdptest::run_mdplab({"walkthrough", "--help"});
  for (const char* name :
       {"value-iteration", "policy-iteration", "monte-carlo", "td0", "sarsa-vs-q"})
    CHECK(all.out.find(name) != std::string::npos);
}

TEST_CASE("walkthrough --steps limits the text and the JSON alike", "[cli][walkthrough]") {
  const auto all = mdptest::run_mdplab({"walkthrough", "value-iteration"});
  const auto two = mdptest::run_mdplab({"walkthrough", "value-iteration", "--steps", "2"});
  REQUIRE(all.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  CHECK(two.out.find("Sweep 2:") != std::string::npos);
  CHECK(two.out.find("Sweep 3:") == std::string::npos);
  CHECK(all.out.find("Sweep 3:") != std::string::npos);
  CHECK(two.out.find("more sweeps not shown (--steps 0 shows all)") != std::string::npos);
  // The conclusion is always there, identical.
  const auto tail = [](const std::string& s) { return s.substr(s.find("Stopped after sweep")); };
  CHECK(tail(two.out) == tail(all.out));
}

TEST_CASE("walkthrough paging never waits when piped", "[cli][walkthrough]") {
  // stdout is a file and stdin /dev/null: a pager that would never return must not be run.
  setenv("PAGER", "sleep 1000", 1);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = mdptest::run_mdplab({"walkthrough", "policy-iteration"});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  unsetenv("PAGER");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("Policy iteration ends after 2 iterations") != std::string::npos);
  CHECK(s < 10.0);
}

TEST_CASE("walkthrough pages through PAGER or pauses on a terminal", "[cli][walkthrough]") {
  // $PAGER receives the whole text (here it writes it to a file); nothing is typed.
  const std::string paged = "/tmp/mdplab-wt-" + std::to_string(getpid()) + "-paged.txt";
  const auto p = run_on_pty({"walkthrough", "td0"}, "", "cat > " + paged);
  CHECK_FALSE(p.timed_out);
  CHECK(p.exit_code == 0);
  std::ifstream in(paged);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(paged.c_str());
  CHECK(text.find("Transition 3") != std::string::npos);
  CHECK(text.find("After 3 updates") != std::string::npos);

  // Without $PAGER: a pause after each step; Enter goes on, q stops.
  const auto all = run_on_pty({"walkthrough", "td0"}, "\n\n\n", std::nullopt);
  CHECK_FALSE(all.timed_out);
  CHECK(all.exit_code == 0);
  CHECK(all.out.find("-- Enter: next") != std::string::npos);
  CHECK(all.out.find("After 3 updates") != std::string::npos);
  const auto quit = run_on_pty({"walkthrough", "td0"}, "q\n", std::nullopt);
  CHECK_FALSE(quit.timed_out);
  CHECK(quit.exit_code == 0);
  CHECK(quit.out.find("Transition 1") != std::string::npos);
  CHECK(quit.out.find("Transition 2") == std::string::npos);
  // --no-pager prints everything at once on a terminal too.
  const auto np = run_on_pty({"walkthrough", "td0", "--no-pager"}, "", std::nullopt);
  CHECK(np.out.find("After 3 updates") != std::string::npos);
  CHECK(np.out.find("-- Enter: next") == std::string::npos);
}

TEST_CASE("walkthrough learned-model refuses a bad grid or cell", "[cli][walkthrough]") {
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "learned-model", "--cell", "th9_w0"}),
                       "--cell: 'th9_w0' is not a cell of this grid");
  check_one_line_error(mdptest::run_mdplab({"walkthrough", "learned-model", "--angle-cells", "63",
                                            "--velocity-cells", "21"}),
                       "a walkthrough writes out every (cell, force)");
}

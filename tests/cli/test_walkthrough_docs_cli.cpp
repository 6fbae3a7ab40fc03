// docs/walkthroughs/*.md: every marked output section is the real binary's output, byte for
// byte, so the pages cannot drift from the program. The sections are written by
// scripts/gen-walkthrough-docs.sh; this test reruns each command as the script does (words
// split on spaces, `--no-pager` appended, a UTF-8 locale, NO_COLOR, stdin from /dev/null).

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kPages = fs::path(MDPLAB_SOURCE_DIR) / "docs" / "walkthroughs";

struct Section {
  std::size_t line = 0;            // 1-based line of the `<!-- output: ... -->` marker
  std::vector<std::string> words;  // the words after `mdplab`
  std::string committed;           // the text between the fences, each line with its newline
};

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; std::getline(in, w, ' ');)
    if (!w.empty()) out.push_back(w);
  return out;
}

// The sections of a page; a malformed one (no opening fence, no end marker) fails the test.
std::vector<Section> sections_of(const fs::path& page) {
  static const std::regex begin("^<!-- output: mdplab (.*) -->$");
  const auto lines = lines_of(page);
  std::vector<Section> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (!std::regex_match(lines[i], m, begin)) continue;
    Section s;
    s.line = i + 1;
    s.words = split_words(m[1].str());
    const std::string where = page.filename().string() + ":" + std::to_string(s.line);
    INFO(where << ": run scripts/gen-walkthrough-docs.sh to rewrite the section");
    REQUIRE(i + 1 < lines.size());
    REQUIRE(lines[i + 1] == "```text");
    std::size_t end = i + 2;
    while (end < lines.size() && lines[end] != "<!-- end output -->" &&
           !std::regex_match(lines[end], begin))
      ++end;
    INFO("the section has no <!-- end output --> line before the next section or the end");
    REQUIRE(end < lines.size());
    REQUIRE(lines[end] == "<!-- end output -->");
    REQUIRE(lines[end - 1] == "```");
    REQUIRE(end - 1 >= i + 2);
    for (std::size_t k = i + 2; k + 1 < end; ++k) s.committed += lines[k] + "\n";
    out.push_back(std::move(s));
    i = end;
  }
  return out;
}

// "line N: committed «…» / now «…»" for the first line that differs.
std::string first_difference(const std::string& committed, const std::string& now) {
  std::istringstream a(committed), b(now);
  std::string la, lb;
  for (int n = 1;; ++n) {
    const bool ha = static_cast<bool>(std::getline(a, la));
    const bool hb = static_cast<bool>(std::getline(b, lb));
    if (!ha && !hb) return "the texts differ only in their final newline";
    if (ha != hb || la != lb)
      return "first difference at output line " + std::to_string(n) +
             ":\n  committed: " + (ha ? la : "(end of the block)") +
             "\n  binary:    " + (hb ? lb : "(end of output)");
  }
}

}  // namespace

TEST_CASE("walkthrough docs pages equal the binary's output byte for byte",
          "[cli][walkthrough][docs]") {
  REQUIRE(fs::is_directory(kPages));
  // Every walkthrough has its page, and each page shows at least one real output.
  for (const char* name : {"value-iteration", "policy-iteration", "monte-carlo", "td0",
                           "sarsa-vs-q", "learned-model"}) {
    const fs::path page = kPages / (std::string(name) + ".md");
    INFO("docs/walkthroughs/" << name << ".md");
    REQUIRE(fs::exists(page));
    const auto sections = sections_of(page);
    CHECK(!sections.empty());
    bool runs_its_walkthrough = false;
    for (const Section& s : sections)
      runs_its_walkthrough |=
          s.words.size() >= 2 && s.words[0] == "walkthrough" && s.words[1] == name;
    CHECK(runs_its_walkthrough);
  }

  std::vector<fs::path> pages;
  for (const auto& e : fs::directory_iterator(kPages))
    if (e.path().extension() == ".md") pages.push_back(e.path());
  std::sort(pages.begin(), pages.end());
  mdptest::RunOptions env;
  env.env = {"LC_ALL=C.UTF-8", "LANG=C.UTF-8", "LC_CTYPE=C.UTF-8", "NO_COLOR=1", "PAGER="};
  int checked = 0;
  for (const fs::path& page : pages) {
    for (const Section& s : sections_of(page)) {
      std::vector<std::string> args = s.words;
      args.push_back("--no-pager");
      std::string cmd = "mdplab";
      for (const auto& w : s.words) cmd += " " + w;
      const auto r = mdptest::run_mdplab(args, env);
      const std::string where = "docs/walkthroughs/" + page.filename().string() + ":" +
                                std::to_string(s.line) + ": `" + cmd + "`";
      INFO(where);
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      if (r.out != s.committed)
        FAIL_CHECK(where << " drifted from the binary's output; run "
                            "scripts/gen-walkthrough-docs.sh to regenerate the page\n"
                         << first_difference(s.committed, r.out));
      ++checked;
    }
  }
  CHECK(checked >= 6);
}

TEST_CASE("walkthrough docs link step-through pages equal to the binary's --format html",
          "[cli][walkthrough][docs][html]") {
  static const std::regex marker("^<!-- page: ([a-z0-9-]+[.]html) = mdplab (.*) -->$");
  mdptest::RunOptions env;
  env.env = {"LC_ALL=C.UTF-8", "LANG=C.UTF-8", "LC_CTYPE=C.UTF-8", "NO_COLOR=1", "PAGER="};
  std::vector<std::string> walkthroughs_linked;
  for (const auto& e : fs::directory_iterator(kPages)) {
    if (e.path().extension() != ".md") continue;
    const auto lines = lines_of(e.path());
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::smatch m;
      if (!std::regex_match(lines[i], m, marker)) continue;
      const std::string where =
          "docs/walkthroughs/" + e.path().filename().string() + ":" + std::to_string(i + 1);
      INFO(where << ": run scripts/gen-walkthrough-docs.sh to regenerate the page and its link");
      // The link the script writes, then the end marker.
      REQUIRE(i + 2 < lines.size());
      CHECK(lines[i + 1].find("(pages/" + m[1].str() + ")") != std::string::npos);
      CHECK(lines[i + 2] == "<!-- end page -->");
      std::vector<std::string> args = split_words(m[2].str());
      if (args.size() >= 2) walkthroughs_linked.push_back(args[1]);
      args.insert(args.end(), {"--no-pager", "--format", "html"});
      const auto r = mdptest::run_mdplab(args, env);
      REQUIRE(r.exit_code == 0);
      std::ifstream in(kPages / "pages" / m[1].str(), std::ios::binary);
      REQUIRE(in);
      const std::string committed((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
      CHECK(committed == r.out);
    }
  }
  // Every walkthrough's page links at least one step-through page.
  for (const char* name : {"value-iteration", "policy-iteration", "monte-carlo", "td0",
                           "sarsa-vs-q", "learned-model"}) {
    INFO(name);
    CHECK(std::find(walkthroughs_linked.begin(), walkthroughs_linked.end(), name) !=
          walkthroughs_linked.end());
  }
}

// Holds every #include of the layers (lib/, problems/, apps/) to the allowed edges of one table
// (allowed_edges.txt): a file may include its own layer and the layers listed for it, a
// third-party header listed as external only from the layers named for it, and a token listed
// as forbidden (std::cout, std::exit, ...) appears in no code line of the layers named for it. Any
// other edge is reported as `path:line: LAYER may not include TARGET (<include>)`, and the exit
// status is 1.
//
//   check_layers SOURCE_DIR TABLE
//
// Exit status: 0 all edges allowed, 1 a forbidden or unresolvable include, 2 bad usage or table.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Layer {
  std::string name;
  std::string folder;  // relative to the source dir, no trailing slash
  std::set<std::string> uses;
};

struct External {
  std::string prefix;
  std::set<std::string> layers;
};

struct Forbidden {
  std::string token;
  std::set<std::string> layers;
};

struct Table {
  std::vector<Layer> layers;
  std::vector<External> externals;
  std::vector<Forbidden> forbidden;
  std::vector<std::string> roots;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "check_layers: " << what << '\n';
  std::exit(2);
}

Table read_table(const fs::path& path) {
  std::ifstream in(path);
  if (!in) usage_error("cannot read the table " + path.string());
  Table t;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(lineno) + ": ";
    if (w[0] == "root") {
      if (w.size() != 2) usage_error(where + "expected `root FOLDER`");
      t.roots.push_back(w[1]);
    } else if (w[0] == "forbid") {
      if (w.size() < 3) usage_error(where + "expected `forbid TOKEN LAYER...`");
      t.forbidden.push_back({w[1], std::set<std::string>(w.begin() + 2, w.end())});
    } else if (w[0] == "external") {
      if (w.size() < 3) usage_error(where + "expected `external PREFIX LAYER...`");
      t.externals.push_back({w[1], std::set<std::string>(w.begin() + 2, w.end())});
    } else {
      if (w.size() < 3) usage_error(where + "expected `LAYER FOLDER USES...` (`-` for none)");
      Layer l{w[0], w[1], {}};
      for (std::size_t i = 2; i < w.size(); ++i)
        if (w[i] != "-") l.uses.insert(w[i]);
      t.layers.push_back(std::move(l));
    }
  }
  std::set<std::string> names;
  for (const auto& l : t.layers) names.insert(l.name);
  for (const auto& l : t.layers)
    for (const auto& u : l.uses)
      if (!names.count(u)) usage_error(path.string() + ": layer " + l.name + " uses unknown " + u);
  for (const auto& e : t.externals)
    for (const auto& u : e.layers)
      if (!names.count(u)) usage_error(path.string() + ": external " + e.prefix + ": unknown " + u);
  for (const auto& f : t.forbidden)
    for (const auto& u : f.layers)
      if (!names.count(u)) usage_error(path.string() + ": forbid " + f.token + ": unknown " + u);
  return t;
}

// The layer whose folder holds `rel` (the longest matching folder), if any.
const Layer* layer_of(const Table& t, const std::string& rel) {
  const Layer* best = nullptr;
  for (const auto& l : t.layers)
    if (rel.compare(0, l.folder.size() + 1, l.folder + "/") == 0 &&
        (!best || l.folder.size() > best->folder.size()))
      best = &l;
  return best;
}

// Whether `token` occurs in `line` as a whole word at its start (so `printf(` is not found in
// `snprintf(`).
bool uses_token(const std::string& line, const std::string& token) {
  for (auto at = line.find(token); at != std::string::npos; at = line.find(token, at + 1)) {
    const bool word_before =
        at > 0 && (std::isalnum(static_cast<unsigned char>(line[at - 1])) || line[at - 1] == '_');
    if (!word_before) return true;
  }
  return false;
}

std::string project_path(const fs::path& p, const fs::path& root) {
  return fs::relative(fs::weakly_canonical(p), root).generic_string();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) usage_error("usage: check_layers SOURCE_DIR TABLE");
  const fs::path root = fs::weakly_canonical(argv[1]);
  const Table table = read_table(argv[2]);
  if (table.layers.empty()) usage_error("the table lists no layer");

  const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  int violations = 0, files = 0, edges = 0;
  std::vector<fs::path> sources;
  for (const auto& top : {"lib", "problems", "apps"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / top))
      if (e.is_regular_file() && (e.path().extension() == ".hpp" || e.path().extension() == ".cpp"))
        sources.push_back(e.path());
  }
  std::sort(sources.begin(), sources.end());
  for (const auto& file : sources) {
    const std::string rel = project_path(file, root);
    const Layer* from = layer_of(table, rel);
    if (!from) {
      std::cout << rel << ":1: the file is in no layer of the table\n";
      ++violations;
      continue;
    }
    ++files;
    std::ifstream in(file);
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const auto code_start = line.find_first_not_of(" \t");
      const bool comment =
          code_start != std::string::npos && line.compare(code_start, 2, "//") == 0;
      for (const auto& f : table.forbidden)
        if (!comment && f.layers.count(from->name) && uses_token(line, f.token)) {
          std::cout << rel << ":" << lineno << ": " << from->name << " may not use " << f.token
                    << " (only the front ends print, exit or look at the terminal)\n";
          ++violations;
        }
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const bool quoted = m[1] == "\"";
      const std::string inc = m[2];
      const std::string where = rel + ":" + std::to_string(lineno) + ": ";
      // Resolve within the project: the including file's folder (quoted only), then the roots.
      std::optional<fs::path> target;
      if (quoted && fs::exists(file.parent_path() / inc)) target = file.parent_path() / inc;
      for (const auto& r : table.roots)
        if (!target && fs::exists(root / r / inc)) target = root / r / inc;
      if (target) {
        ++edges;
        const Layer* to = layer_of(table, project_path(*target, root));
        if (!to) {
          std::cout << where << "includes " << inc << ", which is in no layer\n";
          ++violations;
        } else if (to != from && !from->uses.count(to->name)) {
          std::cout << where << from->name << " may not include " << to->name << " (" << inc
                    << ")\n";
          ++violations;
        }
        continue;
      }
      if (quoted) {
        std::cout << where << "\"" << inc << "\" is not a file of the project (use <...> for "
                  << "third-party headers)\n";
        ++violations;
        continue;
      }
      for (const auto& e : table.externals)
        if (inc.compare(0, e.prefix.size(), e.prefix) == 0 && !e.layers.count(from->name)) {
          std::cout << where << from->name << " may not include the third-party header <" << inc
                    << ">\n";
          ++violations;
        }
    }
  }
  std::cout << (violations ? "FAILED: " : "ok: ") << violations << " violations; " << edges
            << " project includes in " << files << " files checked against " << table.layers.size()
            << " layers\n";
  return violations ? 1 : 0;
}

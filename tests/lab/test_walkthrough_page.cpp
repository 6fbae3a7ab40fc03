// The step-through page builder through the lab API: a hand-made narration (so the expected
// content is known without running an algorithm), the escaping of its embedded data, the
// static first and last steps, and the fallback for steps without a view.

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "mdp/lab/walkthrough.hpp"
#include "mdp/lab/walkthrough_page.hpp"

using namespace mdp::lab;

namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

Narration two_state_narration() {
  Narration n;
  n.name = "hand-made";
  n.intro = "A <tiny> & hand-made run\n";
  n.conclusion = "done\n";
  n.page = {{"a<b", "c&d"}, {"V"}, std::nullopt};
  NarrationSection s;
  s.key = "steps";
  s.pseudocode = {"line zero", "V(S) <- V(S) + alpha"};
  for (int k = 1; k <= 3; ++k) {
    StepView v;
    v.title = "step " + std::to_string(k);
    v.values = {{0.25 * k, k == 1 ? std::nan("") : -1.5 * k}};
    v.highlight = {k % 2};
    v.computation = {"computation of step " + std::to_string(k)};
    v.line = 1;
    s.steps.push_back({"text " + std::to_string(k) + "\n", {{"k", k}}, v});
  }
  n.sections.push_back(s);
  return n;
}

}  // namespace

TEST_CASE("walkthrough page: static first and last steps, escaped data",
          "[lab][walkthrough][html]") {
  const std::string page = walkthrough_page(two_state_narration());
  // The embedded data can hold no markup: '<' and '&' of the names are \u escapes there.
  const auto open = page.find("<script type=\"application/json\" id=\"wt-data\">");
  REQUIRE(open != std::string::npos);
  const auto begin = page.find('>', open) + 1, end = page.find("</script>", begin);
  const std::string data = page.substr(begin, end - begin);
  CHECK(data.find('<') == std::string::npos);
  CHECK(data.find('&') == std::string::npos);
  CHECK(data.find("a\\u003cb") != std::string::npos);
  // Names in the markup are escaped; the static steps are the first and the last.
  CHECK(page.find("<th scope=\"row\">a&lt;b</th>") != std::string::npos);
  CHECK(page.find("id=\"wt-static-first\" data-step=\"1\"") != std::string::npos);
  CHECK(page.find("id=\"wt-static-last\" data-step=\"3\"") != std::string::npos);
  CHECK(page.find("First step (1 of 3): step 1") != std::string::npos);
  CHECK(page.find("Last step (3 of 3): step 3") != std::string::npos);
  // Step 1's values: 0.25 and no value yet; step 3's: 0.75 and −4.5 (exact in data-v).
  CHECK(page.find("data-v=\"0.25\">0.25</td>") != std::string::npos);
  CHECK(page.find("data-state=\"1\" data-col=\"0\" data-v=\"\">—</td>") != std::string::npos);
  CHECK(page.find("data-v=\"-4.5\"") != std::string::npos);
  // The executing line is highlighted once per static step; the viewer starts hidden.
  CHECK(count_of(page,
                 "<li class=\"current\" aria-current=\"step\">V(S) &lt;- V(S) + alpha</li>") == 2);
  CHECK(page.find("id=\"wt-viewer\" hidden=\"hidden\"") != std::string::npos);
  // No external resource.
  CHECK(page.find("src=") == std::string::npos);
  CHECK(page.find("href=\"http") == std::string::npos);
}

TEST_CASE("walkthrough page: steps without a view show their text", "[lab][walkthrough][html]") {
  Narration n;
  n.name = "text-only";
  NarrationSection s;
  s.key = "items";
  s.steps.push_back({"first item\nmore\n", {{"i", 1}}, std::nullopt});
  s.steps.push_back({"second item\n", {{"i", 2}}, std::nullopt});
  n.sections.push_back(s);
  const std::string page = walkthrough_page(n);
  CHECK(page.find("First step (1 of 2): first item</h2>\n<pre>first item\nmore\n</pre>") !=
        std::string::npos);
  CHECK(page.find("Last step (2 of 2): second item") != std::string::npos);
}

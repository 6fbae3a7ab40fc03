#include "mdp/lab/model_source.hpp"

#include "mdp/io/cassandra.hpp"
#include "mdp/io/mdpb.hpp"
#include "mdp/model/error.hpp"

namespace mdp::lab {

LoadedModel load_model(const ModelSource& o) {
  if (o.file.empty() == o.problem.empty())
    throw InvalidArgument("give exactly one of a model file and a problem");
  if (!o.problem.empty()) {
    if (o.discount)
      throw InvalidArgument(
          "a discount applies to model files; a problem takes its discount as a parameter "
          "(e.g. NAME:gamma=0.9)");
    auto p = problems::make_problem(o.problem);
    LoadedModel lm{std::move(p.mdp), std::move(p.grid), {}, o.problem, false};
    lm.afterstates = std::move(p.afterstates);
    return lm;
  }
  if (is_mdpb_path(o.file)) {
    Mdp m = read_mdpb(o.file);
    if (o.discount) {
      MdpData d = m.data();
      d.discount = *o.discount;
      m = Mdp(std::move(d));
    }
    return LoadedModel{std::move(m), std::nullopt, {}, o.file, false};
  }
  CassandraReadOptions ro;
  ro.row_sum_tolerance = o.file_row_tolerance;
  ro.discount = o.discount;
  ro.max_memory_bytes = o.max_memory_bytes;
  auto r = read_cassandra_file(o.file, ro);
  LoadedModel lm{std::move(r.mdp), std::nullopt, {}, o.file, r.is_pomdp};
  for (const auto& w : r.warnings) lm.notes.push_back(w);
  return lm;
}

nlohmann::json notes_json(const LoadedModel& model) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& n : model.notes) j.push_back(n);
  return j;
}

}  // namespace mdp::lab

#include "methods/method.h"

#include "core/error.h"
#include "core/strings.h"
#include "methods/mean_pose.h"
#include "methods/shotton_parts.h"

namespace posebench::methods {

const std::vector<std::unique_ptr<Method>>& Methods() {
  static const std::vector<std::unique_ptr<Method>> methods = [] {
    std::vector<std::unique_ptr<Method>> list;
    list.push_back(MakeShottonPartsMethod());
    list.push_back(MakeMeanPoseMethod());
    return list;
  }();
  return methods;
}

bool Method::HasTask(std::string_view task) const {
  for (const std::string& t : tasks())
    if (t == task) return true;
  return false;
}

void RequireTask(const Method& method, std::string_view task) {
  if (!method.HasTask(task))
    throw core::Error::BadInput(
        "--task", core::StrCat(method.name(), " does not predict task '", task, "' (it predicts ",
                               core::StrJoin(method.tasks(), ", "), ")"));
}

const Method& FindMethod(std::string_view name) {
  std::vector<std::string> names;
  for (const auto& method : Methods()) {
    if (method->name() == name) return *method;
    names.emplace_back(method->name());
  }
  throw core::Error::BadInput(
      "--method",
      core::StrCat("unknown method '", name, "' (known: ", core::StrJoin(names, ", "), ")"));
}

core::Json ResolveParamsFromFile(const Method& method, const std::filesystem::path& yaml_path) {
  const core::ConfigNode node =
      yaml_path.empty() ? core::ParseYamlConfig("{}", "params") : core::LoadYamlConfig(yaml_path);
  core::Json params = method.ResolveParams(node);
  node.RejectUnknownKeys();
  return params;
}

}  // namespace posebench::methods

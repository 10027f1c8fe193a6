#include "methods/method.h"

#include <algorithm>

#include "core/error.h"
#include "core/strings.h"
#include "methods/correction_methods.h"
#include "methods/correspondence_fit.h"
#include "methods/girshick_offsets.h"
#include "methods/identity.h"
#include "methods/ksys_nn.h"
#include "methods/mean_pose.h"
#include "methods/msig_corr.h"
#include "methods/shotton_parts.h"
#include "methods/skeleton_simulator.h"
#include "methods/stereo_depthcmp.h"
#include "methods/stereo_grid.h"
#include "methods/vitruvian_parts.h"

namespace posebench::methods {

const std::vector<std::unique_ptr<Method>>& Methods() {
  static const std::vector<std::unique_ptr<Method>> methods = [] {
    std::vector<std::unique_ptr<Method>> list;
    list.push_back(MakeShottonPartsMethod());
    list.push_back(MakeMeanPoseMethod());
    list.push_back(MakeIdentityMethod());
    list.push_back(MakeVitruvianPartsMethod());
    list.push_back(MakeMsigCorrMethod());
    list.push_back(MakeCorrespondenceFitMethod(CorrespondenceObjective::kParts));
    list.push_back(MakeCorrespondenceFitMethod(CorrespondenceObjective::kMsig));
    list.push_back(MakeSkeletonSimulatorMethod());
    list.push_back(MakeKsysNnMethod());
    list.push_back(MakePoseCorrectionMethod(CorrectionPriorKind::kNone));
    list.push_back(MakePoseCorrectionMethod(CorrectionPriorKind::kVmf));
    list.push_back(MakePoseCorrectionMethod(CorrectionPriorKind::kGaussian));
    list.push_back(MakeStereoGridMethod());
    list.push_back(MakeStereoDepthCmpMethod());
    list.push_back(MakeGirshickOffsetsMethod());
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

void RequireInputs(const Method& method, const InputFiles& files, bool training,
                   std::string_view where) {
  std::vector<std::string> wanted;
  for (const MethodInput& input : method.inputs())
    if (input.training || !training) wanted.push_back(input.name);
  for (const auto& [name, path] : files) {
    if (std::find(wanted.begin(), wanted.end(), name) == wanted.end())
      throw core::Error::BadInput(
          where, core::StrCat(method.name(), " reads ",
                              wanted.empty() ? std::string("no input")
                                             : core::StrCat("inputs ", core::StrJoin(wanted, ", ")),
                              training ? " for training" : " to predict", ", not '", name, "'"));
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      throw core::Error::BadInput(where,
                                  core::StrCat("input ", name, ": no such file ", path.string()));
  }
  for (const std::string& name : wanted)
    if (!files.contains(name))
      throw core::Error::BadInput(where,
                                  core::StrCat(method.name(), " needs input '", name, "' (",
                                               training ? "for training" : "to predict", ")"));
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

core::Json ResolveParamsFromText(const Method& method, std::string_view yaml,
                                 std::string_view source_name) {
  const core::ConfigNode node = core::ParseYamlConfig(yaml, source_name);
  core::Json params = method.ResolveParams(node);
  node.RejectUnknownKeys();
  return params;
}

core::Json ResolveParamsFromFile(const Method& method, const std::filesystem::path& yaml_path) {
  if (yaml_path.empty()) return ResolveParamsFromText(method, "{}", "params");
  const core::ConfigNode node = core::LoadYamlConfig(yaml_path);
  core::Json params = method.ResolveParams(node);
  node.RejectUnknownKeys();
  return params;
}

}  // namespace posebench::methods

#include "cli_errors.h"

#include "drlf/view/schema.h"

namespace drlf::cli {

std::string FlagForParameter(const std::string& parameter) {
  // View fields (the keys of view.json) and the analysis options, by the flag their schema row
  // names (view/schema.h); then the loader's own.
  if (const SchemaField* f = FindFieldInAnySet(parameter); f && !f->flag.empty())
    return std::string(f->flag);
  if (parameter == "grid") return "--grid";
  if (parameter == "data_cameras.fov_deg") return "--data-fov";
  return {};
}

std::string InFlagTerms(const ParameterError& e) {
  const std::string flag = FlagForParameter(e.parameter());
  if (flag.empty()) return e.what();
  return flag + ": " + e.message();
}

}  // namespace drlf::cli

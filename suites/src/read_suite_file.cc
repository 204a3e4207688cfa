// ReadSuiteFile lives apart from the schema parser: it needs the registries (envs, estimators),
// ParseSuite does not.
#include "bb/core/text_file.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/validate.h"

namespace bb {

Suite ReadSuiteFile(const std::string& path, const Registry& registry) {
  Suite suite = ParseSuite(ReadTextFile(path), path);
  ValidateSuite(suite, registry);
  return suite;
}

}  // namespace bb
